// The editor's coordinate store (web/demo/editor/coordcache.ts), the parts that run without a
// browser: which entries the byte budget drops (least recently used first), and the key, which
// changes with every input of a precompute and with nothing else. The IndexedDB side and the
// reload are checked in the browser (tests/browser/editor-cache.spec.mjs).
import { beforeAll, describe, expect, it } from 'vitest';
import { coordinateKey, evictions } from '../web/demo/editor/coordcache.ts';
import { init } from '../web/src/index.ts';
import { CUBE, CUBE_FACES } from './helpers.ts';

beforeAll(async () => {
  await init();
});

describe('evictions', () => {
  const e = (key: string, bytes: number, used: number) => ({ key, bytes, used });
  it('drops the least recently used entries until the new one fits', () => {
    const all = [e('b', 300, 20), e('a', 300, 10), e('c', 300, 30)];
    expect(evictions(all, 100, 1000)).toEqual([]);
    expect(evictions(all, 200, 1000)).toEqual(['a']);
    expect(evictions(all, 500, 1000)).toEqual(['a', 'b']);
    expect(evictions(all, 1000, 1000)).toEqual(['a', 'b', 'c']);
  });
  it('stores nothing larger than the budget', () => {
    expect(evictions([e('a', 1, 1)], 1001, 1000)).toBeNull();
  });
});

describe('coordinateKey', () => {
  const mesh = [0.5, 0.5, 0.5, 1, 1, 1.5];
  it('is a SHA-256 that changes with the mesh, the cage, the method and the precision', async () => {
    const base = await coordinateKey(mesh, CUBE, CUBE_FACES, 'somigliana', 'f32');
    expect(base).toMatch(/^[0-9a-f]{64}$/);
    expect(await coordinateKey(Float32Array.from(mesh), Float64Array.from(CUBE), Uint32Array.from(CUBE_FACES), 'somigliana', 'f32')).toBe(base);
    const others = [
      await coordinateKey([...mesh.slice(0, 5), 1.5000001], CUBE, CUBE_FACES, 'somigliana', 'f32'),
      await coordinateKey(mesh, CUBE.map((x, i) => (i === 4 ? x + 1e-9 : x)), CUBE_FACES, 'somigliana', 'f32'),
      await coordinateKey(mesh, CUBE, [...CUBE_FACES.slice(3), ...CUBE_FACES.slice(0, 3)], 'somigliana', 'f32'),
      await coordinateKey(mesh, CUBE, CUBE_FACES, 'green', 'f32'),
      await coordinateKey(mesh, CUBE, CUBE_FACES, 'somigliana', 'f64'),
    ];
    expect(new Set([base, ...others]).size).toBe(6);
  });
});
