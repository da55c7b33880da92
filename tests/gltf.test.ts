// writeGlb (web/src/gltf.ts): the GLB of a baked animation passes the Khronos glTF validator,
// and three's GLTFLoader plays it back: at each frame's time the mesh is that frame (float32).
import { describe, expect, it } from 'vitest';
import { SomiglianaError, writeGlb } from '../web/src/index.ts';
import { expectError, icosphere, maxAbsDiff, rng } from './helpers.ts';
import { glbErrors, playGlb } from './glb.ts';

const SPHERE = icosphere(2);

function frames(rest: ArrayLike<number>, count: number, seed: number): Float64Array[] {
  const r = rng(seed);
  return Array.from({ length: count }, () => Float64Array.from(rest, (x) => 1.5 * x + (r() - 0.5) * 0.4));
}

describe('writeGlb', () => {
  it('writes a valid GLB that three plays back frame by frame (3D triangles)', async () => {
    const f = frames(SPHERE.positions, 7, 3);
    const times = Array.from({ length: 7 }, (_, k) => k / 24);
    const glb = writeGlb({ positions: SPHERE.positions, triangles: SPHERE.faces, frames: f, times });
    expect(await glbErrors(glb)).toEqual([]);
    const played = await playGlb(glb);
    expect(played.morphTargets).toBe(7);
    expect(Array.from(played.times)).toEqual(Array.from(Float32Array.from(times)));
    expect(Array.from(played.triangles)).toEqual(SPHERE.faces);
    for (let k = 0; k < 7; k++) expect(maxAbsDiff(played.frame(k), f[k]), `frame ${k}`).toBeLessThan(1e-6);
    // The check can fail: frame 3 is not frame 4.
    expect(maxAbsDiff(played.frame(3), f[4])).toBeGreaterThan(0.05);
  });

  it('writes 2D positions with z = 0, and points when there are no triangles', async () => {
    const rest = [0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5];
    const f = [rest.map((x) => x * 2), rest.map((x) => x + 1)];
    const glb = writeGlb({ positions: rest, frames: f, times: [0, 0.5], dim: 2 });
    expect(await glbErrors(glb)).toEqual([]);
    const played = await playGlb(glb);
    const xyz = (p: number[]) => p.flatMap((_, i) => (i % 2 === 0 ? [p[i], p[i + 1], 0] : []));
    expect(maxAbsDiff(played.frame(1), xyz(f[1]))).toBeLessThan(1e-6);
    expect(played.triangles.length).toBe(0);
  });

  it('refuses bad input with typed errors that name the frame or triangle', () => {
    const p = SPHERE.positions;
    expectError(() => writeGlb({ positions: p, frames: [], times: [] }), SomiglianaError, 'bad-argument', /no frames/);
    expectError(() => writeGlb({ positions: p, frames: [p, p.slice(3)], times: [0, 1] }), SomiglianaError, 'bad-argument', /frame 1 has 161 vertices; the mesh has 162/);
    expectError(() => writeGlb({ positions: p, frames: [p, p], times: [0, 0] }), SomiglianaError, 'bad-argument', /frame 1's time 0 is not finite and after/);
    expectError(() => writeGlb({ positions: p, triangles: [0, 1, 162], frames: [p], times: [0] }), SomiglianaError, 'bad-argument', /triangle 0 uses vertex 162/);
  });
});
