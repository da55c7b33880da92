// The command line's part of `npm run bench` (also runnable alone: `node scripts/bench-cli.mjs
// [--json] [--quick]`): `somigliana deform` on the horse with 1 thread and with every core
// (speed-ups of the compute span, of the deform phase and of the whole process, the phases,
// peak memory), and on 1 000 000 points generated inside the bar's cage with 1 thread and with
// every core (the whole process's speed-up, peak memory). The peak memory is the CLI's own
// figure (`maxRSSBytes` of its --json output: the process's maximum resident set, worker
// threads included). `--threads 1` computes its chunks in the main thread, one core's work
// with no worker to start or to feed, so the speed-ups are against the best one-core run.
// The speed-up target is about spreading the chunks over the cores, so it is checked on what
// the threads share out: the horse's compute span (`timing.computeSpanMs` of --json: from the
// first chunk's start on any thread to the last result handed to the writer) and the whole
// process on the 1 000 000 points, where the start (Node, imports, wasm, cage: paid once
// whatever the thread count) is a small part. The horse's whole process is shown beside the
// bound that its serial start leaves, as context.
import { execFile, execFileSync } from 'node:child_process';
import { promisify } from 'node:util';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { availableParallelism, tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { rng } from './rng.mjs';

const TARGET_SPEEDUP = 1.8;
const TARGET_MILLION_RSS = 300e6;
/** Where the speed-up target is checked (keys of the results), and what is shown as context. */
const CHECKED_ON = ['horse.computeSpanSpeedup', 'million.speedup'];
const CONTEXT = ['horse.processSpeedup (bounded by horse.serialBound)', 'horse.deformSpeedup', 'million.computeSpanSpeedup'];

/**
 * Writes an OBJ of `count` points drawn uniformly (seed `seed`) inside the cage OBJ `cagePath`:
 * points of its bounding box kept when the library finds them strictly inside.
 */
export function pointsInside(lib, cagePath, count, seed, out) {
  const obj = lib.parseObj(readFileSync(cagePath, 'utf8'), cagePath);
  const cage = lib.Cage.mesh(obj.positions, lib.objTriangles(obj));
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < obj.positions.length; i++) {
    lo[i % 3] = Math.min(lo[i % 3], obj.positions[i]);
    hi[i % 3] = Math.max(hi[i % 3], obj.positions[i]);
  }
  const next = rng(seed);
  const lines = [`# ${count} points inside ${cagePath.split('/').pop()}, seed ${seed}`];
  let have = 0;
  while (have < count) {
    const batch = new Float64Array(3 * 65536);
    for (let i = 0; i < batch.length; i++) batch[i] = lo[i % 3] + (hi[i % 3] - lo[i % 3]) * next();
    const inside = cage.inside(batch);
    for (let i = 0; i < inside.length && have < count; i++) {
      if (!inside[i]) continue;
      lines.push(`v ${batch[3 * i].toPrecision(9)} ${batch[3 * i + 1].toPrecision(9)} ${batch[3 * i + 2].toPrecision(9)}`);
      have++;
    }
  }
  cage.dispose();
  writeFileSync(out, `${lines.join('\n')}\n`);
}

/** Of a --json output's compute span: the ms in which the main thread still read the mesh, and the share of the threads' time spent in chunks. */
function spanUse(j) {
  const p = j.phasesMs;
  const meshEnd = p.started + p.wasm + p.cage + p.mesh;
  const t = j.timing;
  return { readMs: Math.max(0, meshEnd - t.computeStartMs), busyShare: t.busyMsByThread.reduce((a, b) => a + b, 0) / (j.threads * t.computeSpanMs) };
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

/** Runs the CLI's `deform` with `args` and returns its --json figures and wall time. */
function cli(root, args) {
  const t0 = performance.now();
  const out = execFileSync(process.execPath, [join(root, 'bin', 'somigliana.js'), 'deform', ...args, '--json', '--quiet'], { encoding: 'utf8', maxBuffer: 1 << 24 });
  return { ...JSON.parse(out), processMs: performance.now() - t0 };
}

/**
 * `deform` with `args` on 1 thread and on `all`, in an order that alternates with the round `r`
 * (so that a drift of this shared machine's speed does not favour one), writing `${out}1.obj`
 * and `${out}n.obj`; returns { one, many }.
 */
function alternate(root, args, all, r, out) {
  const run = (threads, name) => cli(root, [...args, '--threads', String(threads), '--out', `${out}${name}.obj`]);
  if (r % 2 === 0) {
    const one = run(1, '1');
    return { one, many: run(all, 'n') };
  }
  const many = run(all, 'n');
  return { one: run(1, '1'), many };
}

/** The same, `count` copies at once (each with its own `--out`); `processMs`: until the last has exited. */
async function cliTogether(root, count, args, out) {
  const run = promisify(execFile);
  const t0 = performance.now();
  const outs = await Promise.all(
    Array.from({ length: count }, (_, i) =>
      run(process.execPath, [join(root, 'bin', 'somigliana.js'), 'deform', ...args, '--out', `${out}${i}.obj`, '--json', '--quiet'], { encoding: 'utf8', maxBuffer: 1 << 24 }),
    ),
  );
  return { runs: outs.map((o) => JSON.parse(o.stdout)), processMs: performance.now() - t0 };
}

/** The CLI benchmark; `say` prints a line of the text report. Returns the figures. */
export async function benchCli({ root, lib, say, quick }) {
  const results = { cores: availableParallelism() };
  const dir = mkdtempSync(join(tmpdir(), 'somigliana-bench-cli-'));
  const mb = (b) => `${(b / 1e6).toFixed(0)} MB`;
  try {
    const horse = join(root, '..', 'shared', 'data', 'horse');
    const all = availableParallelism();
    if (existsSync(join(horse, 'horse.obj'))) {
      const base = ['--mesh', join(horse, 'horse.obj'), '--cage', join(horse, 'bounding_meshb.obj'), '--deformed-cage', join(horse, 'deformed_bounding_mesh1b.obj')];
      const rounds = quick ? 1 : 11;
      const runs = [];
      // 1 thread and every core alternate round by round (this shared machine's speed drifts).
      // Each round also runs `all` one-thread copies at once: the speed-up of independent
      // processes, the most that the machine gives at that moment (of the deformation, and of
      // the whole process, each copy with its own start).
      for (let r = 0; r < rounds; r++) {
        // Which goes first alternates too, so that a drift does not favour one.
        const { one, many } = alternate(root, base, all, r, join(dir, 'h'));
        const copies = await cliTogether(root, all, [...base, '--threads', '1'], join(dir, 'copy'));
        // The one-thread run's serial start (Node's start, the imports, the wasm and the cage,
        // before any chunk can be computed) with the rest sped up as much as the copies' was:
        // the most one process could reach in this round.
        const serial = one.processMs - one.commandMs + one.phasesMs.wasm + one.phasesMs.cage;
        const ceiling = (all * one.wallMs) / Math.max(...copies.runs.map((c) => c.wallMs));
        const spanCeiling = (all * one.timing.computeSpanMs) / Math.max(...copies.runs.map((c) => c.timing.computeSpanMs));
        runs.push({ one, many, ceiling, spanCeiling, processCeiling: (all * one.processMs) / copies.processMs, serial, bound: one.processMs / (serial + (one.processMs - serial) / ceiling) });
      }
      const same = readFileSync(join(dir, 'h1.obj')).equals(readFileSync(join(dir, 'hn.obj')));
      const ratios = runs.map((r) => r.one.wallMs / r.many.wallMs);
      const speedup = median(ratios);
      const processRatios = runs.map((r) => r.one.processMs / r.many.processMs);
      const spanRatios = runs.map((r) => r.one.timing.computeSpanMs / r.many.timing.computeSpanMs);
      const spanCeilings = runs.map((r) => r.spanCeiling);
      const ceilings = runs.map((r) => r.ceiling);
      const processCeilings = runs.map((r) => r.processCeiling);
      const bounds = runs.map((r) => r.bound);
      const shares = runs.map((r) => r.one.processMs / r.many.processMs / r.bound);
      const phases = (k) => Object.fromEntries(Object.keys(runs[0][k].phasesMs).map((p) => [p, median(runs.map((r) => r[k].phasesMs[p]))]));
      results.horse = {
        points: runs[0].one.points,
        threads: runs[0].many.threads,
        rounds,
        oneThreadMs: median(runs.map((r) => r.one.wallMs)),
        allThreadsMs: median(runs.map((r) => r.many.wallMs)),
        computeSpanMs: { oneThread: median(runs.map((r) => r.one.timing.computeSpanMs)), allThreads: median(runs.map((r) => r.many.timing.computeSpanMs)) },
        spanReadMs: { oneThread: median(runs.map((r) => spanUse(r.one).readMs)), allThreads: median(runs.map((r) => spanUse(r.many).readMs)) },
        spanBusyShare: { oneThread: median(runs.map((r) => spanUse(r.one).busyShare)), allThreads: median(runs.map((r) => spanUse(r.many).busyShare)) },
        computeSpanSpeedup: { value: median(spanRatios), target: TARGET_SPEEDUP, met: median(spanRatios) >= TARGET_SPEEDUP, spread: [Math.min(...spanRatios), Math.max(...spanRatios)], rounds: spanRatios },
        processSpeedup: { value: median(processRatios), spread: [Math.min(...processRatios), Math.max(...processRatios)], rounds: processRatios },
        deformSpeedup: { value: speedup, spread: [Math.min(...ratios), Math.max(...ratios)], rounds: ratios },
        processMs: { oneThread: median(runs.map((r) => r.one.processMs)), allThreads: median(runs.map((r) => r.many.processMs)) },
        phasesMs: { oneThread: phases('one'), allThreads: phases('many') },
        independentCopiesSpeedup: { value: median(ceilings), spread: [Math.min(...ceilings), Math.max(...ceilings)] },
        independentCopiesSpanSpeedup: { value: median(spanCeilings), spread: [Math.min(...spanCeilings), Math.max(...spanCeilings)] },
        independentCopiesProcessSpeedup: { value: median(processCeilings), spread: [Math.min(...processCeilings), Math.max(...processCeilings)] },
        serialStartMs: median(runs.map((r) => r.serial)),
        serialBound: { value: median(bounds), spread: [Math.min(...bounds), Math.max(...bounds)] },
        shareOfBound: { value: median(shares), spread: [Math.min(...shares), Math.max(...shares)] },
        maxRSSBytes: { oneThread: Math.max(...runs.map((r) => r.one.maxRSSBytes)), allThreads: Math.max(...runs.map((r) => r.many.maxRSSBytes)) },
        cpuMs: { oneThread: median(runs.map((r) => r.one.cpuMs)), allThreads: median(runs.map((r) => r.many.cpuMs)) },
        wholeMatrixBytes: runs[0].one.storedBytes,
        identicalOutput: same,
      };
      const h = results.horse;
      const ms = (x) => x.toFixed(0).padStart(7);
      say(`\nCLI: somigliana deform on the horse (${h.points} points, f64), ${rounds} alternating rounds (medians), ${all} cores`);
      say(`threads  span ms  deform ms  process ms   CPU ms   peak memory   chunks/thread   phases ms: startup wasm cage mesh deform finish`);
      for (const [t, k, last] of [['1', 'oneThread', runs.at(-1).one], [String(h.threads), 'allThreads', runs.at(-1).many]]) {
        const p = h.phasesMs[k];
        say(
          `${t.padEnd(7)} ${ms(h.computeSpanMs[k])}  ${ms(k === 'oneThread' ? h.oneThreadMs : h.allThreadsMs)}    ${ms(h.processMs[k])}  ${ms(h.cpuMs[k])}   ${mb(h.maxRSSBytes[k]).padStart(11)}   ${last.timing.chunksByThread.join('+').padEnd(13)}   ${['started', 'wasm', 'cage', 'mesh', 'deform', 'finish'].map((x) => p[x].toFixed(0)).join(' ')}`,
        );
      }
      say(`(span: from the first chunk's start on any thread to the last result handed to the writer, what the threads share out, on one clock;`);
      say(` deform: from the end of the mesh read to the last byte written; process: the whole command, Node's start included;`);
      say(` CPU: the process's user + system time, all threads; chunks/thread: the last round's, this thread first. The whole coordinate matrix would be ${mb(h.wholeMatrixBytes)}.)`);
      const list = (xs) => xs.map((x) => x.toFixed(2)).join(', ');
      const cs = h.computeSpanSpeedup;
      say(
        `compute span: speed-up ${cs.value.toFixed(2)} (rounds ${list(spanRatios)})   target ≥ ${TARGET_SPEEDUP} on 2 cores ${cs.met ? 'ok' : 'MISSED'}${all !== 2 ? ` (this machine has ${all})` : ''}  [the target is checked here]; outputs identical: ${same ? 'yes' : 'NO'}`,
      );
      say(
        ` (with ${all} threads the span starts during the mesh read: this thread still read for ${h.spanReadMs.allThreads.toFixed(0)} ms of it; the threads computed chunks ${(100 * h.spanBusyShare.allThreads).toFixed(0)}% of the span, against ${(100 * h.spanBusyShare.oneThread).toFixed(0)}% with 1)`,
      );
      say(`${all} independent one-thread runs at once, against one alone: ${median(spanCeilings).toFixed(2)} in their compute spans (rounds ${list(spanCeilings)}), what the machine allowed;`);
      say(` ${median(ceilings).toFixed(2)} in the deform phase (rounds ${list(ceilings)}); ${median(processCeilings).toFixed(2)} as whole processes (rounds ${list(processCeilings)}), each with its own start`);
      say(`deform phase alone: speed-up ${speedup.toFixed(2)} (rounds ${list(ratios)}), overstated: with ${all} threads the first chunks are computed before this phase`);
      say(
        `whole process (context; the target is not checked here): speed-up ${h.processSpeedup.value.toFixed(2)} (rounds ${list(processRatios)}) against a cap of ${h.serialBound.value.toFixed(2)} (rounds ${list(bounds)}):`,
      );
      say(
        ` the one-thread run's serial start (Node, imports, wasm, cage: ${h.serialStartMs.toFixed(0)} ms of ${h.processMs.oneThread.toFixed(0)}) with the rest sped up as the copies' was; reached ${h.shareOfBound.value.toFixed(2)} of it (median of the rounds' shares, ${h.shareOfBound.spread.map((x) => x.toFixed(2)).join('–')})`,
      );
    } else {
      say('\n(../shared/data/horse not found: the CLI horse case is skipped)');
    }

    const count = quick ? 100_000 : 1_000_000;
    const models = join(root, 'public', 'models');
    const pts = join(dir, 'points.obj');
    pointsInside(lib, join(models, 'bar.cage.obj'), count, 2026, pts);
    const margs = ['--mesh', pts, '--cage', join(models, 'bar.cage.obj'), '--deformed-cage', join(models, 'bar.pose-bend.obj')];
    const mrounds = quick ? 1 : 3;
    const mruns = [];
    // 1 thread and every core alternate, as on the horse (fewer rounds: some 30 s each).
    for (let r = 0; r < mrounds; r++) {
      mruns.push(alternate(root, margs, all, r, join(dir, 'm')));
    }
    const msame = readFileSync(join(dir, 'm1.obj')).equals(readFileSync(join(dir, 'mn.obj')));
    const mRatios = mruns.map((r) => r.one.processMs / r.many.processMs);
    const mSpanRatios = mruns.map((r) => r.one.timing.computeSpanMs / r.many.timing.computeSpanMs);
    const m = mruns[0].many;
    const rss = Math.max(...mruns.flatMap((r) => [r.one.maxRSSBytes, r.many.maxRSSBytes]));
    results.million = {
      points: m.points,
      threads: m.threads,
      rounds: mrounds,
      chunkPoints: m.chunkPoints,
      processMs: { oneThread: median(mruns.map((r) => r.one.processMs)), allThreads: median(mruns.map((r) => r.many.processMs)) },
      computeSpanMs: { oneThread: median(mruns.map((r) => r.one.timing.computeSpanMs)), allThreads: median(mruns.map((r) => r.many.timing.computeSpanMs)) },
      speedup: { value: median(mRatios), target: TARGET_SPEEDUP, met: median(mRatios) >= TARGET_SPEEDUP, spread: [Math.min(...mRatios), Math.max(...mRatios)], rounds: mRatios },
      computeSpanSpeedup: { value: median(mSpanRatios), spread: [Math.min(...mSpanRatios), Math.max(...mSpanRatios)], rounds: mSpanRatios },
      wholeMatrixBytes: m.storedBytes,
      maxRSSBytes: {
        value: rss,
        target: TARGET_MILLION_RSS,
        oneThread: Math.max(...mruns.map((r) => r.one.maxRSSBytes)),
        allThreads: Math.max(...mruns.map((r) => r.many.maxRSSBytes)),
      },
      identicalOutput: msame,
    };
    const mm = results.million;
    const sec = (x) => (x / 1e3).toFixed(1).padStart(6);
    say(`\nCLI: ${m.points} points inside the bar's cage (seeded), bend pose, chunks of ${m.chunkPoints}, ${mrounds} alternating round${mrounds > 1 ? 's' : ''} (medians), ${all} cores`);
    say(`threads  process s  span s   points/s   peak memory`);
    for (const [t, k] of [['1', 'oneThread'], [String(m.threads), 'allThreads']]) {
      say(`${t.padEnd(7)} ${sec(mm.processMs[k])}     ${sec(mm.computeSpanMs[k])}  ${((m.points / mm.processMs[k]) * 1e3).toFixed(0).padStart(8)}   ${mb(mm.maxRSSBytes[k]).padStart(11)}`);
    }
    say(
      `whole process: speed-up ${mm.speedup.value.toFixed(2)} (rounds ${mRatios.map((x) => x.toFixed(2)).join(', ')})   target ≥ ${TARGET_SPEEDUP} on 2 cores ${mm.speedup.met ? 'ok' : 'MISSED'}${all !== 2 ? ` (this machine has ${all})` : ''}  [the target is checked here]; outputs identical: ${msame ? 'yes' : 'NO'}`,
    );
    say(` (compute span: speed-up ${mm.computeSpanSpeedup.value.toFixed(2)}, rounds ${mSpanRatios.map((x) => x.toFixed(2)).join(', ')})`);
    say(
      `peak memory ${mb(rss)} (the most of every run)   target ≤ ${mb(TARGET_MILLION_RSS)}${quick ? ' (for 1 000 000)' : ''} ${rss <= TARGET_MILLION_RSS ? 'ok' : 'MISSED'}   (whole matrix: ${mb(m.storedBytes)})`,
    );
    results.target = { speedup: TARGET_SPEEDUP, checkedOn: CHECKED_ON, context: CONTEXT };
    const met = CHECKED_ON.map((k) => k.split('.').reduce((o, x) => o?.[x], results)).filter(Boolean);
    say(`speed-up target ≥ ${TARGET_SPEEDUP} checked on ${CHECKED_ON.join(' and ')}: ${met.map((x) => x.value.toFixed(2)).join(', ')}, ${met.every((x) => x.met) ? 'ok' : 'MISSED'}`);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  return results;
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const root = join(dirname(fileURLToPath(import.meta.url)), '..');
  const json = process.argv.includes('--json');
  const lib = await import(join(root, 'dist', 'src', 'index.js'));
  await lib.init();
  const r = await benchCli({ root, lib, say: (s) => !json && process.stdout.write(`${s}\n`), quick: process.argv.includes('--quick') });
  if (json) process.stdout.write(`${JSON.stringify(r, null, 2)}\n`);
}
