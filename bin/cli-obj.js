// Streaming OBJ input and output for the CLI: a mesh is read line by line (its vertex
// positions kept, nothing else) and written back line by line with its `v` records replaced,
// so that memory does not grow with the file beyond the positions themselves.
import { closeSync, openSync, readSync, renameSync, statSync, unlinkSync, writeSync } from 'node:fs';
import { StringDecoder } from 'node:string_decoder';
import { createHash } from 'node:crypto';

const BLOCK = 1 << 20;

/**
 * The lines of a file, read in blocks: `next()` gives the next line (without its `\n` and one
 * `\r` before it, as `split(/\r?\n/)` gives them) or `null` after the last one. A file ending
 * with `\n` has an empty last line, as with `split`. `hash`, if given, sees every byte.
 */
export class LineReader {
  constructor(path, hash = null) {
    this.path = path;
    this.fd = openSync(path, 'r');
    this.buf = Buffer.allocUnsafe(BLOCK);
    this.decoder = new StringDecoder('utf8');
    this.hash = hash;
    this.lines = [];
    this.at = 0;
    this.rest = '';
    this.eof = false;
  }

  next() {
    while (this.at >= this.lines.length) {
      if (this.eof) return null;
      this.fill();
    }
    return this.lines[this.at++];
  }

  fill() {
    let n;
    try {
      n = readSync(this.fd, this.buf, 0, BLOCK, null);
    } catch (e) {
      throw new Error(`${this.path}: cannot read (${e.code ?? e.message})`);
    }
    if (n === 0) {
      this.eof = true;
      // The last line (empty when the file ends with a newline) keeps a lone '\r', as split does.
      this.lines = [this.rest + this.decoder.end()];
      this.at = 0;
      this.rest = '';
      closeSync(this.fd);
      this.fd = -1;
      return;
    }
    if (this.hash) this.hash.update(this.buf.subarray(0, n));
    const text = this.rest + this.decoder.write(this.buf.subarray(0, n));
    const parts = text.split('\n');
    this.rest = parts.pop();
    for (let i = 0; i < parts.length; i++) if (parts[i].endsWith('\r')) parts[i] = parts[i].slice(0, -1);
    this.lines = parts;
    this.at = 0;
  }

  close() {
    if (this.fd >= 0) closeSync(this.fd);
    this.fd = -1;
  }
}

/** True for the lines that `writeObj` replaces (the `v` records). */
export function isVertexLine(line) {
  return /^\s*v\s/.test(line);
}

/**
 * Reads a mesh OBJ line by line through the library's `parseObjLine` (the checks and messages
 * of `parseObj`), keeping only what the CLI needs: the positions (xyz per vertex), whether
 * every z is 0, the number of lines and the SHA-256 of the file's bytes. `lib` is the library.
 */
export function scanMesh(path, lib) {
  const hash = createHash('sha256');
  let reader;
  try {
    reader = new LineReader(path, hash);
  } catch (e) {
    throw new Error(`${path}: cannot read (${e.code ?? e.message})`);
  }
  let pos = new Float64Array(3 * 1024);
  let n = 0;
  let lineNo = 0;
  let flat = true;
  try {
    for (let line = reader.next(); line !== null; line = reader.next()) {
      lineNo++;
      const r = lib.parseObjLine(line, n / 3, path, lineNo);
      if (r === null || r.kind !== 'v') continue;
      if (n + 3 > pos.length) {
        const grown = new Float64Array(2 * pos.length);
        grown.set(pos);
        pos = grown;
      }
      pos[n++] = r.x;
      pos[n++] = r.y;
      pos[n++] = r.z;
      if (r.z !== 0) flat = false;
    }
  } finally {
    reader.close();
  }
  if (n === 0) throw new lib.ObjError(path, lineNo, 'no vertices (`v` records) found');
  return { positions: pos.slice(0, n), count: n / 3, dim: flat ? 2 : 3, lines: lineNo, sha256: hash.digest('hex') };
}

/** The `v` records of flat points (`dim` per point), as `writeObj` writes them, each ending in `\n`. */
export function vertexLines(points, dim) {
  const f = (x) => x.toPrecision(12);
  const n = points.length / dim;
  const parts = new Array(n);
  for (let i = 0; i < n; i++) {
    const z = dim === 3 ? points[3 * i + 2] : 0;
    parts[i] = `v ${f(points[dim * i])} ${f(points[dim * i + 1])} ${f(z)}\n`;
  }
  return parts.join('');
}

/**
 * A file written through a buffer of about a megabyte, into a temporary file next to it that
 * `close()` renames into place, so that a failed run leaves no partial output (a path that is
 * not a regular file, such as /dev/stdout, is written directly).
 */
export class BufferedWriter {
  constructor(path) {
    this.path = path;
    let direct = false;
    try {
      direct = !statSync(path).isFile();
    } catch {
      direct = false;
    }
    this.temp = direct ? null : `${path}.part-${process.pid}`;
    try {
      this.fd = openSync(this.temp ?? path, 'w');
    } catch (e) {
      throw new Error(`${path}: cannot write (${e.code ?? e.message})`);
    }
    this.parts = [];
    this.size = 0;
  }

  write(s) {
    this.parts.push(s);
    this.size += s.length;
    if (this.size >= BLOCK) this.flush();
  }

  flush() {
    if (this.parts.length === 0) return;
    const b = Buffer.from(this.parts.join(''), 'utf8');
    let off = 0;
    while (off < b.length) off += writeSync(this.fd, b, off, b.length - off);
    this.parts = [];
    this.size = 0;
  }

  close() {
    if (this.fd < 0) return;
    this.flush();
    closeSync(this.fd);
    this.fd = -1;
    if (this.temp) renameSync(this.temp, this.path);
  }

  /** Closes and removes the temporary file (after a failure). */
  abandon() {
    if (this.fd >= 0) closeSync(this.fd);
    this.fd = -1;
    if (this.temp) {
      try {
        unlinkSync(this.temp);
      } catch {
        // already gone
      }
    }
  }
}

/**
 * Copies a mesh's lines to `writers` (one per pose), with its `v` records taken in order from
 * per-pose text blocks of `v` lines (`vertexLines`) given to `feed`: the output equals
 * `writeObj` of the whole result (lines joined by `\n`).
 */
export class MeshWriter {
  constructor(meshPath, writers) {
    this.reader = new LineReader(meshPath);
    this.writers = writers;
    this.first = true;
  }

  /** Writes the mesh's lines up to and including the `v` records of these blocks (one per writer). */
  feed(blocks) {
    const cursors = blocks.map(() => 0);
    const left = () => cursors[0] < blocks[0].length;
    const sep = () => {
      if (this.first) {
        this.first = false;
        return '';
      }
      return '\n';
    };
    while (left()) {
      const line = this.reader.next();
      if (line === null) throw new Error(`${this.reader.path}: the mesh changed while it was being deformed (fewer vertices than read before)`);
      const s = sep();
      if (isVertexLine(line)) {
        for (let w = 0; w < this.writers.length; w++) {
          const b = blocks[w];
          const end = b.indexOf('\n', cursors[w]);
          this.writers[w].write(s + b.slice(cursors[w], end));
          cursors[w] = end + 1;
        }
      } else {
        for (const w of this.writers) w.write(s + line);
      }
    }
  }

  /** Writes the lines after the last vertex. */
  finish() {
    for (let line = this.reader.next(); line !== null; line = this.reader.next()) {
      const s = this.first ? '' : '\n';
      this.first = false;
      if (isVertexLine(line)) throw new Error(`${this.reader.path}: the mesh changed while it was being deformed (more vertices than read before)`);
      for (const w of this.writers) w.write(s + line);
    }
    this.reader.close();
  }

  close() {
    this.reader.close();
  }
}
