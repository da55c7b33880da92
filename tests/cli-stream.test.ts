// The streamed command line (node bin/somigliana.js …): chunks, worker threads, several poses,
// shards and `join`, the memory bound and the progress bar, on temporary files. Each output is
// compared byte for byte with the library's own whole-matrix result written by `writeObj`.
import { existsSync, mkdtempSync, readFileSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { Cage, CageDeformer, init, objTriangles, parseObj, writeObj } from '../web/src/index.ts';
import { expectCliError, rng, runCli, writeIn } from './helpers.ts';
import type { DeformParams, Method } from '../web/src/index.ts';

const MODELS = join(import.meta.dirname, '..', 'public', 'models');
const model = (file: string) => readFileSync(join(MODELS, file), 'utf8');
let dir: string;
const cli = (...args: string[]) => runCli(dir, ...args);
const write = (name: string, text: string): string => writeIn(dir, name, text);
const read = (name: string): Buffer => readFileSync(join(dir, name));

const BAR_CAGE = model('bar.cage.obj');
const POSES = ['bar.pose-bend.obj', 'bar.pose-twist.obj', 'bar.pose-bulge.obj'];

/** `count` points strictly inside the cage (seeded), as an OBJ with comments, texture lines and faces between them. */
function meshInside(cage: Cage, count: number, seed: number, lo: number[], hi: number[], eol = '\n'): string {
  const next = rng(seed);
  const lines = ['# points inside the cage', 'o cloud'];
  let have = 0;
  while (have < count) {
    const p = Array.from({ length: 3 * 256 }, (_, i) => (cage.dim === 2 && i % 3 === 2 ? 0 : lo[i % 3] + (hi[i % 3] - lo[i % 3]) * next()));
    const inside = cage.inside(cage.dim === 2 ? p.filter((_, i) => i % 3 !== 2) : p);
    for (let i = 0; i < inside.length && have < count; i++) {
      if (!inside[i]) continue;
      lines.push(`v ${p[3 * i]} ${p[3 * i + 1]} ${p[3 * i + 2]}`);
      have++;
      if (have % 97 === 0) lines.push(`vt 0.5 0.5`, `# after vertex ${have}`);
      if (have % 211 === 0 && have >= 3) lines.push(`f ${have - 2} ${have - 1} ${have}`);
    }
  }
  lines.push('f 1 2 3', '# the end');
  return lines.join(eol);
}

/** The library's whole-matrix result, written as the CLI writes it (f64 storage). */
function libraryOutput(meshText: string, cageText: string, poseText: string, method: Method = 'somigliana', params: DeformParams = {}): Buffer {
  const mesh = parseObj(meshText);
  const c = parseObj(cageText);
  const dim = c.dim === 2 ? 2 : 3;
  const cage = dim === 2 ? Cage.polygon(c.positions.filter((_, i) => i % 3 !== 2)) : Cage.mesh(c.positions, objTriangles(c));
  const pts = dim === 2 ? mesh.positions.filter((_, i) => i % 3 !== 2) : mesh.positions;
  const pose = parseObj(poseText).positions;
  const d = CageDeformer.create(cage, pts, { method, precision: 'f64', memoryLimit: 4e9 });
  const out = d.deformF64(dim === 2 ? pose.filter((_, i) => i % 3 !== 2) : pose, params);
  d.dispose();
  cage.dispose();
  return Buffer.from(writeObj(mesh, out, dim));
}

let barCage: Cage;
let MESH: string;
beforeAll(async () => {
  await init();
  dir = mkdtempSync(join(tmpdir(), 'somigliana-cli-stream-'));
  write('cage.obj', BAR_CAGE);
  for (const p of POSES) write(p, model(p));
  const c = parseObj(BAR_CAGE);
  barCage = Cage.mesh(c.positions, objTriangles(c));
  // 1500 points: 3D Somigliana takes well under a second for them.
  MESH = meshInside(barCage, 1500, 7, [-2.1, -0.6, -0.6], [2.1, 0.6, 0.6]);
  write('mesh.obj', MESH);
});

const base = ['deform', '--mesh', 'mesh.obj', '--cage', 'cage.obj'];

/** Writes MESH as `name` with some of its vertices (0-based index → `v` record) moved. */
function writeMoved(name: string, moved: Record<number, string>) {
  const lines = MESH.split('\n');
  const vAt = lines.flatMap((l, i) => (l.startsWith('v ') ? [i] : []));
  for (const [k, v] of Object.entries(moved)) lines[vAt[Number(k)]] = v;
  write(name, lines.join('\n'));
}

describe('chunks and threads give the bytes of the whole-matrix run', () => {
  it('3D Somigliana: any chunk size and thread count equal the library (f64) byte for byte', () => {
    const want = libraryOutput(MESH, BAR_CAGE, model(POSES[0]), 'somigliana', { blend: 0.5, sigma: 1 });
    const runs: [string, string][] = [
      ['1', '100000'], // one chunk: the old whole-matrix path
      ['1', '7'],
      ['3', '7'],
      ['2', '1'],
      ['2', '333'],
    ];
    for (const [threads, chunk] of runs) {
      const out = `c-${threads}-${chunk}.obj`;
      const r = cli(...base, '--deformed-cage', POSES[0], '--out', out, '--blend', '0.5', '--sigma', '1', '--threads', threads, '--chunk', chunk, '--json');
      expect(r.code, r.err).toBe(0);
      const j = JSON.parse(r.out);
      expect(j.threads).toBe(Math.min(Number(threads), Math.ceil(1500 / Number(chunk))));
      expect(j.chunks).toBe(Math.ceil(1500 / Math.min(Number(chunk), 1500)));
      // With workers, the first chunks go to them while the mesh is read (at the 1024th point
      // here; at least as many as they queue), once the points read hold them and a chunk for
      // every thread after them.
      const room = Number(threads) > 1 ? Math.max(0, Math.floor(1024 / Number(chunk)) - Number(threads)) : 0;
      expect(j.chunksWhileReading).toBeGreaterThanOrEqual(Math.min(2 * (Number(threads) - 1), room));
      expect(j.chunksWhileReading).toBeLessThanOrEqual(room);
      expect(read(out).equals(want), `--threads ${threads} --chunk ${chunk}`).toBe(true);
    }
    // The points did move (the comparison is not between two copies of the input).
    expect(want.equals(Buffer.from(MESH))).toBe(false);
  });

  it('Green and MVC, and f32 storage, do not depend on the chunking either', () => {
    for (const [method, precision] of [['green', 'f64'], ['mvc', 'f64'], ['somigliana', 'f32']]) {
      const a = cli(...base, '--deformed-cage', POSES[1], '--out', 'a.obj', '--method', method, '--precision', precision, '--threads', '1', '--chunk', '5000');
      const b = cli(...base, '--deformed-cage', POSES[1], '--out', 'b.obj', '--method', method, '--precision', precision, '--threads', '2', '--chunk', '13');
      expect(a.code, a.err).toBe(0);
      expect(b.code, b.err).toBe(0);
      expect(read('a.obj').equals(read('b.obj')), `${method} ${precision}`).toBe(true);
      if (precision === 'f64') expect(read('a.obj').equals(libraryOutput(MESH, BAR_CAGE, model(POSES[1]), method as Method))).toBe(true);
    }
  });

  it('2D, a file over the 1 MB read block with CRLF line ends and no final newline: the bytes of writeObj', () => {
    const square = 'v 0 0 0\nv 3 0 0\nv 3 2 0\nv 0 2 0\nf 1 2 3 4\n';
    const moved = 'v 0 0 0\nv 3.5 0.4 0\nv 3.2 2.6 0\nv -0.2 2 0\nf 1 2 3 4\n';
    write('sq.obj', square);
    write('sqdef.obj', moved);
    const sq = Cage.polygon([0, 0, 3, 0, 3, 2, 0, 2]);
    const text = meshInside(sq, 40000, 11, [0, 0, 0], [3, 2, 0], '\r\n');
    sq.dispose();
    expect(text.length).toBeGreaterThan(1 << 20);
    write('big2d.obj', text);
    const r = cli('deform', '--mesh', 'big2d.obj', '--cage', 'sq.obj', '--deformed-cage', 'sqdef.obj', '--out', 'big2d-out.obj', '--threads', '2', '--chunk', '999');
    expect(r.code, r.err).toBe(0);
    expect(read('big2d-out.obj').equals(libraryOutput(text, square, moved))).toBe(true);
  });

  it('points outside the cage: the count and first indices of the whole run, whatever the chunks; no output left', () => {
    writeMoved('far.obj', { 700: 'v 9 0 0', 1400: 'v 0 0 -4' });
    for (const [threads, chunk] of [['1', '64'], ['2', '1'], ['2', '700']]) {
      const r = cli('deform', '--mesh', 'far.obj', '--cage', 'cage.obj', '--deformed-cage', POSES[0], '--out', 'far-out.obj', '--threads', threads, '--chunk', chunk);
      expectCliError(r, 1, /2 of 1500 points lie outside or on the cage \(first: 700, 1400\)/);
    }
    expect(readdirSync(dir).filter((f) => f.startsWith('far-out'))).toEqual([]);
  });

  it('a chunk outside the cage that a worker was given while the mesh was read: the same whole-run message', () => {
    writeMoved('far3.obj', { 3: 'v 0 5 0', 1400: 'v 0 0 -4' });
    // Chunks of 2: the worker's second chunk, [2, 4), holds point 3.
    const r = cli('deform', '--mesh', 'far3.obj', '--cage', 'cage.obj', '--deformed-cage', POSES[0], '--out', 'far3-out.obj', '--threads', '2', '--chunk', '2');
    expectCliError(r, 1, /2 of 1500 points lie outside or on the cage \(first: 3, 1400\)/);
    expect(readdirSync(dir).filter((f) => f.startsWith('far3-out'))).toEqual([]);
  });
});

describe('--json timing: the compute span on one clock for every thread', () => {
  it('chunks per thread add up, and the span lies within the command, after the cage (after the mesh read with one thread)', () => {
    for (const threads of ['1', '2', '3']) {
      const r = cli(...base, '--deformed-cage', POSES[0], '--out', `t-${threads}.obj`, '--threads', threads, '--chunk', '100', '--json');
      expect(r.code, r.err).toBe(0);
      const j = JSON.parse(r.out);
      const t = j.timing;
      // The end of a phase, in ms since the process started (phasesMs: each phase's length).
      const at = (phase: string) => {
        let sum = 0;
        for (const [k, v] of Object.entries(j.phasesMs as Record<string, number>)) {
          sum += v;
          if (k === phase) return sum;
        }
        throw new Error(`no phase ${phase}`);
      };
      expect(t.chunksByThread).toHaveLength(j.threads);
      expect(t.chunksByThread.reduce((a: number, b: number) => a + b, 0)).toBe(j.chunks);
      // Every thread computed some (the workers get the first chunks while the mesh is read).
      for (const c of t.chunksByThread) expect(c, `--threads ${threads}`).toBeGreaterThan(0);
      // A worker's chunk stamped on its own clock would start before the cage was set up here.
      expect(t.computeStartMs).toBeGreaterThanOrEqual(at(threads === '1' ? 'mesh' : 'cage'));
      expect(t.computeStartMs).toBeLessThanOrEqual(t.computedMs);
      expect(t.computedMs).toBeLessThanOrEqual(t.handedOverMs);
      expect(t.handedOverMs).toBeLessThanOrEqual(at('finish'));
      expect(t.computeSpanMs).toBeCloseTo(t.handedOverMs - t.computeStartMs, 6);
      // One thread's chunks follow one another within the span (timestamps rounded to 1e-3 ms or so).
      for (const b of t.busyMsByThread) {
        expect(b).toBeGreaterThan(0);
        expect(b).toBeLessThanOrEqual(t.computeSpanMs + 0.05);
      }
    }
  });
});

describe('several deformed cages share one precompute', () => {
  it('equal separate runs, into a pattern, a %04d pattern and a folder', () => {
    const separate = POSES.map((p, i) => {
      const r = cli(...base, '--deformed-cage', p, '--out', `sep-${i}.obj`, '--threads', '1');
      expect(r.code, r.err).toBe(0);
      return read(`sep-${i}.obj`);
    });
    expect(separate[0].equals(separate[1])).toBe(false);
    // Several files after one flag, with threads and small chunks.
    const a = cli(...base, '--deformed-cage', ...POSES, '--out', 'multi_{name}.obj', '--threads', '2', '--chunk', '100', '--json');
    expect(a.code, a.err).toBe(0);
    expect(JSON.parse(a.out).poses).toBe(3);
    POSES.forEach((p, i) => expect(read(`multi_${p.replace(/\.obj$/, '')}.obj`).equals(separate[i]), p).toBe(true));
    // The flag repeated, numbered frames.
    const b = cli(...base, '--deformed-cage', POSES[2], '--deformed-cage', POSES[0], '--out', 'frames/frame_%04d.obj', '--threads', '1');
    expect(b.code, b.err).toBe(0);
    expect(readdirSync(join(dir, 'frames')).sort()).toEqual(['frame_0000.obj', 'frame_0001.obj']);
    expect(read('frames/frame_0000.obj').equals(separate[2])).toBe(true);
    expect(read('frames/frame_0001.obj').equals(separate[0])).toBe(true);
    // A folder, created when --out ends with '/'.
    const c = cli(...base, '--deformed-cage', ...POSES, '--out', 'posed/');
    expect(c.code, c.err).toBe(0);
    expect(readdirSync(join(dir, 'posed')).sort()).toEqual(POSES.slice().sort());
    POSES.forEach((p, i) => expect(read(join('posed', p)).equals(separate[i])).toBe(true));
  });
});

describe('shards (--range) and join', () => {
  it('shards in any order join to the bytes of one run, for each pose', () => {
    const whole = cli(...base, '--deformed-cage', POSES[0], POSES[1], '--out', 'whole_{name}.obj');
    expect(whole.code, whole.err).toBe(0);
    const ranges = ['0:400', '400:401', '401:1100', '1100:1500'];
    ranges.forEach((r, k) => {
      const s = cli(...base, '--deformed-cage', POSES[0], POSES[1], '--out', `s${k}_{name}.obj`, '--range', r, '--threads', String(1 + (k % 2)), '--chunk', '150', '--json');
      expect(s.code, s.err).toBe(0);
      const [a, b] = r.split(':').map(Number);
      expect(JSON.parse(s.out)).toMatchObject({ points: b - a, meshPoints: 1500, range: [a, b] });
    });
    for (const p of POSES.slice(0, 2)) {
      const name = p.replace(/\.obj$/, '');
      const shard = read(`s2_${name}.obj`).toString().split('\n');
      expect(shard[0]).toMatch(/^# somigliana-shard \{/);
      expect(shard.filter((l) => l.startsWith('v '))).toHaveLength(699);
      const j = cli('join', '--mesh', 'mesh.obj', '--out', `joined_${name}.obj`, `s3_${name}.obj`, `s1_${name}.obj`, `s0_${name}.obj`, `s2_${name}.obj`);
      expect(j.code, j.err).toBe(0);
      expect(j.err).toBe('');
      expect(read(`joined_${name}.obj`).equals(read(`whole_${name}.obj`)), p).toBe(true);
    }
  });

  describe('join refuses shards that do not fit together, in one line', () => {
    const shard = (out: string, range: string, ...extra: string[]) => {
      const r = cli(...base, '--deformed-cage', POSES[0], '--out', out, '--range', range, ...extra);
      expect(r.code, r.err).toBe(0);
      return out;
    };
    beforeAll(() => {
      shard('j0.obj', '0:700');
      shard('j1.obj', '700:1500');
      shard('j1b.obj', '600:1500');
      shard('j1c.obj', '800:1500');
      shard('j1-nu.obj', '700:1500', '--nu', '0.2');
      const other = cli(...base, '--deformed-cage', POSES[1], '--out', 'j1-twist.obj', '--range', '700:1500');
      expect(other.code, other.err).toBe(0);
      write('other-mesh.obj', MESH.replace('# the end', '# another end'));
      // A truncated shard: its last vertex line dropped.
      write('j1-short.obj', read('j1.obj').toString().replace(/v [^\n]*\n$/, ''));
    });
    const cases: [string, string[], RegExp][] = [
      ['an overlap', ['j0.obj', 'j1b.obj'], /j1b\.obj: points 600:1500 overlap j0\.obj \(points 0:700\)/],
      ['a gap', ['j0.obj', 'j1c.obj'], /no shard holds points 700:800 of the 1500 \(after j0\.obj, before j1c\.obj\)/],
      ['a missing end', ['j0.obj'], /no shard holds points 700:1500 of the 1500 \(after j0\.obj\)/],
      ['a missing start', ['j1.obj'], /no shard holds points 0:700 of the 1500 \(before j1\.obj\)/],
      ['other parameters', ['j0.obj', 'j1-nu.obj'], /j1-nu\.obj: made with another cage, method, precision or parameters than j0\.obj/],
      ['another pose', ['j0.obj', 'j1-twist.obj'], /j1-twist\.obj: made for another deformed cage \(bar\.pose-twist\.obj\) than j0\.obj \(bar\.pose-bend\.obj\)/],
      ['a truncated shard', ['j0.obj', 'j1-short.obj'], /j1-short\.obj: holds 799 vertices but its header says points 700:1500 \(800\)/],
      ['a file that is not a shard', ['j0.obj', 'mesh.obj'], /mesh\.obj:1: not a shard of somigliana deform --range/],
    ];
    for (const [name, shards, msg] of cases) {
      it(name, () => {
        const r = cli('join', '--mesh', 'mesh.obj', '--out', 'bad-join.obj', ...shards);
        expectCliError(r, 1, msg);
        expect(existsSync(join(dir, 'bad-join.obj'))).toBe(false);
      });
    }
    it('another mesh than the shards were made from', () => {
      const r = cli('join', '--mesh', 'other-mesh.obj', '--out', 'bad-join.obj', 'j0.obj', 'j1.obj');
      expectCliError(r, 1, /other-mesh\.obj: not the mesh the shards were made from \(mesh\.obj; the file's SHA-256 differs\)/);
    });
    it('usage errors', () => {
      for (const [args, msg] of [
        [['--out', 'x.obj', 'j0.obj'], /missing --mesh/],
        [['--mesh', 'mesh.obj', 'j0.obj'], /missing --out/],
        [['--mesh', 'mesh.obj', '--out', 'x.obj'], /join needs at least one shard file/],
        [['--mesh', 'mesh.obj', '--out', 'x.obj', '--frob', 'j0.obj'], /unknown option '--frob' for join/],
      ] as [string[], RegExp][]) {
        const r = cli('join', ...args);
        expectCliError(r, 2, msg);
      }
    });
  });
});

describe('memory', () => {
  it('a run that the whole-matrix path refused completes, its peak memory below the whole matrix', () => {
    // 20 000 points × (9·74 + 4·144) numbers × 8 bytes ≈ 199 MB of coordinates: more than the
    // limit, and more than the whole process may take here.
    write('many.obj', meshInside(barCage, 20000, 5, [-2.1, -0.6, -0.6], [2.1, 0.6, 0.6]));
    const limit = 20e6;
    const budget = 160e6;
    const r = cli('deform', '--mesh', 'many.obj', '--cage', 'cage.obj', '--deformed-cage', POSES[0], '--out', 'many-out.obj', '--memory-limit', String(limit), '--threads', '1', '--json');
    expect(r.code, r.err).toBe(0);
    const j = JSON.parse(r.out);
    expect(j.storedBytes).toBe(8 * 20000 * (9 * 74 + 4 * 144));
    expect(j.storedBytes).toBeGreaterThan(budget);
    expect(j.chunkBytes).toBeLessThanOrEqual(limit);
    expect(j.maxRSSBytes).toBeGreaterThan(0);
    expect(j.maxRSSBytes).toBeLessThan(budget);
    expect(read('many-out.obj').toString().split('\n').filter((l) => l.startsWith('v '))).toHaveLength(20000);
    // The library's whole-matrix path refuses the same request.
    const mesh = parseObj(read('many.obj').toString());
    expect(() => CageDeformer.create(barCage, mesh.positions, { precision: 'f64', memoryLimit: limit })).toThrow(/would need about 198\.7 MB but the memory limit is 20\.0 MB/);
  });

  it('refuses, with the estimate, only a limit below one point', () => {
    const r = cli(...base, '--deformed-cage', POSES[0], '--out', 'x.obj', '--memory-limit', '5000');
    expect(r.code).toBe(1);
    expect(r.err.trim().split('\n')).toHaveLength(1);
    // 9·74 + 4·144 = 1242 numbers × 8 bytes = 9936 bytes.
    expect(r.err).toMatch(/the coordinates would need about 9\.9 kB even one point at a time but the memory limit is 5\.0 kB; raise --memory-limit/);
  });
});

describe('progress on stderr', () => {
  it('off when stderr is not a terminal; --progress prints the bar line with points, rate and time; --quiet nothing', () => {
    const plain = cli(...base, '--deformed-cage', POSES[0], '--out', 'p.obj');
    expect(plain.err).toBe('');
    const p = cli(...base, '--deformed-cage', POSES[0], '--out', 'p.obj', '--progress', '--threads', '2');
    expect(p.code, p.err).toBe(0);
    const last = p.err.trim().split('\n').pop()!;
    expect(last).toMatch(/^somigliana: \[#{24}\] 1500\/1500 points · [\d.]+k? points\/s · \d+:\d\d$/);
    const q = cli(...base, '--deformed-cage', POSES[0], '--out', 'p.obj', '--quiet');
    expect(q.code).toBe(0);
    expect(q.err).toBe('');
  });
});

describe('bad --threads, --chunk, --range and --out values: one line, exit status 2', () => {
  const args = [...base, '--deformed-cage', POSES[0], '--out', 'x.obj'];
  const cases: [string, string[], RegExp, number][] = [
    ['zero threads', ['--threads', '0'], /--threads must be a whole number ≥ 1, got '0'/, 2],
    ['fractional threads', ['--threads', '1.5'], /--threads must be a whole number ≥ 1, got '1\.5'/, 2],
    ['threads not a number', ['--threads', 'many'], /--threads must be a whole number ≥ 1, got 'many'/, 2],
    ['too many threads', ['--threads', '100000'], /--threads must be at most 256/, 2],
    ['zero chunk', ['--chunk', '0'], /--chunk must be a whole number ≥ 1, got '0'/, 2],
    ['a range without a colon', ['--range', '100'], /--range must be START:END with whole numbers START < END .*got '100'/, 2],
    ['an empty range', ['--range', '5:5'], /--range must be START:END .*got '5:5'/, 2],
    ['a backwards range', ['--range', '9:3'], /--range must be START:END .*got '9:3'/, 2],
    ['a negative range', ['--range', '-1:3'], /--range must be START:END .*got '-1:3'/, 2],
    ['a range past the mesh', ['--range', '1000:1501'], /--range 1000:1501 is not within the 1500 points of mesh\.obj/, 1],
    ['--quiet with --progress', ['--quiet', '--progress'], /--quiet and --progress contradict each other/, 2],
  ];
  for (const [name, extra, msg, code] of cases) {
    it(name, () => {
      const r = cli(...args, ...extra);
      expectCliError(r, code, msg);
    });
  }
  it('one --out file for several poses, or two poses on one file', () => {
    const r = cli(...base, '--deformed-cage', POSES[0], POSES[1], '--out', 'x.obj');
    expect(r.code).toBe(2);
    expect(r.err).toMatch(/--out 'x\.obj' names one file but 2 deformed cages were given; name a folder or a pattern/);
    const s = cli(...base, '--deformed-cage', POSES[0], POSES[0], '--out', 'y_{name}.obj');
    expectCliError(s, 2, /gives the same file y_bar\.pose-bend\.obj for bar\.pose-bend\.obj and bar\.pose-bend\.obj/);
  });
});

describe('the progress bar on a terminal', () => {
  /** A stand-in for process.stderr on a terminal of `columns` columns, recording what is written. */
  const terminal = (columns: number) => ({ isTTY: true, columns, text: '', write(s: string) { this.text += s; } });
  const load = async () => (await import(join(import.meta.dirname, '..', 'bin', 'cli-progress.js'))) as {
    Progress: new (total: number, mode: string, stream: unknown) => { t0: number; last: number; update(done: number): void; finish(): void };
  };

  it('stays silent during the first second, then redraws one line in place that fits the terminal, and ends it', async () => {
    const { Progress } = await load();
    const tty = terminal(72);
    const p = new Progress(1000, 'auto', tty);
    p.update(100);
    expect(tty.text).toBe('');
    p.t0 -= 2000; // as if the run had started two seconds ago
    p.update(500);
    expect(tty.text.startsWith('\r')).toBe(true);
    expect(tty.text).toMatch(/^\rsomigliana: \[#+\.+\] 500\/1000 points · [\d.]+ points\/s · 0:0\d left/);
    expect(tty.text.slice(1).length).toBeLessThan(72);
    p.last -= 1000;
    p.update(1000);
    p.finish();
    const frames = tty.text.split('\r').filter(Boolean);
    expect(frames).toHaveLength(3);
    expect(frames[2]).toMatch(/^somigliana: \[#+\] 1000\/1000 points · [\d.]+ points\/s · 0:0\d\s*\n$/);
    // A narrow terminal: no bar, the figures still whole.
    const narrow = terminal(60);
    const q = new Progress(1000, 'auto', narrow);
    q.t0 -= 2000;
    q.update(500);
    expect(narrow.text).toMatch(/^\rsomigliana: 500\/1000 points · [\d.]+ points\/s · 0:0\d left\s*$/);
    expect(narrow.text.slice(1).length).toBeLessThan(60);
  });

  it('a quick run draws nothing; off when stderr is not a terminal, unless asked', async () => {
    const { Progress } = await load();
    const quick = terminal(80);
    const p = new Progress(10, 'auto', quick);
    p.update(10);
    p.finish();
    expect(quick.text).toBe('');
    const pipe = { ...terminal(80), isTTY: false };
    const q = new Progress(10, 'auto', pipe);
    q.t0 -= 5000;
    q.update(5);
    q.finish();
    expect(pipe.text).toBe('');
    const asked = { ...terminal(80), isTTY: false };
    const r = new Progress(10, 'on', asked);
    r.t0 -= 5000;
    r.update(5);
    r.finish();
    expect(asked.text.split('\n').filter(Boolean)).toHaveLength(2);
    expect(asked.text).not.toContain('\r');
  });
});
