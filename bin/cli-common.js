// What the CLI's commands share: usage errors, reading small OBJ files (cages) through the
// library, the cage an OBJ describes, and option parsing.
import { readFileSync } from 'node:fs';

/** A bad command line: printed as one line, exit status 2. */
export class UsageError extends Error {}

/** Parses a small OBJ file (a cage or a pose) with the library. */
export function readObj(lib, path) {
  let text;
  try {
    text = readFileSync(path, 'utf8');
  } catch (e) {
    throw new Error(`${path}: cannot read (${e.code ?? e.message})`);
  }
  return lib.parseObj(text, path);
}

/** Cage positions and faces from an OBJ, in the cage's dimension (2D: `order` is the boundary loop). */
export function cageFrom(lib, obj, path) {
  if (obj.dim === 2) {
    let loop;
    if (obj.faces.length === 1 && obj.lines.length === 0) loop = obj.faces[0];
    else if (obj.faces.length === 0 && obj.lines.length === 1) {
      loop = obj.lines[0];
      if (loop.length < 2 || loop[0] !== loop[loop.length - 1]) {
        throw new Error(`${path}: the 'l' polyline of a 2D cage must be closed (end at its first vertex)`);
      }
      loop = loop.slice(0, -1);
    } else {
      throw new Error(`${path}: a 2D cage must be one polygon face or one closed 'l' polyline; found ${obj.faces.length} faces and ${obj.lines.length} polylines`);
    }
    const p = lib.objPositions(obj, 2);
    const used = new Set(loop);
    if (used.size !== loop.length) throw new Error(`${path}: the 2D cage boundary visits a vertex twice`);
    if (used.size !== p.length / 2) {
      throw new Error(`${path}: the 2D cage has ${p.length / 2} vertices but its boundary uses ${used.size}; remove unused vertices`);
    }
    return { dim: 2, positions: reorder(p, loop, 2), faces: null, order: loop };
  }
  if (obj.faces.length === 0) throw new Error(`${path}: a 3D cage needs triangle faces ('f' records); found none`);
  return { dim: 3, positions: obj.positions, faces: lib.objTriangles(obj), order: null, faceRecord: lib.faceRecords(obj.faces) };
}

/** Positions in the cage's vertex order (the 2D boundary loop), `dim` per vertex. */
export function reorder(pos, order, dim) {
  if (!order) return pos;
  const out = new Float64Array(order.length * dim);
  order.forEach((v, i) => {
    for (let k = 0; k < dim; k++) out[dim * i + k] = pos[dim * v + k];
  });
  return out;
}

/** The validated library cage of `c` (from `cageFrom`); errors name the file and use its 1-based `v` and `f` numbers. */
export function libraryCage(lib, c, path) {
  try {
    return c.dim === 2 ? lib.Cage.polygon(c.positions) : lib.Cage.mesh(c.positions, c.faces);
  } catch (e) {
    if (!(e instanceof lib.CageError)) throw e;
    const origin = { name: path, faceRecord: c.faceRecord, vertexRecord: c.order ?? undefined };
    throw new Error(lib.describeCageError(e, origin, c.dim === 2 ? null : c.faces, c.positions.length / c.dim).message);
  }
}

/** A number option checked by `ok`; `range` says what is accepted. */
export function number(flag, v, ok, range) {
  const x = Number(v);
  if (v.trim() === '' || !Number.isFinite(x) || !ok(x)) throw new UsageError(`${flag} must be ${range}, got '${v}'`);
  return x;
}

/** A whole number option ≥ `min`. */
export function whole(flag, v, min) {
  if (!/^\d+$/.test(v.trim()) || Number(v) < min || !Number.isSafeInteger(Number(v))) {
    throw new UsageError(`${flag} must be a whole number ≥ ${min}, got '${v}'`);
  }
  return Number(v);
}

/** A byte count for messages: MB with one decimal, or kB below 0.1 MB. */
export function size(bytes) {
  if (bytes < 1e3) return `${bytes} bytes`;
  return bytes >= 1e5 ? `${(bytes / 1e6).toFixed(1)} MB` : `${(bytes / 1e3).toFixed(1)} kB`;
}
