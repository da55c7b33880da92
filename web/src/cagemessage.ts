/**
 * Cage errors in a file's own numbers.
 *
 * `Cage.polygon` / `Cage.mesh` name faces, edges and vertices 0-based, as in the flat arrays
 * they were given. A person looks at a file, which numbers its `v` and `f` records from 1 and
 * may hold polygons that were split into triangles or a 2D boundary listed in another order;
 * {@link describeCageError} rewrites the message in those numbers, names the file, and lists
 * the faces and vertices at fault (0-based, in the arrays' numbering) so that a page can draw
 * them. The CLI and the editor both use it.
 */

import type { CageError } from './errors.js';

/** Where a cage's numbers come from. */
export interface CageOrigin {
  /** The file name, or a phrase such as "the edited cage"; it starts the message. */
  name: string;
  /** 0-based `f` record of each triangle, when the file's polygons were split into triangles. */
  faceRecord?: Uint32Array;
  /** 0-based `v` record of each cage vertex, when the cage lists the file's vertices in another order (a 2D boundary). */
  vertexRecord?: ArrayLike<number>;
}

/** A cage error as a person reads it: 1-based numbers naming the file, and the elements at fault (0-based). */
export interface CageProblem {
  code: string;
  message: string;
  /** Triangles (3D) or edges (2D) at fault, 0-based in the arrays given to the library. */
  faces: number[];
  /** Vertices at fault, 0-based in the arrays given to the library. */
  vertices: number[];
}

/** The 0-based `f` record of each triangle of `objFaces` split into a fan (as `objTriangles` splits them); undefined when all are triangles. */
export function faceRecords(objFaces: ArrayLike<number>[]): Uint32Array | undefined {
  if (objFaces.every((f) => f.length === 3)) return undefined;
  const out: number[] = [];
  objFaces.forEach((f, k) => {
    for (let i = 2; i < f.length; i++) out.push(k);
  });
  return Uint32Array.from(out);
}

/** Faces (triangles; `null` for a 2D polygon, whose face k is the edge k–k+1) using vertex `v` or the edge `a`–`b`. */
function facesWith(faces: ArrayLike<number> | null, n: number, test: (ends: number[]) => boolean): number[] {
  const out: number[] = [];
  if (!faces) {
    for (let k = 0; k < n; k++) if (test([k, (k + 1) % n])) out.push(k);
    return out;
  }
  for (let f = 0; f < faces.length / 3; f++) if (test([faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]])) out.push(f);
  return out;
}

/**
 * A `CageError` of `Cage.mesh` (pass its `faces`) or `Cage.polygon` (pass `faces: null` and the
 * vertex count `vertexCount`) as "<file>: <what>", with the file's 1-based numbers.
 */
export function describeCageError(
  e: CageError,
  origin: CageOrigin,
  faces: ArrayLike<number> | null,
  vertexCount = faces ? 0 : Number.NaN,
): CageProblem {
  const badFaces = new Set<number>();
  const badVertices = new Set<number>();
  const vnum = (v: number): string => String((origin.vertexRecord ? origin.vertexRecord[v] : v) + 1);
  const face = (d: string): string => {
    const t = Number(d);
    badFaces.add(t);
    return String((origin.faceRecord ? origin.faceRecord[t] : t) + 1);
  };
  const vertex = (d: string): string => {
    const v = Number(d);
    badVertices.add(v);
    for (const f of facesWith(faces, vertexCount, (ends) => ends.includes(v))) badFaces.add(f);
    return vnum(v);
  };
  const edge = (a: string, b: string): string => {
    const [i, j] = [Number(a), Number(b)];
    badVertices.add(i).add(j);
    const on = (x: number, y: number): boolean => (x === i && y === j) || (x === j && y === i);
    for (const f of facesWith(faces, vertexCount, (t) => t.some((x, k) => on(x, t[(k + 1) % t.length])))) badFaces.add(f);
    return `${vnum(i)}–${vnum(j)}`;
  };
  const rules: Record<string, [RegExp, (...d: string[]) => string][]> = {
    'self-intersection': [
      [/\(faces ([\d, and…]+)\)/, (list) => `(faces ${list.replace(/\d+/g, face)})`],
      [/edges (\d+)–(\d+) and (\d+)–(\d+)/, (a, b, c, d) => `edges ${edge(a, b)} and ${edge(c, d)}`],
    ],
    'zero-length-edge': [[/edge (\d+)–(\d+)/, (a, b) => `edge ${edge(a, b)}`]],
    'inconsistent-orientation': [[/\bfaces (\d+) and (\d+)/, (a, b) => `faces ${face(a)} and ${face(b)}`]],
    'degenerate-face': [[/\bface (\d+)/, (a) => `face ${face(a)}`]],
    'index-out-of-range': [
      [/\bface (\d+)/, (a) => `face ${face(a)}`],
      [/\bvertex (\d+)/, (a) => `vertex ${Number(a) + 1}`],
    ],
    'duplicate-vertex': [[/\bvertices (\d+) and (\d+)/, (a, b) => `vertices ${vertex(a)} and ${vertex(b)}`]],
    'unused-vertex': [[/\bvertex (\d+)/, (a) => `vertex ${vertex(a)}`]],
    'non-finite': [[/\bvertex (\d+)/, (a) => `vertex ${vertex(a)}`]],
    'open-edges': [[/(\d+)–(\d+)/g, (a, b) => edge(a, b)]],
    'non-manifold-edge': [[/(\d+)–(\d+)/, (a, b) => edge(a, b)]],
  };
  let text = e.message.replace(/^[A-Za-z.]+: /, '');
  for (const [re, f] of rules[e.code] ?? []) text = text.replace(re, (_m: string, ...d: string[]) => f(...d.slice(0, 4)));
  const records = origin.faceRecord ? "'s f records" : '';
  const numbered = badFaces.size || badVertices.size ? ` (numbered from 1 as in the OBJ file${records})` : '';
  return {
    code: e.code,
    message: `${origin.name}: ${text}${numbered}`,
    faces: [...badFaces].sort((a, b) => a - b),
    vertices: [...badVertices].sort((a, b) => a - b),
  };
}
