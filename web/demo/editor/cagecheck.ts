// Cage checks as the editor shows them: the library's `Cage.mesh` validates a cage (rest or
// deformed) and its `CageError` names faces, edges and vertices 0-based, as in the flat arrays.
// Here the message is renumbered 1-based, as an OBJ file numbers its `v` and `f` records, names
// the file the cage came from, and the faces at fault are collected to be drawn in red.
import { Cage, CageError } from '../../src/index.ts';
import type { MeshArrays } from './io.ts';

/** A cage problem: a message with 1-based numbers, and the faces and vertices (0-based) it is about. */
export interface CageProblem {
  code: string;
  message: string;
  faces: number[];
  vertices: number[];
}

/** Where a cage's numbers come from: its file name, and (for OBJ polygons) the record of each triangle. */
export interface CageOrigin {
  /** The file name, or a phrase such as "the edited cage". */
  name: string;
  /** 0-based `f` record of each triangle, when the file's polygons were split into triangles. */
  faceRecord?: Uint32Array;
}

/** The 0-based OBJ face record of each triangle of `objFaces` split into a fan (see `objTriangles`). */
export function faceRecords(objFaces: number[][]): Uint32Array | undefined {
  if (objFaces.every((f) => f.length === 3)) return undefined;
  const out: number[] = [];
  objFaces.forEach((f, k) => {
    for (let i = 2; i < f.length; i++) out.push(k);
  });
  return Uint32Array.from(out);
}

/** Triangles using vertex `v` or the edge `a`–`b`. */
function facesWith(faces: ArrayLike<number>, test: (a: number, b: number, c: number) => boolean): number[] {
  const out: number[] = [];
  for (let f = 0; f < faces.length / 3; f++) if (test(faces[3 * f], faces[3 * f + 1], faces[3 * f + 2])) out.push(f);
  return out;
}

/**
 * A `CageError` of `Cage.mesh` as the editor shows it: "<file>: <what>", its numbers 1-based.
 * `faces` are the cage's triangles (to find the faces around a named edge or vertex).
 */
export function describeCageError(e: CageError, origin: CageOrigin, faces: ArrayLike<number>): CageProblem {
  const badFaces = new Set<number>();
  const badVertices = new Set<number>();
  const face = (d: string): string => {
    const t = Number(d);
    badFaces.add(t);
    return String((origin.faceRecord ? origin.faceRecord[t] : t) + 1);
  };
  const vertex = (d: string): string => {
    const v = Number(d);
    badVertices.add(v);
    for (const f of facesWith(faces, (a, b, c) => a === v || b === v || c === v)) badFaces.add(f);
    return String(v + 1);
  };
  const edge = (a: string, b: string): string => {
    const [i, j] = [Number(a), Number(b)];
    badVertices.add(i).add(j);
    const on = (x: number, y: number): boolean => (x === i && y === j) || (x === j && y === i);
    for (const f of facesWith(faces, (p, q, r) => on(p, q) || on(q, r) || on(r, p))) badFaces.add(f);
    return `${i + 1}–${j + 1}`;
  };
  const rules: Record<string, [RegExp, (...d: string[]) => string][]> = {
    'self-intersection': [[/\(faces ([\d, and…]+)\)/, (list) => `(faces ${list.replace(/\d+/g, face)})`]],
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
  for (const [re, f] of rules[e.code] ?? []) text = text.replace(re, (_m: string, ...d: string[]) => f(...d.slice(0, 2)));
  const numbered = badFaces.size || badVertices.size ? ` (numbered from 1 as in the OBJ file${origin.faceRecord ? "'s f records" : ''})` : '';
  return { code: e.code, message: `${origin.name}: ${text}${numbered}`, faces: [...badFaces].sort((a, b) => a - b), vertices: [...badVertices].sort((a, b) => a - b) };
}

/** Mesh vertices outside a valid cage, as a problem naming the mesh file (null when all are inside). */
export function pointsOutside(cage: Cage, mesh: MeshArrays, meshName: string): CageProblem | null {
  const inside = cage.inside(mesh.positions);
  let outside = 0;
  let first = -1;
  for (let i = 0; i < inside.length; i++) {
    if (!inside[i]) {
      outside++;
      if (first < 0) first = i;
    }
  }
  if (outside === 0) return null;
  const p = Array.from(mesh.positions.subarray(3 * first, 3 * first + 3), (x) => x.toPrecision(4)).join(', ');
  return {
    code: 'points-outside',
    message: `${meshName}: ${outside} of ${inside.length} mesh vertices lie outside the cage (the first is vertex ${first + 1}, at ${p}); the cage must enclose the whole mesh`,
    faces: [],
    vertices: [],
  };
}

/** Validates a cage with `Cage.mesh`: the validated cage (the caller owns it), or the problem. */
export function checkCage(positions: ArrayLike<number>, faces: ArrayLike<number>, origin: CageOrigin): { cage: Cage } | { problem: CageProblem } {
  try {
    return { cage: Cage.mesh(positions, faces) };
  } catch (e) {
    if (e instanceof CageError) return { problem: describeCageError(e, origin, faces) };
    throw e;
  }
}

/** Validates a deformed cage (a pose): null when it is a valid cage, else the problem (shown as a warning). */
export function checkPose(positions: ArrayLike<number>, faces: ArrayLike<number>, origin: CageOrigin): CageProblem | null {
  const r = checkCage(positions, faces, origin);
  if ('cage' in r) {
    r.cage.dispose();
    return null;
  }
  return r.problem;
}
