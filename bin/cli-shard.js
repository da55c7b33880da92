// Shards (`deform --range START:END`) and `somigliana join`.
//
// A shard is an OBJ file: one header comment, then the `v` records of its points exactly as a
// whole run writes them:
//   # somigliana-shard {"version":1,"mesh":{"file","sha256","points"},"run":"…","pose":{"file","sha256"},"range":[START,END]}
//   v …            (END − START lines)
// `mesh.sha256` is the SHA-256 of the mesh file's bytes; `run` that of the cage (positions and
// faces as used), method, storage precision and parameters; `pose.sha256` that of the deformed
// cage's positions. `join` checks that the shards agree on all three and on the mesh given to
// it, and that their ranges tile 0…points without gap or overlap, then writes the mesh with its
// `v` records taken from the shards in order: the bytes of a single run.
import { createHash } from 'node:crypto';
import { UsageError } from './cli-common.js';
import { BufferedWriter, LineReader, isVertexLine, scanMesh } from './cli-obj.js';

const MAGIC = '# somigliana-shard ';

function bytesOf(a) {
  return new Uint8Array(a.buffer, a.byteOffset, a.byteLength);
}

/** Hash of what, besides the pose, decides a point's result. */
export function runHash(dim, c, method, precision, params) {
  const h = createHash('sha256');
  h.update(JSON.stringify({ dim, method, precision, params }));
  h.update(bytesOf(Float64Array.from(c.positions)));
  if (c.faces) h.update(bytesOf(Uint32Array.from(c.faces)));
  return h.digest('hex');
}

/** Hash of a deformed cage's positions (in the cage's vertex order). */
export function poseHash(pose) {
  return createHash('sha256').update(bytesOf(Float64Array.from(pose))).digest('hex');
}

/** The header line of a shard, with its newline. */
export function shardHeader(h) {
  return `${MAGIC}${JSON.stringify({ version: 1, ...h })}\n`;
}

/** The options of `join` from its arguments (after the command name). */
export function parseJoin(argv) {
  const o = { shards: [] };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const [flag, inline] = a.includes('=') ? [a.slice(0, a.indexOf('=')), a.slice(a.indexOf('=') + 1)] : [a, undefined];
    if (flag === '--mesh' || flag === '--out') {
      const key = flag.slice(2);
      if (o[key] !== undefined) throw new UsageError(`option ${flag} given twice`);
      const value = inline ?? argv[++i];
      if (value === undefined || (inline === undefined && value.startsWith('--')) || value === '') throw new UsageError(`option ${flag} needs a value`);
      o[key] = value;
    } else if (a.startsWith('-')) throw new UsageError(`unknown option '${flag}' for join (see --help)`);
    else o.shards.push(a);
  }
  if (!o.mesh) throw new UsageError('missing --mesh (the mesh the shards were made from)');
  if (!o.out) throw new UsageError('missing --out');
  if (o.shards.length === 0) throw new UsageError('join needs at least one shard file');
  return o;
}

const span = ([a, b]) => `points ${a}:${b}`;

/** The header of shard `path` (checked), and a reader positioned after it. */
function openShard(path) {
  let reader;
  try {
    reader = new LineReader(path);
  } catch (e) {
    throw new Error(`${path}: cannot read (${e.code ?? e.message})`);
  }
  const first = reader.next() ?? '';
  if (!first.startsWith(MAGIC)) {
    reader.close();
    throw new Error(`${path}:1: not a shard of somigliana deform --range (no '${MAGIC.trim()}' header)`);
  }
  let h;
  try {
    h = JSON.parse(first.slice(MAGIC.length));
  } catch (e) {
    reader.close();
    throw new Error(`${path}:1: bad shard header (${e.message})`);
  }
  const ok =
    h &&
    h.version === 1 &&
    typeof h.run === 'string' &&
    typeof h.mesh?.sha256 === 'string' &&
    Number.isSafeInteger(h.mesh?.points) &&
    typeof h.pose?.sha256 === 'string' &&
    Array.isArray(h.range) &&
    h.range.length === 2 &&
    h.range.every(Number.isSafeInteger) &&
    h.range[0] >= 0 &&
    h.range[0] < h.range[1] &&
    h.range[1] <= h.mesh.points;
  if (!ok) {
    reader.close();
    throw new Error(`${path}:1: bad shard header (version 1 with mesh, run, pose and range expected)`);
  }
  return { path, header: h, reader };
}

/** Runs `join`. */
export function runJoin(o, lib) {
  const shards = [];
  try {
    for (const p of o.shards) shards.push(openShard(p));
    const [a] = shards;
    for (const s of shards.slice(1)) {
      if (s.header.mesh.sha256 !== a.header.mesh.sha256) {
        throw new Error(`${s.path}: made from another mesh (${s.header.mesh.file}) than ${a.path} (${a.header.mesh.file})`);
      }
      if (s.header.run !== a.header.run) {
        throw new Error(`${s.path}: made with another cage, method, precision or parameters than ${a.path}`);
      }
      if (s.header.pose.sha256 !== a.header.pose.sha256) {
        throw new Error(`${s.path}: made for another deformed cage (${s.header.pose.file}) than ${a.path} (${a.header.pose.file})`);
      }
    }
    const mesh = scanMesh(o.mesh, lib);
    if (mesh.sha256 !== a.header.mesh.sha256) {
      throw new Error(`${o.mesh}: not the mesh the shards were made from (${a.header.mesh.file}; the file's SHA-256 differs)`);
    }
    shards.sort((x, y) => x.header.range[0] - y.header.range[0]);
    let at = 0;
    let prev = null;
    for (const s of shards) {
      const [b, e] = s.header.range;
      if (b > at) throw new Error(`no shard holds points ${at}:${b} of the ${mesh.count}${prev ? ` (after ${prev.path}, before ${s.path})` : ` (before ${s.path})`}`);
      if (b < at) throw new Error(`${s.path}: ${span(s.header.range)} overlap ${prev.path} (${span(prev.header.range)})`);
      at = e;
      prev = s;
    }
    if (at < mesh.count) throw new Error(`no shard holds points ${at}:${mesh.count} of the ${mesh.count} (after ${prev.path})`);

    const out = new BufferedWriter(o.out);
    try {
      const reader = new LineReader(o.mesh);
      let k = 0;
      let left = shards[0].header.range[1] - shards[0].header.range[0];
      let line = 0;
      const shortOf = (s, got) =>
        new Error(`${s.path}: holds ${got} vertices but its header says ${span(s.header.range)} (${s.header.range[1] - s.header.range[0]})`);
      for (let m = reader.next(); m !== null; m = reader.next()) {
        const sep = line++ === 0 ? '' : '\n';
        if (!isVertexLine(m)) {
          out.write(sep + m);
          continue;
        }
        while (left === 0) {
          const rest = shards[k].reader.next();
          if (rest !== '' || shards[k].reader.next() !== null) throw new Error(`${shards[k].path}: holds more vertices than its header says (${span(shards[k].header.range)})`);
          k++;
          left = shards[k].header.range[1] - shards[k].header.range[0];
        }
        const s = shards[k];
        const v = s.reader.next();
        const got = s.header.range[1] - s.header.range[0] - left;
        if (v === null || v === '') throw shortOf(s, got);
        if (!isVertexLine(v)) throw new Error(`${s.path}:${got + 2}: expected a 'v' record, found '${v.slice(0, 40)}'`);
        out.write(sep + v);
        left--;
      }
      const last = shards[k];
      if (last.reader.next() !== '' || last.reader.next() !== null) throw new Error(`${last.path}: holds more vertices than its header says (${span(last.header.range)})`);
      out.close();
    } catch (e) {
      out.abandon();
      throw e;
    }
  } finally {
    for (const s of shards) s.reader.close();
  }
}
