// Shared helpers of the Node tests: a seeded RNG, small 2D and 3D geometry, error and CLI checks.

/** SplitMix32-style seeded RNG returning numbers in [0, 1) (shared with the benchmarks). */
export { rng } from '../scripts/rng.mjs';

export const SQUARE = [0, 0, 2, 0, 2, 2, 0, 2];
export const L_SHAPE = [0, 0, 3, 0, 3, 1, 1, 1, 1, 3, 0, 3];
export function star(n = 5, r1 = 2, r2 = 0.8): number[] {
  const out: number[] = [];
  for (let i = 0; i < 2 * n; i++) {
    const a = (i * Math.PI) / n;
    const r = i % 2 === 0 ? r1 : r2;
    out.push(r * Math.cos(a), r * Math.sin(a));
  }
  return out;
}

/** Similarity x ↦ s R(angle) x + t applied to flat 2D positions. */
export function similarity2(p: ArrayLike<number>, s: number, angle: number, tx: number, ty: number): Float64Array {
  const out = new Float64Array(p.length);
  const c = Math.cos(angle);
  const sn = Math.sin(angle);
  for (let i = 0; i < p.length; i += 2) {
    out[i] = s * (c * p[i] - sn * p[i + 1]) + tx;
    out[i + 1] = s * (sn * p[i] + c * p[i + 1]) + ty;
  }
  return out;
}

/** The cube [0, 2]³: 8 vertices, 12 triangles, counter-clockwise seen from outside. */
export const CUBE = [0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 0, 0, 2, 2, 0, 2, 2, 2, 2, 0, 2, 2];
export const CUBE_FACES = [0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7];
/** The unit corner tetrahedron, counter-clockwise seen from outside. */
export const TET = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1];
export const TET_FACES = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3];

/** Every face (a, b, c) as (a, c, b). */
export function flipAll(faces: ArrayLike<number>): number[] {
  const out = Array.from(faces);
  for (let k = 0; k < out.length; k += 3) [out[k + 1], out[k + 2]] = [out[k + 2], out[k + 1]];
  return out;
}

/** An icosahedron subdivided `level` times, projected on the sphere of radius `r`. */
export function icosphere(level: number, r = 1): { positions: number[]; faces: number[] } {
  const t = (1 + Math.sqrt(5)) / 2;
  const v: number[][] = [
    [-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
    [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1],
  ].map((p) => p.map((x) => x / Math.hypot(...p)));
  let f: number[][] = [
    [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
    [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
  ];
  for (let l = 0; l < level; l++) {
    const mid = new Map<string, number>();
    const m = (a: number, b: number) => {
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      let i = mid.get(key);
      if (i === undefined) {
        const p = [0, 1, 2].map((k) => (v[a][k] + v[b][k]) / 2);
        const n = Math.hypot(...p);
        i = v.push(p.map((x) => x / n)) - 1;
        mid.set(key, i);
      }
      return i;
    };
    f = f.flatMap(([a, b, c]) => {
      const [ab, bc, ca] = [m(a, b), m(b, c), m(c, a)];
      return [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]];
    });
  }
  return { positions: v.flat().map((x) => r * x), faces: f.flat() };
}

export function maxAbsDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
}

import { spawnSync } from 'node:child_process';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect } from 'vitest';
import { SomiglianaError } from '../web/src/index.ts';

/** Asserts that `f` throws an instance of `cls` with `code` and a message matching `text`. */
export function expectError(f: () => unknown, cls: typeof SomiglianaError, code: string, text: RegExp): void {
  let err: unknown;
  try {
    f();
  } catch (e) {
    err = e;
  }
  expect(err, `expected a ${cls.name} with code ${code}`).toBeInstanceOf(cls);
  expect((err as SomiglianaError).code).toBe(code);
  expect((err as Error).message).toMatch(text);
}

/** The CLI as a user runs it (`node bin/somigliana.js …`) in the folder `cwd`. */
export function runCli(cwd: string, ...args: string[]): { code: number | null; out: string; err: string } {
  const bin = join(import.meta.dirname, '..', 'bin', 'somigliana.js');
  const r = spawnSync(process.execPath, [bin, ...args], { cwd, encoding: 'utf8' });
  return { code: r.status, out: r.stdout, err: r.stderr };
}

/** Asserts that a CLI run failed with exit status `code` and one stderr line matching `msg`. */
export function expectCliError(r: { code: number | null; err: string }, code: number, msg: RegExp): void {
  expect(r.code).toBe(code);
  expect(r.err.trim().split('\n')).toHaveLength(1);
  expect(r.err).toMatch(msg);
}

/** Writes `text` to `dir/name` and returns `name`. */
export function writeIn(dir: string, name: string, text: string): string {
  writeFileSync(join(dir, name), text);
  return name;
}

/** Headless Chromium flags that give WebGL2 through SwiftShader on a machine without a GPU. */
export { CHROMIUM_ARGS } from './browser/chromium.mjs';
