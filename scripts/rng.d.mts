/** A seeded generator of numbers in [0, 1) (SplitMix32). */
export declare function rng(seed: number): () => number;
