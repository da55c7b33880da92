// The OBJ helpers that every reader of the library shares: fan triangulation of polygons
// (quads, pentagons, negative and slashed indices, lines left out), and the wasm core compiled
// once for the page and the workers.
import { describe, expect, it } from 'vitest';
import { Cage, compileWasm, init, objTriangles, parseObj } from '../web/src/index.ts';

describe('objTriangles', () => {
  it('fans a triangle, a quad and a pentagon in file order, keeping the orientation', () => {
    const obj = parseObj(
      ['v 0 0 0', 'v 1 0 0', 'v 1 1 0', 'v 0 1 0', 'v 0.5 1.5 0', 'f 1 2 3', 'f 1 2 3 4', 'f 1 2 3 5 4'].join('\n'),
      'fan.obj',
    );
    expect(Array.from(objTriangles(obj))).toEqual([0, 1, 2, 0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 2, 4, 0, 4, 3]);
  });

  it('reads negative (relative) and v/vt/vn indices like positive ones, and leaves lines out', () => {
    const obj = parseObj(['v 0 0 0', 'v 1 0 0', 'v 1 1 0', 'v 0 1 0', 'f -4/1/1 -3/2/2 -2//3 -1', 'l 1 2 3'].join('\n'), 'neg.obj');
    expect(Array.from(objTriangles(obj))).toEqual([0, 1, 2, 0, 2, 3]);
  });

  it('gives no triangles for no faces', () => {
    expect(objTriangles({ faces: [] })).toHaveLength(0);
  });

  it('turns a quad cube into a closed cage that Cage.mesh accepts, with positive volume', async () => {
    await init();
    const cube = parseObj(
      [
        'v 0 0 0', 'v 1 0 0', 'v 1 1 0', 'v 0 1 0', 'v 0 0 1', 'v 1 0 1', 'v 1 1 1', 'v 0 1 1',
        'f 1 4 3 2', 'f 5 6 7 8', 'f 1 2 6 5', 'f 2 3 7 6', 'f 3 4 8 7', 'f 4 1 5 8',
      ].join('\n'),
      'cube.obj',
    );
    const faces = objTriangles(cube);
    expect(faces).toHaveLength(36);
    const cage = Cage.mesh(cube.positions, faces);
    try {
      expect(Array.from(cage.inside([0.5, 0.5, 0.5, 1.5, 0.5, 0.5]))).toEqual([1, 0]);
    } finally {
      cage.dispose();
    }
  });
});

describe('compileWasm', () => {
  it('compiles the core once and caches the module', async () => {
    const a = compileWasm();
    expect(compileWasm()).toBe(a);
    const m = await a;
    expect(m).toBeInstanceOf(WebAssembly.Module);
    expect(WebAssembly.Module.exports(m).length).toBeGreaterThan(0);
  });
});
