// Types of scripts/quality-cases.mjs (the quality benchmark's cases and ideal maps).
export type P2 = [number, number];
export type P3 = [number, number, number];
export declare const BAR2: { length: number; height: number; segmentsX: number; segmentsY: number };
export declare const BAR3: { length: number; size: number; cells: [number, number, number] };
export declare function barPolygon(b?: typeof BAR2): P2[];
export declare function arcBend(angle: number, b?: typeof BAR2): (p: P2) => P2;
export declare function twist2(angle: number, b?: typeof BAR2): (p: P2) => P2;
export declare function twist3(angle: number, b?: typeof BAR3): (p: P3) => P3;
export declare function boxCage(b?: typeof BAR3): { verts: P3[]; faces: [number, number, number][] };
export declare function lattice2(nx: number, ny: number, b?: typeof BAR2): { pts: P2[]; nx: number; ny: number };
export declare function lattice3(nx: number, ny: number, nz: number, b?: typeof BAR3): { pts: P3[]; nx: number; ny: number; nz: number };
export declare function latticeArea(p: ArrayLike<number>, nx: number, ny: number): number;
export declare function meshVolume(p: ArrayLike<number>, faces: ArrayLike<number>): number;
export declare function latticeVolume(p: ArrayLike<number>, nx: number, ny: number, nz: number): number;
