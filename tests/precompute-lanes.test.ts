// The 3D Somigliana precompute computes two points at a time (the two lanes of an f64x2
// vector in wasm; wasm-core/src/coords/lane2.rs): through the real wasm core, every point's
// stored row is bit for bit the row computed for that point alone (a one-point range takes
// the one-point path), on the project's bar model and near its cage.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, init, objTriangles, parseObj } from '../web/src/index.ts';

const MODELS = join(import.meta.dirname, '..', 'public', 'models');
beforeAll(async () => {
  await init();
});

describe('two points at a time', () => {
  it('gives every point the row it gets alone, bit for bit', () => {
    const cageObj = parseObj(readFileSync(join(MODELS, 'bar.cage.obj'), 'utf8'));
    using cage = Cage.mesh(cageObj.positions, objTriangles(cageObj));
    const mesh = parseObj(readFileSync(join(MODELS, 'bar.obj'), 'utf8')).positions;
    const inside = cage.inside(mesh);
    const pts: number[] = [];
    for (let i = 0; i < inside.length && pts.length < 3 * 41; i += 7) if (inside[i]) pts.push(mesh[3 * i], mesh[3 * i + 1], mesh[3 * i + 2]);
    const n = pts.length / 3;
    expect(n).toBeGreaterThan(20);
    using all = CageDeformer.create(cage, pts, { precision: 'f64' });
    for (let i = 0; i < n; i++) {
      using one = CageDeformer.create(cage, pts, { precision: 'f64', range: [i, i + 1] });
      const a = Buffer.from(all.row(i).buffer);
      const b = Buffer.from(one.row(0).buffer);
      expect(a.equals(b), `point ${i}`).toBe(true);
    }
  });
});
