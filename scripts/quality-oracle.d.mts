// Types of scripts/quality-oracle.mjs (the quality benchmark's per-point formula and least squares).
import type { P2 } from './quality-cases.mjs';
export interface PointFormula2 {
  base(angles: number[]): P2[];
  faceColumn(angles: number[], k: number): P2[];
  faces: number;
}
export declare function pointFormula2(rows: Float64Array[], cage: ArrayLike<number>, deformed: ArrayLike<number>, nu: number): PointFormula2;
export declare function leastSquares(columns: ArrayLike<number>[], b: ArrayLike<number>): Float64Array;
export declare function polarAngle(map: (p: P2) => P2, p: P2, h?: number): number;
export declare function bestMagnitudes(formula: PointFormula2, angles: number[], ideal: ArrayLike<number>): { points: Float64Array; magnitudes: Float64Array };
export declare function idealStretchMagnitudes(map: (p: P2) => P2, cage: ArrayLike<number>, nu: number, phi: number, h?: number): number[];
export declare function withMagnitudes(formula: PointFormula2, angles: number[], mags: ArrayLike<number>): Float64Array;
