// Streaming OBJ input and output for the CLI: a mesh is read in blocks (its vertex positions
// kept, and where its other lines lie) and written back with its `v` records replaced, the
// other lines copied from the file, so that memory does not grow with the file beyond the
// positions themselves.
import { closeSync, fstatSync, openSync, readSync, renameSync, statSync, unlinkSync, writeSync } from 'node:fs';
import { isUtf8 } from 'node:buffer';
import { StringDecoder } from 'node:string_decoder';
import { createHash } from 'node:crypto';

const BLOCK = 1 << 20;
/** How often `scanMesh` shows the points read so far (to start on them). */
const POINTS_SEEN = 1024;

/**
 * The lines of a file, read in blocks: `next()` gives the next line (without its `\n` and one
 * `\r` before it, as `split(/\r?\n/)` gives them) or `null` after the last one. A file ending
 * with `\n` has an empty last line, as with `split`.
 */
export class LineReader {
  constructor(path) {
    this.path = path;
    this.fd = openSync(path, 'r');
    this.buf = Buffer.allocUnsafe(BLOCK);
    this.decoder = new StringDecoder('utf8');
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

// The records most files consist of, read without the general parser when they are plain:
// `v X Y Z` (the numbers as parseObjLine's NUMBER takes them) and `f I J K …` (positive indices).
// Anything else (comments after a record, other spacing, relative indices, errors) goes through
// `parseObjLine`, which decides and words every message.
const NUM = '([-+]?(?:\\d+\\.?\\d*|\\.\\d+)(?:[eE][-+]?\\d+)?)';
const PLAIN_V = new RegExp(`^v ${NUM} ${NUM} ${NUM}$`);

/** True when bytes [p, end) are `f` and three or more positive indices up to `count` (v, v/vt, v//vn, v/vt/vn), single spaces. */
function plainFace(b, p, end, count) {
  let q = p + 2;
  let k = 0;
  for (;;) {
    let c = b[q];
    if (c < 49 || c > 57) return false;
    let i = 0;
    while (q < end && (c = b[q]) >= 48 && c <= 57) {
      i = 10 * i + c - 48;
      if (i > count) return false;
      q++;
    }
    while (q < end && b[q] !== 32) {
      c = b[q];
      if (c !== 47 && (c < 48 || c > 57)) return false;
      q++;
    }
    k++;
    if (q === end) return k >= 3;
    q++;
    if (q === end) return false;
  }
}

/**
 * Reads a mesh OBJ in blocks of bytes, every line checked as `parseObjLine` checks it (the
 * messages of `parseObj`; plain `v` and `f` records are read directly), keeping only what the
 * CLI needs: the positions (xyz per vertex), whether every z is 0, the number of lines, the
 * SHA-256 of the file's bytes (with `hash`), and the layout of the lines around the `v` records
 * for `MeshWriter`. `lib` is the library; `block` the bytes read at a time (a line longer grows it);
 * `onPoints(positions, count)`, if given, sees the positions read so far (xyz, `count` points
 * and perhaps room after them) after every POINTS_SEEN points.
 */
export function scanMesh(path, lib, { hash = true, block = BLOCK, onPoints } = {}) {
  const sha = hash ? createHash('sha256') : null;
  let fd;
  try {
    fd = openSync(path, 'r');
  } catch (e) {
    throw new Error(`${path}: cannot read (${e.code ?? e.message})`);
  }
  let buf = Buffer.allocUnsafe(block);
  let have = 0;
  let base = 0; // file offset of buf[0]
  let pos = new Float64Array(3 * 1024);
  let n = 0;
  let lineNo = 0;
  let flat = true;
  // Layout: triples (first byte, end byte, vertices after them) of the file's non-`v` lines
  // with their line ends, each run followed by a run of `v` records.
  let runs = new Float64Array(3 * 16);
  let nruns = 0;
  let from = 0;
  let to = 0;
  let vs = 0;
  let crlf = false;
  let utf8 = true;
  let lastIsVertex = false;
  const vertex = (x, y, z) => {
    if (n + 3 > pos.length) {
      const grown = new Float64Array(2 * pos.length);
      grown.set(pos);
      pos = grown;
    }
    pos[n++] = x;
    pos[n++] = y;
    pos[n++] = z;
    if (z !== 0) flat = false;
    if (onPoints && n % (3 * POINTS_SEEN) === 0) onPoints(pos, n / 3);
  };
  const endRun = () => {
    if (3 * nruns + 3 > runs.length) {
      const grown = new Float64Array(2 * runs.length);
      grown.set(runs);
      runs = grown;
    }
    runs.set([from, to, vs], 3 * nruns++);
  };
  /** One line: bytes [p, end) of `view` (without its line end), starting at file offset `at`. */
  const line = (view, p, end, at) => {
    lineNo++;
    let isV = false;
    const b0 = p < end ? view[p] : -1;
    const b1 = p + 1 < end ? view[p + 1] : -1;
    if (b0 === 118 && b1 === 32) {
      const m = PLAIN_V.exec(view.toString('latin1', p, end));
      const x = m ? Number(m[1]) : NaN;
      const y = m ? Number(m[2]) : NaN;
      const z = m ? Number(m[3]) : NaN;
      if (Number.isFinite(x) && Number.isFinite(y) && Number.isFinite(z)) {
        vertex(x, y, z);
        isV = true;
      } else isV = slow(view, p, end);
    } else if (b0 === 102 && b1 === 32 && plainFace(view, p, end, n / 3)) {
      // a face whose indices all refer to vertices before it
    } else if (b0 === -1 || b0 === 35 || (b0 > 32 && b0 < 127 && b0 !== 102 && b0 !== 108 && (b0 !== 118 || (b1 >= 97 && b1 <= 122)))) {
      // blank, a comment, or a record kept verbatim (vt, vn, o, g, usemtl, …): parseObjLine gives null
    } else isV = slow(view, p, end);
    if (isV) {
      if (vs === 0) to = at;
      vs++;
    } else if (vs > 0) {
      endRun();
      from = at;
      vs = 0;
    }
    lastIsVertex = isV;
  };
  const slow = (view, p, end) => {
    const r = lib.parseObjLine(view.toString('utf8', p, end), n / 3, path, lineNo);
    if (r === null || r.kind !== 'v') return false;
    vertex(r.x, r.y, r.z);
    return true;
  };
  try {
    for (;;) {
      let got;
      try {
        got = readSync(fd, buf, have, buf.length - have, null);
      } catch (e) {
        throw new Error(`${path}: cannot read (${e.code ?? e.message})`);
      }
      if (sha) sha.update(buf.subarray(have, have + got));
      have += got;
      const view = buf.subarray(0, have);
      if (got === 0) {
        // The last line (empty when the file ends with a newline) keeps a lone '\r', as split does.
        line(view, 0, have, base);
        if (utf8 && !isUtf8(view)) utf8 = false;
        if (vs > 0) endRun();
        else {
          to = base + have;
          endRun();
        }
        break;
      }
      let p = 0;
      for (let nl = view.indexOf(10, p); nl >= 0; nl = view.indexOf(10, p)) {
        line(view, p, nl > p && view[nl - 1] === 13 ? nl - 1 : nl, base + p);
        p = nl + 1;
      }
      if (p > 0) {
        const whole = view.subarray(0, p);
        if (!crlf && whole.indexOf(13) >= 0) crlf = true;
        if (utf8 && !isUtf8(whole)) utf8 = false;
      }
      if (p === 0 && have === buf.length) {
        const grown = Buffer.allocUnsafe(2 * buf.length);
        buf.copy(grown, 0, 0, have);
        buf = grown;
      } else {
        buf.copy(buf, 0, p, have);
        have -= p;
        base += p;
      }
    }
  } finally {
    closeSync(fd);
  }
  if (n === 0) throw new lib.ObjError(path, lineNo, 'no vertices (`v` records) found');
  const layout = { runs: runs.slice(0, 3 * nruns), bytes: base + have, crlf, utf8, lastIsVertex, count: n / 3 };
  return { positions: pos.slice(0, n), count: n / 3, dim: flat ? 2 : 3, lines: lineNo, sha256: sha ? sha.digest('hex') : null, layout };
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
 * `vertexLines` as bytes (ASCII), in an ArrayBuffer of their own so that a worker thread can
 * hand them over without a copy.
 */
export function vertexBytes(points, dim) {
  const text = vertexLines(points, dim);
  const bytes = new Uint8Array(text.length);
  new TextEncoder().encodeInto(text, bytes);
  return bytes;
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
    this.buf = Buffer.allocUnsafe(BLOCK);
    this.used = 0;
  }

  /** Writes a string (as UTF-8) or bytes. */
  write(s) {
    const bytes = typeof s === 'string' ? 3 * s.length : s.length;
    if (bytes > this.buf.length - this.used) this.flush();
    if (bytes > this.buf.length / 2) this.put(typeof s === 'string' ? Buffer.from(s, 'utf8') : s);
    else if (typeof s === 'string') this.used += this.buf.write(s, this.used);
    else {
      this.buf.set(s, this.used);
      this.used += s.length;
    }
  }

  put(b) {
    let off = 0;
    while (off < b.length) off += writeSync(this.fd, b, off, b.length - off);
  }

  flush() {
    if (this.used === 0) return;
    this.put(this.buf.subarray(0, this.used));
    this.used = 0;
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
 * Writes a mesh to `writers` (one per pose) as `writeObj` writes it, with its `v` records taken
 * in order from per-pose blocks of `v` lines (`vertexBytes`) given to `feed`: the lines between
 * the records are copied from the file by the `layout` that `scanMesh` found (their line ends
 * as `\n`, as `writeObj` joins lines); `block` is the bytes copied at a time.
 */
export class MeshWriter {
  constructor(meshPath, layout, writers, block = BLOCK) {
    this.block = block;
    this.path = meshPath;
    this.layout = layout;
    this.writers = writers;
    try {
      this.fd = openSync(meshPath, 'r');
    } catch (e) {
      throw new Error(`${meshPath}: cannot read (${e.code ?? e.message})`);
    }
    if (fstatSync(this.fd).size !== layout.bytes) {
      this.close();
      throw this.changed();
    }
    this.run = 0;
    this.left = 0;
    this.written = 0;
  }

  changed() {
    return new Error(`${this.path}: the mesh changed while it was being deformed`);
  }

  /** Copies bytes [from, to) of the mesh to every writer, line ends as `\n`. */
  copy(from, to) {
    const { crlf, utf8 } = this.layout;
    let at = from;
    let buf = Buffer.allocUnsafe(Math.min(this.block, to - from));
    while (at < to) {
      let n = readSync(this.fd, buf, 0, Math.min(buf.length, to - at), at);
      if (n === 0) throw this.changed();
      // Whole lines at a time when they are to be rewritten (a line longer than the buffer grows it).
      if ((crlf || !utf8) && at + n < to) {
        const cut = buf.lastIndexOf(10, n - 1) + 1;
        if (cut === 0) {
          buf = Buffer.allocUnsafe(2 * buf.length);
          continue;
        }
        n = cut;
      }
      let piece = buf.subarray(0, n);
      if (!utf8) piece = Buffer.from(piece.toString('utf8'), 'utf8');
      if (crlf) piece = withoutCR(piece);
      for (const w of this.writers) w.write(piece);
      at += n;
    }
  }

  /** Writes the mesh's lines up to and including the `v` records of these blocks (one per writer, `count` points each). */
  feed(blocks, count) {
    const { runs, count: total, lastIsVertex } = this.layout;
    const at = blocks.map(() => 0);
    let done = 0;
    while (done < count) {
      if (this.left === 0) {
        if (3 * this.run >= runs.length) throw this.changed();
        this.copy(runs[3 * this.run], runs[3 * this.run + 1]);
        this.left = runs[3 * this.run + 2];
        this.run++;
        continue;
      }
      const take = Math.min(this.left, count - done);
      const last = lastIsVertex && this.written + take === total;
      for (let w = 0; w < blocks.length; w++) {
        const b = blocks[w];
        let end = b.length;
        if (take < count - done) {
          end = at[w];
          for (let k = 0; k < take; k++) end = b.indexOf(10, end) + 1;
        }
        // The file's last line is a `v` record: no line end after it, as writeObj joins lines.
        this.writers[w].write(b.subarray(at[w], last ? end - 1 : end));
        at[w] = end;
      }
      this.left -= take;
      this.written += take;
      done += take;
    }
  }

  /** Writes the lines after the last vertex. */
  finish() {
    const { runs } = this.layout;
    if (this.left > 0) throw this.changed();
    for (; 3 * this.run < runs.length; this.run++) {
      if (runs[3 * this.run + 2] > 0) throw this.changed();
      this.copy(runs[3 * this.run], runs[3 * this.run + 1]);
    }
    const size = fstatSync(this.fd).size;
    this.close();
    if (size !== this.layout.bytes) throw this.changed();
  }

  close() {
    if (this.fd >= 0) closeSync(this.fd);
    this.fd = -1;
  }
}

/** `b` with every `\r\n` as `\n`. */
function withoutCR(b) {
  let i = b.indexOf(13);
  if (i < 0) return b;
  const out = Buffer.allocUnsafe(b.length);
  let o = 0;
  let from = 0;
  for (; i >= 0; i = b.indexOf(13, i + 1)) {
    if (b[i + 1] !== 10) continue;
    o += b.copy(out, o, from, i);
    from = i + 1;
  }
  o += b.copy(out, o, from);
  return out.subarray(0, o);
}
