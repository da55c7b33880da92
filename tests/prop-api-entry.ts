// Entry of the bounded API calls of tests/prop-api.test.ts: one whole use of the wasm API
// (cage, precompute, deformation) on arbitrary input, run in a worker thread.
import { readFileSync } from 'node:fs';
import { Cage, CageDeformer, SomiglianaError, init } from '../web/src/index.ts';
import type { DeformParams, PrecomputeOptions } from '../web/src/index.ts';

/** Instantiates the wasm core from its file (the bundle does not lie next to it). */
export async function setup(wasmPath: string): Promise<void> {
  await init(readFileSync(wasmPath));
}

export interface Use {
  /** 2D: a polygon; 3D: positions and faces. */
  positions: number[];
  faces?: number[];
  points: number[];
  options: PrecomputeOptions;
  deformed: number[];
  params: DeformParams;
  f64: boolean;
}

export interface Result {
  reoriented: boolean;
  /** `Cage.inside` of the points, or the code of its typed error. */
  inside: boolean[] | string;
  out: number[];
}

/** Builds the cage, the deformer and one deformation; throws whatever the API throws. */
export function use(u: Use): Result {
  const cage = u.faces === undefined ? Cage.polygon(u.positions) : Cage.mesh(u.positions, u.faces);
  try {
    let inside: boolean[] | string;
    try {
      inside = Array.from(cage.inside(u.points), Boolean);
    } catch (e) {
      if (!(e instanceof SomiglianaError)) throw e;
      inside = e.code;
    }
    const d = CageDeformer.create(cage, u.points, u.options);
    try {
      const out = Array.from(u.f64 ? d.deformF64(u.deformed, u.params) : d.deform(u.deformed, u.params));
      return { reoriented: cage.reoriented, inside, out };
    } finally {
      d.dispose();
    }
  } finally {
    cage.dispose();
  }
}

/** After any amount of bad input, the module still reproduces a cube's rest pose (largest error). */
export function healthy(): number {
  const cube = [0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0, 0, 0, 2, 2, 0, 2, 2, 2, 2, 0, 2, 2];
  const faces = [0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7];
  const pts = [1, 1, 1, 0.5, 1.5, 0.25];
  let worst = 0;
  const cage = Cage.mesh(cube, faces);
  for (const method of ['somigliana', 'green', 'mvc'] as const) {
    const d = CageDeformer.create(cage, pts, { method, precision: 'f64' });
    const out = d.deformF64(cube, { blend: 0.5, sigma: 1 });
    for (let i = 0; i < pts.length; i++) worst = Math.max(worst, Math.abs(out[i] - pts[i]));
    d.dispose();
  }
  const square = Cage.polygon([0, 0, 2, 0, 2, 2, 0, 2]);
  const d = CageDeformer.create(square, [1, 1]);
  const out = d.deform([0, 0, 2, 0, 2, 2, 0, 2]);
  worst = Math.max(worst, Math.abs(out[0] - 1), Math.abs(out[1] - 1));
  d.dispose();
  square.dispose();
  cage.dispose();
  return worst;
}
