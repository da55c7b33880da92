// The 3D side of the TypeScript API through the real wasm core, in Node: validation of
// triangle cages (every error code, naming the element), points and parameters, the
// memory limit, the exact properties of docs/math.md#guarantees for every method and
// parameter combination, progress/cancel/shards and the partition of unity on the sample
// models (random and malformed input, random similarities: tests/prop-api.test.ts).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, CageError, SomiglianaError, init, objTriangles, parseObj } from '../web/src/index.ts';
import type { Bulging, DeformParams, Method } from '../web/src/index.ts';
import { CUBE, CUBE_FACES, TET, TET_FACES, expectError, flipAll, icosphere, maxAbsDiff, rng } from './helpers.ts';

beforeAll(async () => {
  await init();
});

// ---------------------------------------------------------------------------------------
// Geometry

interface Model {
  name: string;
  cage: Float64Array;
  faces: number[];
  mesh: Float64Array;
  pose: Float64Array;
}

const MODELS = join(import.meta.dirname, '..', 'public', 'models');
function loadModel(name: string): Model {
  const read = (file: string) => parseObj(readFileSync(join(MODELS, file), 'utf8'), file);
  const cage = read(`${name}.cage.obj`);
  const faces = Array.from(objTriangles(cage));
  return { name, cage: cage.positions, faces, mesh: read(`${name}.obj`).positions, pose: read(`${name}.pose-bend.obj`).positions };
}

/** Every `stride`-th point (xyz) of `p`, `count` of them. */
function subset(p: ArrayLike<number>, count: number): Float64Array {
  const n = p.length / 3;
  const stride = Math.max(1, Math.floor(n / count));
  const out: number[] = [];
  for (let i = 0; i < n && out.length < 3 * count; i += stride) out.push(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
  return Float64Array.from(out);
}

function bbox(p: ArrayLike<number>): { lo: number[]; hi: number[]; diameter: number } {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i++) {
    lo[i % 3] = Math.min(lo[i % 3], p[i]);
    hi[i % 3] = Math.max(hi[i % 3], p[i]);
  }
  return { lo, hi, diameter: Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) };
}

/** `count` random points strictly inside the cage (rejection sampling in its bounding box). */
function interior3(cage: Cage, count: number, seed: number): Float64Array {
  const r = rng(seed);
  const { lo, hi } = bbox(cage.positions);
  const out: number[] = [];
  while (out.length < 3 * count) {
    const q = [0, 1, 2].map((k) => lo[k] + (hi[k] - lo[k]) * r());
    if (cage.inside(q)[0]) out.push(...q);
  }
  return Float64Array.from(out);
}

const METHODS: Method[] = ['somigliana', 'green', 'mvc'];
const BULGING: Bulging[] = ['none', 'solid-angle', 'swept-volume'];
/** Every combination of the Somigliana parameters the guarantees (docs/math.md#guarantees) are checked for. */
const COMBOS: Required<DeformParams>[] = [];
for (const blend of [0, 0.5, 1]) for (const bulging of BULGING) for (const sigma of [0, 1.5]) for (const nu of [0, 0.3, 0.45]) COMBOS.push({ blend, bulging, sigma, nu, rotations: 'vertex' });


// ---------------------------------------------------------------------------------------

describe('3D cage validation through the wasm API', () => {
  it('accepts the cube and keeps its faces and orientation', () => {
    const c = Cage.mesh(CUBE, CUBE_FACES);
    expect(c.dim).toBe(3);
    expect(c.vertexCount).toBe(8);
    expect(c.faceCount).toBe(12);
    expect(c.reoriented).toBe(false);
    expect(c.warnings).toEqual([]);
    expect(Array.from(c.faces)).toEqual(CUBE_FACES);
    expect(Array.from(c.inside([1, 1, 1, 3, 1, 1, 1, 1, 0, 1.9, 0.1, 1.5]))).toEqual([1, 0, 0, 1]);
  });

  it('rejects positions or faces whose length is not a multiple of 3', () => {
    expectError(() => Cage.mesh([...CUBE, 1], CUBE_FACES), CageError, 'bad-length', /Cage\.mesh: 3D cage positions has length 25, which is not a multiple of 3/);
    expectError(() => Cage.mesh(CUBE, [...CUBE_FACES, 0, 1]), CageError, 'bad-length', /3D cage faces has length 38, which is not a multiple of 3/);
  });

  it('rejects fewer than 4 vertices or 4 faces', () => {
    expectError(() => Cage.mesh(TET.slice(0, 9), [0, 1, 2, 0, 2, 1, 0, 1, 2, 1, 2, 0]), CageError, 'too-few-vertices', /cage has 3 vertices; at least 4/);
    expectError(() => Cage.mesh(TET, TET_FACES.slice(0, 9)), CageError, 'too-few-faces', /cage has 3 faces; a closed triangle cage needs at least 4/);
  });

  it('rejects a non-finite coordinate and names the vertex', () => {
    for (const bad of [NaN, Infinity, -Infinity]) {
      const p = CUBE.slice();
      p[3 * 5 + 1] = bad;
      expectError(() => Cage.mesh(p, CUBE_FACES), CageError, 'non-finite', /cage vertex 5 has a non-finite coordinate/);
    }
  });

  it('rejects a face index out of range and names the face and the index', () => {
    const f = CUBE_FACES.slice();
    f[3 * 7 + 2] = 8;
    expectError(() => Cage.mesh(CUBE, f), CageError, 'index-out-of-range', /cage face 7 refers to vertex 8, but the cage has 8 vertices/);
    // A negative index is refused before it could wrap around to a huge one; named, never a trap.
    f[3 * 7 + 2] = -1;
    expectError(() => Cage.mesh(CUBE, f), CageError, 'index-out-of-range', /cage face 7 has index -1/);
  });

  it('rejects a face with a repeated index and a face of zero area, naming the face', () => {
    const f = CUBE_FACES.slice();
    f[3 * 4 + 1] = f[3 * 4];
    expectError(() => Cage.mesh(CUBE, f), CageError, 'degenerate-face', /cage face 4 is degenerate \(repeated vertex or zero area\)/);
    // Vertex 8 on the middle of edge 0–1: the face (0, 8, 1) has three distinct vertices, no area.
    const p = [...CUBE, 1, 0, 0];
    const g = [...CUBE_FACES.slice(0, 18), 0, 8, 1, ...CUBE_FACES.slice(18)];
    expectError(() => Cage.mesh(p, g), CageError, 'degenerate-face', /cage face 6 is degenerate/);
  });

  it('rejects two vertices at the same position and names both', () => {
    // Vertex 8 is a copy of vertex 3, used by the last face instead of 3.
    const p = [...CUBE, ...CUBE.slice(9, 12)];
    const f = CUBE_FACES.slice();
    f[3 * 11] = 8;
    expectError(() => Cage.mesh(p, f), CageError, 'duplicate-vertex', /cage vertices 3 and 8 are at the same position/);
  });

  it('rejects a vertex no face uses and names it', () => {
    expectError(() => Cage.mesh([...CUBE, 5, 5, 5], CUBE_FACES), CageError, 'unused-vertex', /cage vertex 8 is not used by any face/);
  });

  it('rejects an edge shared by three faces and names the edge', () => {
    expectError(() => Cage.mesh(CUBE, [...CUBE_FACES, 0, 1, 6]), CageError, 'non-manifold-edge', /cage edge 0–1 is shared by 3 faces \(non-manifold\)/);
  });

  it('rejects an open cage and lists the open edges', () => {
    // Without face 2 (4, 5, 6) the edges around the hole belong to one face each.
    const f = [...CUBE_FACES.slice(0, 6), ...CUBE_FACES.slice(9)];
    expectError(() => Cage.mesh(CUBE, f), CageError, 'open-edges', /cage is not closed: 3 edge\(s\) belong to a single face \(5–4, 4–6, 6–5\)/);
    // Many open edges: 8 listed, then an ellipsis; the count is the true one.
    const ico = icosphere(1);
    const holes = ico.faces.filter((_, i) => Math.floor(i / 3) % 4 !== 3);
    expectError(() => Cage.mesh(ico.positions, holes), CageError, 'open-edges', /cage is not closed: 60 edge\(s\) belong to a single face \((\d+–\d+, ){7}\d+–\d+, …\)/);
  });

  it('rejects one flipped face of the cube and names the two faces', () => {
    for (let k = 0; k < 12; k++) {
      const f = CUBE_FACES.slice();
      [f[3 * k + 1], f[3 * k + 2]] = [f[3 * k + 2], f[3 * k + 1]];
      let err: unknown;
      try {
        Cage.mesh(CUBE, f);
      } catch (e) {
        err = e;
      }
      expect(err).toBeInstanceOf(CageError);
      expect((err as CageError).code).toBe('inconsistent-orientation');
      const m = /cage faces (\d+) and (\d+) have inconsistent orientation across their shared edge/.exec((err as Error).message);
      expect(m, (err as Error).message).not.toBeNull();
      // One of the two named faces is the flipped one, and the other is its neighbour.
      const [a, b] = [Number(m![1]), Number(m![2])];
      expect([a, b]).toContain(k);
      const other = a === k ? b : a;
      const shared = [0, 1, 2].filter((i) => CUBE_FACES.slice(3 * other, 3 * other + 3).includes(CUBE_FACES[3 * k + i]));
      expect(shared.length).toBe(2);
    }
    const f = CUBE_FACES.slice();
    [f[4], f[5]] = [f[5], f[4]];
    expectError(() => Cage.mesh(CUBE, f), CageError, 'inconsistent-orientation', /cage faces 0 and 1 have inconsistent orientation/);
  });

  it('rejects a closed surface that encloses no volume', () => {
    // A square, both sides triangulated differently: closed, manifold, consistent, flat.
    const sq = [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0];
    expectError(() => Cage.mesh(sq, [0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2]), CageError, 'zero-volume', /cage encloses no volume/);
  });

  it('accepts an inside-out cube, flips it with a warning, and deforms exactly as the outward one', () => {
    const inv = Cage.mesh(CUBE, flipAll(CUBE_FACES));
    const ok = Cage.mesh(CUBE, CUBE_FACES);
    expect(inv.reoriented).toBe(true);
    expect(inv.warnings).toHaveLength(1);
    expect(inv.warnings[0]).toMatch(/faces pointed inward; every face was flipped/);
    expect(Array.from(inv.faces)).toEqual(CUBE_FACES);
    const pts = interior3(ok, 25, 101);
    expect(Array.from(inv.inside(pts))).toEqual(Array.from(ok.inside(pts)));
    const r = rng(101);
    const def = CUBE.map((x) => x + 0.4 * r() - 0.2);
    for (const method of METHODS) {
      const a = CageDeformer.create(inv, pts, { method, precision: 'f64' });
      const b = CageDeformer.create(ok, pts, { method, precision: 'f64' });
      for (const params of [{}, { blend: 1, sigma: 1.5, bulging: 'solid-angle' as const }, { blend: 0.5, sigma: 1.5 }]) {
        expect(maxAbsDiff(a.deformF64(def, params), b.deformF64(def, params))).toBe(0);
      }
      a.dispose();
      b.dispose();
    }
  });
});

describe('3D points and parameters', () => {
  it('Somigliana and Green reject points outside or on the cage with the count and first indices; MVC accepts them', () => {
    const cage = Cage.mesh(CUBE, CUBE_FACES);
    const pts = [1, 1, 1, 3, 3, 3, 1, 1, 0, 0.5, 0.5, 0.5, -1, 0, 0];
    for (const method of ['somigliana', 'green'] as const) {
      expectError(
        () => CageDeformer.create(cage, pts, { method }),
        SomiglianaError,
        'points-outside',
        /CageDeformer\.create: 3 of 5 points lie outside or on the cage \(first: 1, 2, 4\); this method is defined only strictly inside/,
      );
    }
    // More than 10 outside: the first 10 and an ellipsis.
    const far = Array.from({ length: 39 }, (_, i) => (i % 3 === 0 ? 5 + i : 1));
    expectError(() => CageDeformer.create(cage, [1, 1, 1, ...far], { method: 'green' }), SomiglianaError, 'points-outside', /13 of 14 points .*\(first: 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, …\)/);
    // MVC is defined outside too; at rest it reproduces the points off the boundary.
    const d = CageDeformer.create(cage, pts, { method: 'mvc', precision: 'f64' });
    const out = d.deformF64(CUBE);
    for (const i of [0, 1, 3, 4]) for (let k = 0; k < 3; k++) expect(Math.abs(out[3 * i + k] - pts[3 * i + k])).toBeLessThan(1e-9);
    // Non-finite points and a bad length are named too.
    expectError(() => CageDeformer.create(cage, [1, 1, 1, 1, NaN, 1], { method: 'mvc' }), SomiglianaError, 'bad-points', /point 1 has a non-finite coordinate/);
    expectError(() => CageDeformer.create(cage, [1, 1, 1, 1]), SomiglianaError, 'bad-points', /point array has length 4, which is not a multiple of 3/);
  });

  it('validates every parameter, the deformed cage and the output buffer, naming what is wrong', () => {
    const cage = Cage.mesh(CUBE, CUBE_FACES);
    const d = CageDeformer.create(cage, [1, 1, 1, 0.5, 0.7, 1.2]);
    const P = SomiglianaError;
    expectError(() => d.deform(CUBE, { nu: 0.5 }), P, 'invalid-parameter', /parameter nu = 0\.5 is out of range; expected \[0, 0\.5\)/);
    expectError(() => d.deform(CUBE, { nu: -0.1 }), P, 'invalid-parameter', /parameter nu = -0\.1/);
    expectError(() => d.deform(CUBE, { nu: NaN }), P, 'invalid-parameter', /parameter nu = NaN/);
    expectError(() => d.deform(CUBE, { blend: 1.5 }), P, 'invalid-parameter', /parameter blend = 1\.5 is out of range; expected \[0, 1\]/);
    expectError(() => d.deform(CUBE, { blend: -0.01 }), P, 'invalid-parameter', /parameter blend/);
    expectError(() => d.deform(CUBE, { blend: NaN }), P, 'invalid-parameter', /parameter blend = NaN/);
    expectError(() => d.deform(CUBE, { sigma: -1 }), P, 'invalid-parameter', /parameter sigma = -1 is out of range/);
    expectError(() => d.deform(CUBE, { sigma: Infinity }), P, 'invalid-parameter', /parameter sigma/);
    expectError(() => d.deform(CUBE, { bulging: 'puff' as never }), P, 'bad-argument', /unknown bulging mode 'puff'/);
    // Each message names the method the caller called, not the step inside it that refused.
    expectError(() => d.deform(CUBE, { nu: 0.5 }), P, 'invalid-parameter', /^CageDeformer\.deform: /);
    expectError(() => d.deformF64(CUBE, { bulging: 'puff' as never }), P, 'bad-argument', /^CageDeformer\.deformF64: /);
    expectError(() => d.frame(CUBE, { blend: 2 }), P, 'invalid-parameter', /^CageDeformer\.frame: /);
    expectError(() => d.deformF64(CUBE.slice(0, 21)), CageError, 'vertex-count-mismatch', /^CageDeformer\.deformF64: /);
    expectError(() => d.deform(CUBE.slice(0, 21)), CageError, 'vertex-count-mismatch', /deformed cage has 7 vertices; the rest cage has 8/);
    expectError(() => d.deform([...CUBE, 1, 1, 1]), CageError, 'vertex-count-mismatch', /deformed cage has 9 vertices; the rest cage has 8/);
    expectError(() => d.deform(CUBE.slice(0, 23)), CageError, 'bad-length', /3D cage positions has length 23/);
    const nan = CUBE.slice();
    nan[3 * 6 + 2] = NaN;
    expectError(() => d.deform(nan), CageError, 'non-finite', /cage vertex 6 has a non-finite coordinate/);
    nan[3 * 6 + 2] = -Infinity;
    expectError(() => d.deformF64(nan), CageError, 'non-finite', /cage vertex 6/);
    expectError(() => d.frame(nan), CageError, 'non-finite', /CageDeformer\.frame: cage vertex 6/);
    expectError(() => d.deform(CUBE, {}, new Float32Array(5)), P, 'bad-argument', /output buffer has length 5; 2 points × 3 coordinates need 6/);
    expectError(() => d.deformF64(CUBE, {}, new Float64Array(7)), P, 'bad-argument', /output buffer has length 7; 2 points × 3 coordinates need 6/);
    expectError(() => d.partitionOfUnityError(0.5), P, 'invalid-parameter', /nu = 0\.5/);
    expectError(() => CageDeformer.create(cage, [1, 1, 1], { method: 'harmonic' as never }), P, 'bad-argument', /unknown method 'harmonic'/);
    expectError(() => CageDeformer.create(cage, [1, 1, 1], { precision: 'f16' as never }), P, 'bad-argument', /precision must be 'f32' or 'f64', not 'f16'/);
    expectError(() => CageDeformer.create(cage, [1, 1, 1], { memoryLimit: 0 }), P, 'invalid-parameter', /memoryLimit = 0/);
    expectError(() => CageDeformer.create(cage, [1, 1, 1, 1, 1, 1], { range: [1, 3] }), P, 'bad-argument', /range \[1, 3\) is not within the 2 points/);
    // A correct output buffer is written in place.
    const buf = new Float32Array(6);
    expect(d.deform(CUBE, {}, buf)).toBe(buf);
    expect(maxAbsDiff(buf, [1, 1, 1, 0.5, 0.7, 1.2])).toBeLessThan(1e-5);
    // Green and MVC ignore the Somigliana parameters (but not the deformed cage).
    for (const method of ['green', 'mvc'] as const) {
      const g = CageDeformer.create(cage, [1, 1, 1], { method, precision: 'f64' });
      expect(maxAbsDiff(g.deformF64(CUBE, { nu: 0.7, blend: 3, sigma: -1 }), [1, 1, 1])).toBeLessThan(1e-12);
      expectError(() => g.deform(CUBE.slice(0, 21)), CageError, 'vertex-count-mismatch', /7 vertices; the rest cage has 8/);
    }
  });

  it('a frame from another method or cage is refused', () => {
    const cube = Cage.mesh(CUBE, CUBE_FACES);
    const s = CageDeformer.create(cube, [1, 1, 1]);
    const g = CageDeformer.create(cube, [1, 1, 1], { method: 'green' });
    const f = g.frame(CUBE);
    expectError(() => s.deform(f), SomiglianaError, 'bad-argument', /frame was built for other coordinates/);
    f.dispose();
    expectError(() => s.deform(f), SomiglianaError, 'disposed', /DeformFrame was disposed/);
    s.free();
    expectError(() => s.deform(CUBE), SomiglianaError, 'disposed', /this CageDeformer was disposed/);
    cube.free();
    expectError(() => CageDeformer.create(cube, [1, 1, 1]), SomiglianaError, 'disposed', /this Cage was disposed/);
  });
});

describe('the memory limit', () => {
  it('refuses a request just above the default 1.5 GB, before allocating or validating the points', async () => {
    // Icosphere of level 3: 642 vertices, 1280 faces, 9·642 + 4·1280 = 10 898 f32 per point.
    const ico = icosphere(3);
    const cage = Cage.mesh(ico.positions, ico.faces);
    expect([cage.vertexCount, cage.faceCount, cage.reoriented]).toEqual([642, 1280, false]);
    const perPoint = 4 * (9 * 642 + 4 * 1280);
    const n = Math.ceil(1.5e9 / perPoint);
    expect(n * perPoint).toBeGreaterThan(1.5e9);
    expect((n - 1) * perPoint).toBeLessThanOrEqual(1.5e9);
    // One interior point repeated: 34 410 points are under 1 MB of input.
    const pts = new Float64Array(3 * n).fill(0.1);
    const rss = process.memoryUsage().rss;
    const t0 = performance.now();
    // `compute` cancels after the first point if the limit were not enforced up front, so a
    // missing check fails fast (with 'cancelled') instead of computing 34 410 points.
    const ctl = new AbortController();
    const job = CageDeformer.compute(cage, pts, { chunk: 1, signal: ctl.signal, onProgress: () => ctl.abort() });
    await expect(job).rejects.toBeInstanceOf(SomiglianaError);
    await expect(job).rejects.toMatchObject({
      code: 'memory-limit',
      message: expect.stringMatching(/CageDeformer\.compute: the coordinates would need about 1500\.0 MB but the memory limit is 1500\.0 MB; use fewer points/),
    });
    expectError(() => CageDeformer.create(cage, pts), SomiglianaError, 'memory-limit', /about 1500\.0 MB but the memory limit is 1500\.0 MB/);
    // The estimate is checked first: the same count of points outside is still refused for memory.
    expectError(() => CageDeformer.create(cage, new Float64Array(3 * n).fill(5)), SomiglianaError, 'memory-limit', /about 1500\.0 MB/);
    // f64 storage doubles the estimate.
    expectError(() => CageDeformer.create(cage, pts.subarray(0, 3 * Math.ceil(n / 2)), { precision: 'f64' }), SomiglianaError, 'memory-limit', /about 1500\.\d MB but the memory limit is 1500\.0 MB/);
    // Refused quickly and without a 1.5 GB allocation (a trip through the allocator and
    // 34 410 inside tests would show).
    expect(performance.now() - t0).toBeLessThan(5000);
    expect(process.memoryUsage().rss - rss).toBeLessThan(400e6);
  });

  it('states the estimate and the limit in MB; a limit equal to the estimate is enough; shards count alone', () => {
    const m = loadModel('bar');
    const cage = Cage.mesh(m.cage, m.faces);
    const pts = subset(m.mesh, 200);
    expect(pts.length).toBe(600);
    const bytes = 4 * 200 * (9 * 74 + 4 * 144); // 993 600
    expectError(() => CageDeformer.create(cage, pts, { memoryLimit: 5e5 }), SomiglianaError, 'memory-limit', /about 1\.0 MB but the memory limit is 0\.5 MB/);
    expectError(() => CageDeformer.create(cage, pts, { memoryLimit: bytes - 1 }), SomiglianaError, 'memory-limit', /about 1\.0 MB/);
    expectError(() => CageDeformer.create(cage, pts, { memoryLimit: bytes, precision: 'f64' }), SomiglianaError, 'memory-limit', /about 2\.0 MB but the memory limit is 1\.0 MB/);
    const d = CageDeformer.create(cage, pts, { memoryLimit: bytes });
    expect(d.bytes).toBe(bytes);
    // The limit applies to the shard being computed.
    const s = CageDeformer.create(cage, pts, { memoryLimit: bytes / 2, range: [50, 150] });
    expect(s.bytes).toBe(bytes / 2);
    expectError(() => CageDeformer.create(cage, pts, { memoryLimit: bytes / 2, range: [50, 151] }), SomiglianaError, 'memory-limit', /limit is 0\.5 MB/);
    // Green and MVC store less: (V + F) and V numbers per point.
    expect(CageDeformer.create(cage, pts, { method: 'green', memoryLimit: 4 * 200 * (74 + 144) }).bytes).toBe(4 * 200 * (74 + 144));
    expectError(() => CageDeformer.create(cage, pts, { method: 'mvc', memoryLimit: 4 * 200 * 74 - 1 }), SomiglianaError, 'memory-limit', /about 0\.1 MB/);
  });
});

describe('exact properties (docs/math.md#guarantees) for every method', () => {
  const cages = (): { name: string; positions: ArrayLike<number>; faces: ArrayLike<number>; pose: Float64Array; seed: number }[] => {
    const bar = loadModel('bar');
    const ico = icosphere(1, 1.5);
    const r = rng(77);
    return [
      { name: 'cube', positions: CUBE, faces: CUBE_FACES, pose: Float64Array.from(CUBE, (x) => x + 0.6 * r() - 0.3), seed: 11 },
      { name: 'icosphere', positions: ico.positions, faces: ico.faces, pose: Float64Array.from(ico.positions, (x) => 1.3 * x + 0.4 * r() - 0.2), seed: 12 },
      { name: 'bar', positions: bar.cage, faces: bar.faces, pose: bar.pose, seed: 13 },
    ];
  };

  it('the rest cage reproduces the points (seeds 11–13)', () => {
    for (const c of cages()) {
      const cage = Cage.mesh(c.positions, c.faces);
      const pts = interior3(cage, 30, c.seed);
      const tol = 1e-8 * bbox(c.positions).diameter;
      for (const method of METHODS) {
        const d = CageDeformer.create(cage, pts, { method, precision: 'f64' });
        for (const params of method === 'somigliana' ? COMBOS : [{}]) {
          const err = maxAbsDiff(d.deformF64(c.positions, params), pts);
          expect(err, `${c.name} ${method} ${JSON.stringify(params)}`).toBeLessThan(tol);
        }
        // f32 storage and output: still close.
        const f = CageDeformer.create(cage, pts, { method });
        expect(maxAbsDiff(f.deform(c.positions), pts)).toBeLessThan(1e-5 * bbox(c.positions).diameter);
        d.dispose();
        f.dispose();
      }
    }
  });

  // A similarity of the rest cage, and the equivariance deform(S(V)) = S(deform(V)) for random
  // similarities, every method and every parameter combination: tests/prop-api.test.ts.

  it('the parameters change Somigliana results', () => {
    const bar = loadModel('bar');
    const cage = Cage.mesh(bar.cage, bar.faces);
    const pts = subset(bar.mesh, 40);
    const d = CageDeformer.create(cage, pts, { precision: 'f64' });
    const base = d.deformF64(bar.pose);
    for (const p of [{ nu: 0 }, { blend: 0.5 }, { sigma: 1.5 }, { sigma: 1.5, bulging: 'solid-angle' as const }]) {
      expect(maxAbsDiff(d.deformF64(bar.pose, p), base), JSON.stringify(p)).toBeGreaterThan(1e-4);
    }
    // With σ = 0 the bulging mode does not matter.
    expect(maxAbsDiff(d.deformF64(bar.pose, { bulging: 'none' }), base)).toBe(0);
    // No hidden state: the same call twice gives the same answer.
    expect(maxAbsDiff(d.deformF64(bar.pose, { blend: 0.5, sigma: 1 }), d.deformF64(bar.pose, { blend: 0.5, sigma: 1 }))).toBe(0);
  });
});

describe('progress, cancel and shards in 3D', () => {
  it('compute reports increasing progress ending at the total, and matches create', async () => {
    const bar = loadModel('bar');
    const cage = Cage.mesh(bar.cage, bar.faces);
    const pts = subset(bar.mesh, 300);
    const seen: [number, number][] = [];
    const a = await CageDeformer.compute(cage, pts, { chunk: 64, onProgress: (done, total) => seen.push([done, total]) });
    expect(seen).toEqual([[64, 300], [128, 300], [192, 300], [256, 300], [300, 300]]);
    const b = CageDeformer.create(cage, pts);
    expect(a.count).toBe(300);
    expect(maxAbsDiff(a.deform(bar.pose), b.deform(bar.pose))).toBe(0);
  });

  it('aborting mid-way rejects with code cancelled; an aborted signal stops before any work', async () => {
    const bar = loadModel('bar');
    const cage = Cage.mesh(bar.cage, bar.faces);
    const pts = subset(bar.mesh, 300);
    const ctl = new AbortController();
    const seen: number[] = [];
    const job = CageDeformer.compute(cage, pts, {
      chunk: 32,
      signal: ctl.signal,
      onProgress: (done) => {
        seen.push(done);
        if (done >= 128) ctl.abort();
      },
    });
    await expect(job).rejects.toBeInstanceOf(SomiglianaError);
    await expect(job).rejects.toMatchObject({ code: 'cancelled', message: expect.stringMatching(/CageDeformer\.compute: computation cancelled/) });
    expect(seen).toEqual([32, 64, 96, 128]);
    const pre = new AbortController();
    pre.abort();
    let calls = 0;
    await expect(CageDeformer.compute(cage, pts, { signal: pre.signal, onProgress: () => calls++ })).rejects.toMatchObject({ code: 'cancelled' });
    expect(calls).toBe(0);
    // The module is fine afterwards.
    expect(CageDeformer.create(cage, pts.subarray(0, 30)).count).toBe(10);
  });

  it('shards joined equal the whole, a frame serves every shard, and errors keep global indices', async () => {
    const bar = loadModel('bar');
    const cage = Cage.mesh(bar.cage, bar.faces);
    const pts = subset(bar.mesh, 300);
    const params = { blend: 0.5, sigma: 1.5 };
    for (const method of METHODS) {
      const whole = CageDeformer.create(cage, pts, { method, precision: 'f64' });
      const a = await CageDeformer.compute(cage, pts, { method, precision: 'f64', range: [0, 130], chunk: 50 });
      const b = CageDeformer.create(cage, pts, { method, precision: 'f64', range: [130, 300] });
      expect([a.start, a.count, b.start, b.count]).toEqual([0, 130, 130, 170]);
      const joined = new Float64Array([...a.deformF64(bar.pose, params), ...b.deformF64(bar.pose, params)]);
      expect(maxAbsDiff(joined, whole.deformF64(bar.pose, params))).toBe(0);
      const frame = a.frame(bar.pose, params);
      const viaFrame = new Float64Array([...a.deformF64(frame), ...b.deformF64(frame)]);
      expect(maxAbsDiff(viaFrame, joined)).toBe(0);
      frame.dispose();
      expect(maxAbsDiff(b.row(0), whole.row(130))).toBe(0);
    }
    const bad = pts.slice();
    bad.set([9, 9, 9], 3 * 140);
    bad.set([0, 0, 9], 3 * 200);
    expectError(() => CageDeformer.create(cage, bad, { range: [130, 300] }), SomiglianaError, 'points-outside', /2 of 170 points .*\(first: 140, 200\)/);
    // A shard that leaves them out is fine.
    expect(CageDeformer.create(cage, bad, { range: [0, 140] }).count).toBe(140);
  });
});

describe('the sample models', () => {
  const names = JSON.parse(readFileSync(join(MODELS, 'index.json'), 'utf8')) as { name: string; cageVertices: number; cageFaces: number }[];
  for (const info of names) {
    it(`${info.name}: partition of unity inside the cage, and the stored bytes`, () => {
      const m = loadModel(info.name);
      const cage = Cage.mesh(m.cage, m.faces);
      expect([cage.vertexCount, cage.faceCount, cage.reoriented]).toEqual([info.cageVertices, info.cageFaces, false]);
      const pts = subset(m.mesh, 150);
      const n = pts.length / 3;
      expect(Array.from(cage.inside(pts)).every((x) => x === 1)).toBe(true);
      const [V, F] = [info.cageVertices, info.cageFaces];
      const row = { somigliana: 9 * V + 4 * F, green: V + F, mvc: V };
      for (const method of METHODS) {
        const d = CageDeformer.create(cage, pts, { method });
        expect(d.rowLength).toBe(row[method]);
        expect(d.bytes).toBe(4 * n * row[method]);
        for (const nu of [0, 0.3, 0.45]) expect(d.partitionOfUnityError(nu), `${method} f32 ν=${nu}`).toBeLessThan(1e-6);
        const e = CageDeformer.create(cage, pts, { method, precision: 'f64' });
        expect(e.bytes).toBe(8 * n * row[method]);
        for (const nu of [0, 0.3, 0.45]) expect(e.partitionOfUnityError(nu), `${method} f64 ν=${nu}`).toBeLessThan(1e-9);
        // The rest pose reproduces the mesh vertices.
        expect(maxAbsDiff(e.deformF64(m.cage), pts), method).toBeLessThan(1e-8 * bbox(m.cage).diameter);
        // And the bend pose gives finite, moved points.
        const moved = e.deformF64(m.pose);
        expect(moved.every(Number.isFinite)).toBe(true);
        d.dispose();
        e.dispose();
      }
    });
  }
});

// A deformed cage may collapse faces (a vertex dragged onto another, the cage flattened):
// collapsed faces contribute nothing and follow the global rotation, so points stay finite.
function interiorOfCube(): number[] {
  const out: number[] = [];
  for (const x of [0.2, 0.5, 0.8]) for (const y of [0.25, 0.6]) for (const z of [0.3, 0.7]) out.push(x * CUBE[18], y * CUBE[19], z * CUBE[20]);
  return out;
}

describe('degenerate deformed cages give finite points', () => {
  it('a deformed cube with vertex 0 merged into vertex 1, and one flattened to z = 0', () => {
    const cage = Cage.mesh(CUBE, CUBE_FACES);
    const merged = CUBE.map((x, i) => (i < 3 ? CUBE[3 + i] : x));
    const flat = CUBE.map((x, i) => (i % 3 === 2 ? 0 : x));
    const pts = interiorOfCube();
    for (const pose of [merged, flat]) {
      for (const [method, params] of [['green', {}], ['somigliana', { blend: 0.5, sigma: 1 }], ['somigliana', {}], ['mvc', {}]] as const) {
        const d = CageDeformer.create(cage, pts, { method });
        const out = d.deform(pose, params);
        expect(out.every(Number.isFinite), `${method} ${JSON.stringify(params)}`).toBe(true);
        d.dispose();
      }
    }
  });

  it('a 2D square with vertex 0 merged into vertex 1', () => {
    const sq = Cage.polygon([0, 0, 2, 0, 2, 2, 0, 2]);
    for (const method of ['somigliana', 'green', 'mvc'] as const) {
      const d = CageDeformer.create(sq, [1, 1, 0.5, 1.5], { method });
      for (const params of [{}, { blend: 1, sigma: 2, bulging: 'solid-angle' as const }]) {
        expect(d.deform([2, 0, 2, 0, 2, 2, 0, 2], params).every(Number.isFinite), `${method}`).toBe(true);
      }
    }
  });
});

// Face indices must be whole numbers in range: no silent coercion by Uint32Array.from.
describe('face indices that are not valid u32 integers are refused', () => {
  it('rejects NaN, fractional and ≥ 2³² indices', () => {
    for (const bad of [NaN, 0.5, 2 ** 32, 2 ** 32 + 3]) {
      const f = CUBE_FACES.slice();
      f[0] = bad;
      expectError(() => Cage.mesh(CUBE, f), CageError, 'index-out-of-range', /cage face 0/);
    }
  });
});

// Random and malformed 3D input (never a trap, only typed errors): tests/prop-api.test.ts.
