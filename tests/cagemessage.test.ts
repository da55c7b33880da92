// Cage errors in a file's own numbers (describeCageError): the library names elements 0-based
// in the arrays it was given; the message is rewritten with the file's 1-based v and f records,
// through polygons split into triangles and a 2D boundary listed in another order.
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageError, describeCageError, faceRecords, init, objTriangles, parseObj } from '../web/src/index.ts';
import { CUBE, CUBE_FACES } from './helpers.ts';

beforeAll(async () => {
  await init();
});

function cageError(f: () => unknown): CageError {
  try {
    f();
  } catch (e) {
    if (e instanceof CageError) return e;
    throw e;
  }
  throw new Error('expected a CageError');
}

/** Two unit cubes overlapping in [0.5, 1]³, as one cage (faces 0–11 and 12–23). */
function overlapping(): { positions: number[]; faces: number[] } {
  const positions = [...CUBE, ...CUBE.map((x) => x + 0.5)];
  return { positions, faces: [...CUBE_FACES, ...CUBE_FACES.map((i) => i + 8)] };
}

describe('describeCageError', () => {
  it('renumbers intersecting faces from 1 and lists them 0-based for drawing', () => {
    const { positions, faces } = overlapping();
    const e = cageError(() => Cage.mesh(positions, faces));
    expect(e.code).toBe('self-intersection');
    const pairs = [...e.message.matchAll(/(\d+) and (\d+)/g)].map((m) => [Number(m[1]), Number(m[2])]);
    expect(pairs.length).toBeGreaterThan(0);
    const p = describeCageError(e, { name: 'two.obj' }, faces);
    expect(p.message.startsWith('two.obj: cage faces intersect')).toBe(true);
    expect(p.message).toMatch(/\(numbered from 1 as in the OBJ file\)$/);
    const renamed = [...p.message.matchAll(/(\d+) and (\d+)/g)].map((m) => [Number(m[1]), Number(m[2])]);
    expect(renamed).toEqual(pairs.map(([a, b]) => [a + 1, b + 1]));
    expect(p.faces).toEqual([...new Set(pairs.flat())].sort((a, b) => a - b));
    // One face of each cube in every pair.
    for (const [a, b] of pairs) expect(a < 12 && b >= 12).toBe(true);
  });

  it('names the f record of a triangle split from a polygon', () => {
    // The cube as six quads (f records 1–6); the third quad's vertex order reversed.
    const quads = ['1 2 4 3', '5 7 8 6', '1 5 6 2', '3 4 8 7', '1 3 7 5', '2 6 8 4'];
    const v = [0, 1].flatMap((z) => [0, 1].flatMap((y) => [0, 1].map((x) => `v ${x} ${y} ${z}`)));
    const f = quads.map((q, i) => `f ${i === 2 ? q.split(' ').reverse().join(' ') : q}`);
    const obj = parseObj([...v, ...f].join('\n'), 'quads.obj');
    const tris = objTriangles(obj);
    const e = cageError(() => Cage.mesh(obj.positions, tris));
    expect(e.code).toBe('inconsistent-orientation');
    const [a, b] = /faces (\d+) and (\d+)/.exec(e.message)!.slice(1).map(Number);
    const records = faceRecords(obj.faces)!;
    const p = describeCageError(e, { name: 'quads.obj', faceRecord: records }, tris);
    expect(p.message).toContain(`faces ${records[a] + 1} and ${records[b] + 1}`);
    expect([records[a], records[b]]).toContain(2);
    expect(p.message).toMatch(/numbered from 1 as in the OBJ file's f records/);
  });

  it('names 2D vertices by their v record when the boundary lists them in another order', () => {
    // The file lists the bow tie's vertices as 4 3 2 1 in its boundary; edges cross.
    const pos = [0, 0, 1, 1, 1, 0, 0, 1]; // boundary order
    const e = cageError(() => Cage.polygon(pos));
    expect(e.code).toBe('self-intersection');
    const p = describeCageError(e, { name: 'tie.obj', vertexRecord: [3, 2, 1, 0] }, null, 4);
    // Boundary edges 0–1 and 2–3 are the file's vertices 4–3 and 2–1.
    expect(p.message).toContain('edges 4–3 and 2–1 intersect');
    expect(p.faces).toEqual([0, 2]);
  });
});
