/**
 * Wavefront OBJ reading and writing, as the CLI and the demos need it.
 *
 * Reads `v` records (x y z, optional w ignored), `f` records (polygons; 1-based or negative
 * indices; `v`, `v/vt`, `v//vn`, `v/vt/vn` forms) and `l` records (polylines). Everything
 * else is kept verbatim so that `writeObj` can put moved vertices back into the same file.
 */

/** A malformed OBJ file; the message names the file and the line. */
export class ObjError extends Error {
  readonly code = 'bad-obj';
  readonly file: string;
  readonly line: number;
  constructor(file: string, line: number, message: string) {
    super(`${file}:${line}: ${message}`);
    this.name = 'ObjError';
    this.file = file;
    this.line = line;
  }
}

export interface ObjData {
  /** Vertex positions, xyz per vertex, in file order. */
  positions: Float64Array;
  /** Polygons (0-based vertex indices), in file order. */
  faces: number[][];
  /** Polylines (0-based vertex indices), in file order. */
  lines: number[][];
  /** 2 when every vertex has z = 0, else 3. */
  dim: 2 | 3;
  /** The file's text lines, for writing back with moved vertices. */
  text: string[];
}

/** The record of one OBJ line, as `parseObjLine` reads it. */
export type ObjRecord =
  /** A vertex: its x, y and z (a fourth number, w, is ignored). */
  | { kind: 'v'; x: number; y: number; z: number }
  /** A polygon (`f`) or polyline (`l`): its 0-based vertex indices. */
  | { kind: 'f' | 'l'; indices: number[] };

const NUMBER = /^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/;

function parseIndex(tok: string, count: number, file: string, line: number): number {
  const head = tok.split('/')[0];
  if (!/^[-+]?\d+$/.test(head)) throw new ObjError(file, line, `bad vertex index '${tok}'`);
  const i = parseInt(head, 10);
  if (i === 0) throw new ObjError(file, line, `vertex index 0 is not valid (OBJ indices start at 1)`);
  const idx = i > 0 ? i - 1 : count + i;
  if (idx < 0 || idx >= count) {
    throw new ObjError(file, line, `vertex index ${i} refers to a vertex not defined before this line (${count} so far)`);
  }
  return idx;
}

/**
 * Reads one line of an OBJ file: a `v` record's coordinates, or an `f` or `l` record's 0-based
 * vertex indices (checked against the `count` vertices defined before the line); `null` for
 * a blank or comment line and for the records that are kept verbatim (vt, vn, g, o, s, usemtl,
 * mtllib, …). `parseObj` reads a whole text with it, the CLI a file streamed line by line, so
 * both check the same and say the same. A malformed record throws an `ObjError` naming `file`
 * and `line` (1-based).
 */
export function parseObjLine(text: string, count: number, file: string, line: number): ObjRecord | null {
  const raw = text.replace(/#.*/, '').trim();
  if (raw === '') return null;
  const tok = raw.split(/\s+/);
  switch (tok[0]) {
    case 'v': {
      if (tok.length < 4) throw new ObjError(file, line, `vertex needs 3 coordinates, found ${tok.length - 1}`);
      const xyz = [0, 0, 0];
      for (let k = 1; k <= 3; k++) {
        const x = Number(tok[k]);
        if (!Number.isFinite(x) || !NUMBER.test(tok[k])) throw new ObjError(file, line, `bad vertex coordinate '${tok[k]}'`);
        xyz[k - 1] = x;
      }
      return { kind: 'v', x: xyz[0], y: xyz[1], z: xyz[2] };
    }
    case 'f':
      if (tok.length < 4) throw new ObjError(file, line, `face needs at least 3 vertices, found ${tok.length - 1}`);
      return { kind: 'f', indices: tok.slice(1).map((t) => parseIndex(t, count, file, line)) };
    case 'l':
      if (tok.length < 3) throw new ObjError(file, line, `line needs at least 2 vertices, found ${tok.length - 1}`);
      return { kind: 'l', indices: tok.slice(1).map((t) => parseIndex(t, count, file, line)) };
    default:
      return null;
  }
}

/** Parses OBJ text. `file` is used in error messages. */
export function parseObj(source: string, file = '<obj>'): ObjData {
  const text = source.split(/\r?\n/);
  const pos: number[] = [];
  const faces: number[][] = [];
  const lines: number[][] = [];
  for (let n = 0; n < text.length; n++) {
    const r = parseObjLine(text[n], pos.length / 3, file, n + 1);
    if (r === null) continue;
    if (r.kind === 'v') pos.push(r.x, r.y, r.z);
    else (r.kind === 'f' ? faces : lines).push(r.indices);
  }
  if (pos.length === 0) throw new ObjError(file, text.length, 'no vertices (`v` records) found');
  let flat = true;
  for (let i = 2; i < pos.length; i += 3) if (pos[i] !== 0) flat = false;
  return { positions: Float64Array.from(pos), faces, lines, dim: flat ? 2 : 3, text };
}

function fmt(x: number): string {
  return x.toPrecision(12);
}

/**
 * Writes `data` back with its vertices replaced by `positions` (`dim` per vertex, the
 * file's vertex order), 12 significant digits; every other line is unchanged.
 */
export function writeObj(data: ObjData, positions: ArrayLike<number>, dim: 2 | 3 = 3): string {
  const n = data.positions.length / 3;
  if (positions.length !== n * dim) {
    throw new Error(`writeObj: ${positions.length} numbers given for ${n} vertices of dimension ${dim}`);
  }
  let v = 0;
  const out = data.text.map((line) => {
    if (!/^\s*v\s/.test(line)) return line;
    const x = positions[v * dim];
    const y = positions[v * dim + 1];
    const z = dim === 3 ? positions[v * dim + 2] : 0;
    v++;
    return `v ${fmt(x)} ${fmt(y)} ${fmt(z)}`;
  });
  return out.join('\n');
}

/** Flat xyz or xy positions from OBJ data (xyz itself for `dim` 3). */
export function objPositions(data: Pick<ObjData, 'positions'>, dim: 2 | 3): Float64Array {
  if (dim === 3) return data.positions;
  const n = data.positions.length / 3;
  const out = new Float64Array(2 * n);
  for (let i = 0; i < n; i++) {
    out[2 * i] = data.positions[3 * i];
    out[2 * i + 1] = data.positions[3 * i + 1];
  }
  return out;
}

/**
 * The polygons of OBJ data as triangles, 3 indices (0-based) per triangle in file order: each
 * polygon `a b c d …` becomes the fan `a b c`, `a c d`, …, which keeps its orientation. Exact for
 * convex polygons (what cages and most meshes hold); a concave polygon may need a finer split.
 * Lines (`l`) are left out. `Cage.mesh` and the 3D deformers take this form.
 */
export function objTriangles(data: Pick<ObjData, 'faces'>): Uint32Array {
  let count = 0;
  for (const f of data.faces) count += Math.max(0, f.length - 2);
  const out = new Uint32Array(3 * count);
  let at = 0;
  for (const f of data.faces) {
    for (let k = 1; k + 1 < f.length; k++) {
      out[at++] = f[0];
      out[at++] = f[k];
      out[at++] = f[k + 1];
    }
  }
  return out;
}
