// `somigliana deform`: the coordinates are computed in chunks of points, every pose is applied
// to each chunk and written out, and the chunk is freed, so memory stays bounded by a chunk per
// thread whatever the number of points; chunks are spread over this thread and worker threads.
// Each point's coordinates and deformation depend on that point alone, so the output does not
// depend on the chunk size or the number of threads.
import { existsSync, mkdirSync, statSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { basename, dirname, join } from 'node:path';
import { UsageError, cageFrom, libraryCage, number, readObj, reorder, size, whole } from './cli-common.js';
import { chunkEngine } from './cli-engine.js';
import { BufferedWriter, MeshWriter, scanMesh } from './cli-obj.js';
import { Pool } from './cli-pool.js';
import { Progress } from './cli-progress.js';
import { runHash, poseHash, shardHeader } from './cli-shard.js';

const FLAGS = {
  '--mesh': 'mesh',
  '--cage': 'cage',
  '--deformed-cage': 'deformed',
  '--out': 'out',
  '--method': 'method',
  '--nu': 'nu',
  '--blend': 'blend',
  '--bulging': 'bulging',
  '--rotations': 'rotations',
  '--sigma': 'sigma',
  '--precision': 'precision',
  '--memory-limit': 'memoryLimit',
  '--threads': 'threads',
  '--chunk': 'chunk',
  '--range': 'range',
};
const SWITCHES = { '--json': 'json', '--quiet': 'quiet', '--progress': 'progress' };

/** Default points per chunk; the most bytes of coordinates, and of output lines over all poses, a chunk holds by default. */
const CHUNK_POINTS = 1024;
const CHUNK_BYTES = 32e6;
const CHUNK_LINES = 1 << 18;

/** The options of `deform` from its arguments (after the command name). */
export function parseDeform(argv) {
  const o = { method: 'somigliana', nu: '0.3', blend: '0', bulging: 'swept-volume', rotations: 'vertex', sigma: '0', precision: 'f64', deformed: [] };
  const seen = new Set();
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (Object.hasOwn(SWITCHES, a)) {
      o[SWITCHES[a]] = true;
      continue;
    }
    const [flag, inline] = a.includes('=') ? [a.slice(0, a.indexOf('=')), a.slice(a.indexOf('=') + 1)] : [a, undefined];
    const key = Object.hasOwn(FLAGS, flag) ? FLAGS[flag] : undefined;
    if (!key) throw new UsageError(a.startsWith('-') ? `unknown option '${flag}' (see --help)` : `unexpected argument '${a}' (see --help)`);
    if (key === 'deformed') {
      // Several poses: the flag repeated, or several files after it (a shell glob).
      const values = inline !== undefined ? [inline] : [];
      while (inline === undefined && i + 1 < argv.length && !argv[i + 1].startsWith('--')) values.push(argv[++i]);
      if (values.length === 0 || values.some((v) => v === '')) throw new UsageError(`option ${flag} needs a value`);
      o.deformed.push(...values);
      continue;
    }
    if (seen.has(key)) throw new UsageError(`option ${flag} given twice`);
    seen.add(key);
    const value = inline ?? argv[++i];
    if (value === undefined || (inline === undefined && value.startsWith('--'))) throw new UsageError(`option ${flag} needs a value`);
    o[key] = value;
  }
  for (const [flag, key] of [['--mesh', 'mesh'], ['--cage', 'cage'], ['--out', 'out']]) {
    if (!o[key]) throw new UsageError(`missing ${flag}`);
  }
  if (o.deformed.length === 0) throw new UsageError('missing --deformed-cage');
  o.nu = number('--nu', o.nu, (x) => x >= 0 && x < 0.5, 'a number in [0, 0.5)');
  o.blend = number('--blend', o.blend, (x) => x >= 0 && x <= 1, 'a number in [0, 1]');
  o.sigma = number('--sigma', o.sigma, (x) => x >= 0, 'a number ≥ 0');
  if (o.memoryLimit !== undefined) o.memoryLimit = number('--memory-limit', o.memoryLimit, (x) => x > 0, 'a positive number of bytes');
  if (!['somigliana', 'green', 'mvc'].includes(o.method)) throw new UsageError(`--method must be somigliana, green or mvc, got '${o.method}'`);
  if (!['none', 'solid-angle', 'swept-volume'].includes(o.bulging)) {
    throw new UsageError(`--bulging must be none, solid-angle or swept-volume, got '${o.bulging}'`);
  }
  if (!['vertex', 'point'].includes(o.rotations)) throw new UsageError(`--rotations must be vertex or point, got '${o.rotations}'`);
  if (!['f32', 'f64'].includes(o.precision)) throw new UsageError(`--precision must be f32 or f64, got '${o.precision}'`);
  o.threads = o.threads === undefined ? availableParallelism() : whole('--threads', o.threads, 1);
  if (o.threads > 256) throw new UsageError(`--threads must be at most 256, got '${o.threads}'`);
  if (o.chunk !== undefined) o.chunk = whole('--chunk', o.chunk, 1);
  if (o.range !== undefined) {
    const m = /^\s*(\d+)\s*:\s*(\d+)\s*$/.exec(o.range);
    if (!m || !(Number(m[1]) < Number(m[2]))) {
      throw new UsageError(`--range must be START:END with whole numbers START < END (0-based, END excluded), got '${o.range}'`);
    }
    o.range = [Number(m[1]), Number(m[2])];
  }
  if (o.quiet && o.progress) throw new UsageError('--quiet and --progress contradict each other; give one');
  o.outputs = outputPaths(o.out, o.deformed);
  return o;
}

/**
 * The output file of each pose: `--out` as given for one pose; a folder (existing, or ending
 * in '/') gets `<pose name>.obj`; a pattern has `{name}` (the pose file's name without its
 * extension) and/or `%d` / `%04d` (the pose's 0-based position on the command line).
 */
export function outputPaths(out, poses) {
  const names = poses.map((p) => basename(p).replace(/\.[^.]*$/, ''));
  let paths;
  if (/\{name\}|%(0\d+)?d/.test(out)) {
    paths = poses.map((_, i) =>
      out.replace(/\{name\}/g, names[i]).replace(/%(0\d+)?d/g, (_m, w) => String(i).padStart(w ? Number(w) : 0, '0')),
    );
  } else if (out.endsWith('/') || (existsSync(out) && statSync(out).isDirectory())) {
    paths = names.map((n) => join(out, `${n}.obj`));
  } else if (poses.length > 1) {
    throw new UsageError(`--out '${out}' names one file but ${poses.length} deformed cages were given; name a folder or a pattern with {name} or %04d`);
  } else paths = [out];
  const first = new Map();
  for (let i = 0; i < paths.length; i++) {
    if (first.has(paths[i])) {
      throw new UsageError(`--out '${out}' gives the same file ${paths[i]} for ${poses[first.get(paths[i])]} and ${poses[i]}; use %04d in the pattern`);
    }
    first.set(paths[i], i);
  }
  return paths;
}

/** The message of the library's points-outside error, over points `[start, end)` with global indices. */
function outsideMessage(cage, points, dim, start, end) {
  let count = 0;
  const first = [];
  const BLOCK = 65536;
  for (let a = start; a < end; a += BLOCK) {
    const b = Math.min(end, a + BLOCK);
    const inside = cage.inside(points.subarray(a * dim, b * dim));
    for (let i = 0; i < inside.length; i++) {
      if (inside[i]) continue;
      count++;
      if (first.length < 10) first.push(a + i);
    }
  }
  if (count === 0) return null;
  return `${count} of ${end - start} points lie outside or on the cage (first: ${first.join(', ')}${count > first.length ? ', …' : ''}); this method is defined only strictly inside the cage`;
}

/**
 * Runs `deform`; `lib` is the library, `libUrl` its URL (for the workers); `started`: the
 * workers that `prestart` started for these options, if it did.
 */
export async function runDeform(o, lib, libUrl, codes, started = null) {
  // Milliseconds since the process started, at the end of each phase (in --json).
  const at = { started: performance.now() };
  // This thread computes chunks too: N threads are N − 1 workers and this one.
  const pool = started?.workers.length === o.threads - 1 ? started : o.threads > 1 ? new Pool(o.threads - 1, libUrl) : null;
  if (started && pool !== started) started.close();
  try {
    await deform(o, lib, codes, pool, at);
  } finally {
    pool?.close();
  }
}

/** `runDeform` with the workers `pool` (or null) started and the phase times `at`. */
async function deform(o, lib, codes, pool, at) {
  const module = await lib.compileWasm();
  // initSync: the library's async init takes some 30 ms longer in Node for the same instance.
  lib.initSync(module);
  at.wasm = performance.now();
  const cageObj = readObj(lib, o.cage);
  const c = cageFrom(lib, cageObj, o.cage);
  const dim = c.dim;
  const poses = o.deformed.map((path) => {
    const d = readObj(lib, path);
    if (d.positions.length !== cageObj.positions.length) {
      throw new Error(`${path}: the deformed cage has ${d.positions.length / 3} vertices; the rest cage ${o.cage} has ${cageObj.positions.length / 3}`);
    }
    if (dim === 2 && d.dim !== 2) throw new Error(`${path}: a deformed 2D cage must have z = 0 for every vertex`);
    return reorder(lib.objPositions(d, dim), c.order, dim);
  });
  const cage = libraryCage(lib, c, o.cage);
  try {
    for (const w of cage.warnings) process.stderr.write(`somigliana: warning: ${o.cage}: ${w}\n`);
    const params = { nu: o.nu, blend: o.blend, bulging: o.bulging, sigma: o.sigma, rotations: o.rotations };
    const limit = o.memoryLimit ?? 3.5e9;
    const perPoint = cage.raw.estimateBytes(codes.METHOD_CODE[o.method], 1, o.precision === 'f64' ? 8 : 4);
    if (perPoint > limit) {
      throw new Error(`the coordinates would need about ${size(perPoint)} even one point at a time but the memory limit is ${size(limit)}; raise --memory-limit`);
    }
    const spec = { dim, cage: { positions: c.positions, faces: c.faces }, method: o.method, precision: o.precision, params, poses, unity: Boolean(o.json) };
    // The workers set up while the mesh is read (a small mesh may need fewer: the rest stop unused).
    const most = Math.max(1, Math.min(o.threads, Math.floor(limit / perPoint)));
    if (pool) {
      pool.retire(most - 1);
      if (most > 1) pool.setup(module, spec);
      else {
        pool.close();
        pool = null;
      }
    }
    at.cage = performance.now();

    // Chunk size and thread count within the memory limit (coordinates held at once).
    // By default a chunk also holds at most CHUNK_LINES output lines over all its poses.
    let chunk = o.chunk ?? Math.max(1, Math.min(CHUNK_POINTS, Math.floor(CHUNK_BYTES / perPoint), Math.floor(CHUNK_LINES / poses.length)));
    // With workers and a 3D cage, they start on the first chunks while the mesh is still read:
    // a chunk is given out once the points read are enough for it and a chunk for every
    // thread after it, so that every thread is used and the chunk size stays `chunk`.
    const schedule = new Schedule(pool, dim);
    const early = pool && dim === 3 && chunk * perPoint <= limit / most ? { start: o.range?.[0] ?? 0, end: o.range?.[1] ?? Infinity } : null;
    const onPoints = early
      ? (pos, have) => {
          const { start, end } = early;
          for (;;) {
            const a = start + schedule.chunks.length * chunk;
            if (a + (1 + most) * chunk > Math.min(have, end)) break;
            if (!schedule.stream([a, a + chunk], pos.slice(3 * a, 3 * (a + chunk)), limit / most)) break;
          }
        }
      : undefined;
    const mesh = scanMesh(o.mesh, lib, { hash: o.range !== undefined, onPoints });
    if (mesh.dim === 3 && dim === 2) throw new Error(`${o.mesh}: the mesh is 3D (non-zero z) but the cage ${o.cage} is 2D (all z = 0)`);
    const points = lib.objPositions(mesh, dim);
    const n = mesh.count;
    const [start, end] = o.range ?? [0, n];
    if (end > n) throw new Error(`--range ${start}:${end} is not within the ${n} points of ${o.mesh}`);
    const count = end - start;
    at.mesh = performance.now();

    const threads = Math.max(1, Math.min(most, Math.ceil(count / Math.min(chunk, count))));
    chunk = Math.max(1, Math.min(chunk, count, Math.floor(limit / threads / perPoint)));
    const chunks = schedule.chunks;
    const given = chunks.length;
    for (let a = given > 0 ? chunks[given - 1][1] : start; a < end; a += chunk) chunks.push([a, Math.min(end, a + chunk)]);
    if (threads > 1 && o.chunk === undefined) tail(chunks, threads, given);
    const memoryLimit = limit / threads;
    if (pool && threads === 1) {
      pool.close();
      pool = null;
    } else pool?.retire(threads - 1);

    const writers = [];
    let meshWriter = null;
    const progress = new Progress(count, o.quiet ? 'off' : o.progress ? 'on' : 'auto');
    const totals = { precomputeMs: 0, deformMs: 0, formatMs: 0, pou: 0 };
    // The compute span: from the first chunk's start on any thread to the last result handed
    // to the writer, in ms since the process started; each thread's chunks and busy time.
    const span = { first: Infinity, last: -Infinity, handedOver: 0, chunks: new Array(threads).fill(0), busy: new Array(threads).fill(0) };
    const t0 = performance.now();
    // Interrupted: remove the partial outputs (the temporary files) before leaving.
    const onSignal = (signal) => {
      progress.abort();
      meshWriter?.close();
      for (const w of writers) w.abandon();
      process.exit(signal === 'SIGINT' ? 130 : 143);
    };
    process.once('SIGINT', onSignal);
    process.once('SIGTERM', onSignal);
    try {
      // A folder or a pattern's folders are made when missing (a single file's folder is not).
      if (o.out.endsWith('/') || o.outputs.length > 1 || o.outputs[0] !== o.out) {
        for (const p of o.outputs) mkdirSync(dirname(p), { recursive: true });
      }
      for (const p of o.outputs) writers.push(new BufferedWriter(p));
      if (o.range) {
        const run = runHash(dim, c, o.method, o.precision, params);
        writers.forEach((w, i) => {
          w.write(shardHeader({ mesh: { file: basename(o.mesh), sha256: mesh.sha256, points: n }, run, pose: { file: basename(o.deformed[i]), sha256: poseHash(poses[i]) }, range: [start, end] }));
        });
      } else meshWriter = new MeshWriter(o.mesh, mesh.layout, writers);
      let done = 0;
      const consume = (r, [a, b]) => {
        totals.precomputeMs += r.precomputeMs;
        totals.deformMs += r.deformMs;
        totals.formatMs += r.formatMs;
        totals.pou = Math.max(totals.pou, r.pou);
        span.first = Math.min(span.first, r.startedAt - performance.timeOrigin);
        span.last = Math.max(span.last, r.endedAt - performance.timeOrigin);
        span.chunks[r.thread ?? 0]++;
        span.busy[r.thread ?? 0] += r.endedAt - r.startedAt;
        if (meshWriter) meshWriter.feed(r.blocks, b - a);
        else r.blocks.forEach((blk, i) => writers[i].write(blk));
        span.handedOver = performance.now();
        done += b - a;
        progress.update(done);
      };
      const outside = (e) => {
        if (e.code !== 'points-outside') return e;
        // A chunk's message counts its own points: give the whole run's figures instead.
        const msg = outsideMessage(cage, points, dim, start, end);
        return msg === null ? e : new Error(`CageDeformer.create: ${msg}`);
      };
      await schedule.run(lib, spec, cage, points, memoryLimit, consume, outside);
      pool?.close();
      pool = null;
      at.deform = performance.now();
      meshWriter?.finish();
      for (const w of writers) w.close();
      progress.finish();
    } catch (e) {
      progress.abort();
      meshWriter?.close();
      for (const w of writers) w.abandon();
      throw e;
    } finally {
      process.off('SIGINT', onSignal);
      process.off('SIGTERM', onSignal);
    }
    at.finish = performance.now();
    const wallMs = at.finish - t0;
    if (o.json) {
      const phasesMs = {};
      let prev = 0;
      for (const [k, v] of Object.entries(at)) {
        phasesMs[k] = v - prev;
        prev = v;
      }
      process.stdout.write(
        `${JSON.stringify({
          method: o.method,
          dim,
          points: count,
          meshPoints: n,
          range: [start, end],
          cageVertices: cage.vertexCount,
          cageFaces: cage.faceCount,
          poses: poses.length,
          precomputeMs: totals.precomputeMs,
          deformMs: totals.deformMs,
          formatMs: totals.formatMs,
          wallMs,
          commandMs: at.finish - at.started,
          phasesMs,
          timing: {
            computeStartMs: span.first,
            computedMs: span.last,
            handedOverMs: span.handedOver,
            computeSpanMs: span.handedOver - span.first,
            chunksByThread: span.chunks,
            busyMsByThread: span.busy,
          },
          threads,
          chunkPoints: chunk,
          chunks: chunks.length,
          chunksWhileReading: given,
          storedBytes: perPoint * count,
          chunkBytes: perPoint * chunk,
          partitionOfUnityError: totals.pou,
          maxRSSBytes: process.resourceUsage().maxRSS * 1024,
          cpuMs: (process.cpuUsage().user + process.cpuUsage().system) / 1e3,
          params,
          out: o.out,
          outputs: o.outputs,
        })}\n`,
      );
    }
  } finally {
    cage.dispose();
  }
}

/**
 * Splits the last chunks (about two per thread, none before `from`) into quarters, so that the
 * threads finish within a small chunk of each other.
 */
function tail(chunks, threads, from) {
  const split = [];
  for (const [a, b] of chunks.splice(Math.max(from, chunks.length - 2 * threads))) {
    const step = Math.max(1, Math.ceil((b - a) / 4));
    for (let x = a; x < b; x += step) split.push([x, Math.min(b, x + step)]);
  }
  chunks.push(...split);
}

/** How many chunks a worker has queued at most: two while plenty are left, so that it does not wait for this thread between chunks. */
const QUEUE = 2;

/**
 * The chunks `[start, end)` computed in this thread and in the workers of `pool` (null: this
 * thread alone), their results handed to `consume` in chunk order (a chunk that finishes early
 * waits for those before it). `stream` gives a worker a chunk while the mesh is still being
 * read; `run` then computes the rest: this thread takes the next chunk whenever it has finished
 * one and handed on the workers' results, each worker has up to QUEUE chunks queued while more
 * than two per thread are left, and the last ones go one at a time, so that the threads finish
 * together.
 */
class Schedule {
  constructor(pool, dim) {
    this.pool = pool;
    this.dim = dim;
    this.chunks = [];
    this.next = 0;
    this.written = 0;
    this.results = new Map();
    this.queued = new Map((pool?.workers ?? []).map((w) => [w, 0]));
    // Thread 0 is this one, 1… the workers.
    this.thread = new Map((pool?.workers ?? []).map((w, i) => [w, i + 1]));
    this.error = null;
    this.job = null;
    this.over = false;
    if (pool) {
      pool.handlers = { fail: (e) => this.fail(e), message: (w, m) => this.received(w, m) };
      if (pool.early) this.fail(pool.early);
    }
  }

  /** Gives chunk `range` (its `points`, xyz) to a worker with room in its queue; false when none has. */
  stream(range, points, memoryLimit) {
    this.pool.receive();
    const w = this.pool.workers.find((x) => this.queued.get(x) < QUEUE);
    if (!w || this.error) return false;
    const id = this.chunks.length;
    this.chunks.push(range);
    this.next = id + 1;
    this.post(w, id, points, memoryLimit);
    return true;
  }

  post(w, id, points, memoryLimit) {
    w.postMessage({ id, points, memoryLimit }, [points.buffer]);
    this.queued.set(w, this.queued.get(w) + 1);
  }

  /** Tops up the queue of worker `w` from the chunks not given out yet. */
  give(w) {
    const { chunks, job } = this;
    const threads = this.queued.size + 1;
    while (this.next < chunks.length && this.queued.get(w) < (chunks.length - this.next > 2 * threads ? QUEUE : 1)) {
      const id = this.next++;
      const [a, b] = chunks[id];
      this.post(w, id, job.points.slice(a * this.dim, b * this.dim), job.memoryLimit);
    }
  }

  received(w, m) {
    if (this.over) return;
    if (m.error) {
      this.fail(Object.assign(new Error(m.error.message), { code: m.error.code }));
      return;
    }
    this.queued.set(w, this.queued.get(w) - 1);
    m.thread = this.thread.get(w);
    this.results.set(m.id, m);
    if (!this.job) return;
    this.give(w);
    this.flush();
  }

  /** Stops at the first error (kept until `run` when it comes while the mesh is read); a chunk's points-outside error gets the whole run's figures. */
  fail(e) {
    if (this.over) return;
    if (!this.job) {
      this.error ??= e;
      return;
    }
    this.over = true;
    this.job.engine?.dispose();
    this.job.reject(this.job.outside(e));
  }

  /** Hands on the results that are next in order; the end when all are in. */
  flush() {
    const { job } = this;
    try {
      while (this.results.has(this.written)) {
        const r = this.results.get(this.written);
        this.results.delete(this.written);
        job.consume(r, this.chunks[this.written]);
        this.written++;
      }
    } catch (e) {
      this.fail(e);
      return;
    }
    if (this.written === this.chunks.length && !this.over) {
      this.over = true;
      job.engine?.dispose();
      job.resolve();
    }
  }

  /** Computes every chunk not given out yet (`points` flat, `dim` per point, global indices). */
  run(lib, spec, cage, points, memoryLimit, consume, outside) {
    return new Promise((resolve, reject) => {
      this.job = { points, memoryLimit, consume, outside, resolve, reject, engine: null };
      // The workers left after the thread count was settled (none given a chunk was stopped).
      const live = new Set(this.pool && !this.pool.closed ? this.pool.workers : []);
      for (const w of [...this.queued.keys()]) if (!live.has(w)) this.queued.delete(w);
      if (this.error) {
        this.fail(this.error);
        return;
      }
      for (const w of this.queued.keys()) this.give(w);
      this.flush();
      // This thread's share: a chunk, then the event loop (the workers' results, signals).
      const own = () => {
        // The workers' results that are in, first, so that their queues are topped up before this
        // thread is busy with a chunk again (the event loop alone can leave a worker idle).
        if (!this.over && this.pool && !this.pool.closed) this.pool.receive();
        if (this.over || this.next >= this.chunks.length) return;
        try {
          this.job.engine ??= chunkEngine(lib, spec, cage);
          const id = this.next++;
          const [a, b] = this.chunks[id];
          this.results.set(id, this.job.engine.run(points.subarray(a * this.dim, b * this.dim), memoryLimit));
        } catch (e) {
          this.fail(e);
          return;
        }
        this.flush();
        setImmediate(own);
      };
      own();
    });
  }
}
