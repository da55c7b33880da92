// The seeded random numbers of the tests and benchmarks (tests/helpers.ts re-exports them), so
// that a seed names the same numbers everywhere.

/** A seeded generator of numbers in [0, 1) (SplitMix32). */
export function rng(seed) {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x9e3779b9) >>> 0;
    let z = s;
    z = Math.imul(z ^ (z >>> 16), 0x85ebca6b) >>> 0;
    z = Math.imul(z ^ (z >>> 13), 0xc2b2ae35) >>> 0;
    return ((z ^ (z >>> 16)) >>> 0) / 4294967296;
  };
}
