// `somigliana animate`, run as a user runs it: the frames (a folder of OBJs) are `deform` of the
// library's interpolated cages at t = k / fps (byte for byte); the GLB passes the Khronos
// validator and three's GLTFLoader plays each frame as `deform` gives it (≤ 1e-5 × diameter);
// bad keys files are one-line errors that name the file and the key. Needs a built dist/.
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { CageAnimation, frameTimes, init, parseObj, type Interpolation } from '../web/src/index.ts';
import { expectCliError, maxAbsDiff, runCli, writeIn } from './helpers.ts';
import { glbErrors, playGlb } from './glb.ts';

const models = join(import.meta.dirname, '..', 'public', 'models');
let dir: string;
const cli = (...args: string[]) => runCli(dir, ...args);
const write = (name: string, text: string): string => writeIn(dir, name, text);
const read = (name: string) => readFileSync(join(dir, name), 'utf8');
const positions = (name: string) => parseObj(read(name), name).positions;

/** The bar's keys: rest at 0 s, bend at 0.35 s, twist at 1 s. */
const KEYS = { keys: [{ time: 0, cage: 'bar.cage.obj' }, { time: 0.35, cage: 'poses/bend.obj' }, { time: 1, cage: 'poses/twist.obj' }] };

beforeAll(async () => {
  await init();
  dir = mkdtempSync(join(tmpdir(), 'somigliana-animate-test-'));
  mkdirSync(join(dir, 'poses'));
  for (const f of ['bar.obj', 'bar.cage.obj']) copyFileSync(join(models, f), join(dir, f));
  copyFileSync(join(models, 'bar.pose-bend.obj'), join(dir, 'poses', 'bend.obj'));
  copyFileSync(join(models, 'bar.pose-twist.obj'), join(dir, 'poses', 'twist.obj'));
  write('keys.json', JSON.stringify(KEYS));
});

/** Writes the library's interpolated cages at the frame times as OBJ files `prefix_k.obj`; returns their names. */
function interpolatedCages(prefix: string, interpolation: Interpolation, fps: number, dim: 2 | 3 = 3, keys = KEYS, rest = 'bar.cage.obj'): string[] {
  const restPos = Float64Array.from(positions(rest)).filter((_, i) => dim === 3 || i % 3 !== 2);
  const anim = new CageAnimation(
    restPos,
    keys.keys.map((k) => ({ time: k.time, positions: Float64Array.from(positions(k.cage)).filter((_, i) => dim === 3 || i % 3 !== 2) })),
    { dim, interpolation },
  );
  return Array.from(frameTimes(keys.keys[0].time, keys.keys[keys.keys.length - 1].time, fps), (t, k) => {
    const p = anim.at(t);
    let s = '';
    for (let i = 0; i < p.length; i += dim) s += `v ${p[i]} ${p[i + 1]} ${dim === 3 ? p[i + 2] : 0}\n`;
    return write(`${prefix}_${k}.obj`, s);
  });
}

describe('somigliana animate', () => {
  for (const interpolation of ['smooth', 'similarity'] as const) {
    it(`writes frame_0000.obj … as deform of the ${interpolation} cages at k / fps`, () => {
      const r = cli('animate', '--mesh', 'bar.obj', '--cage', 'bar.cage.obj', '--keys', 'keys.json', '--fps', '8', '--interpolation', interpolation, '--out', `frames-${interpolation}/`, '--threads', '2');
      expect(r.err).toBe('');
      expect(r.code).toBe(0);
      const cages = interpolatedCages(`cage-${interpolation}`, interpolation, 8);
      expect(cages).toHaveLength(9); // 0, 1/8, …, 1
      const e = cli('deform', '--mesh', 'bar.obj', '--cage', 'bar.cage.obj', '--deformed-cage', ...cages, '--out', `expected-${interpolation}/frame_%04d.obj`);
      expect(e.err).toBe('');
      const files = readdirSync(join(dir, `frames-${interpolation}`)).sort();
      expect(files).toEqual(cages.map((_, k) => `frame_${String(k).padStart(4, '0')}.obj`));
      for (const f of files) expect(read(`frames-${interpolation}/${f}`), f).toBe(read(`expected-${interpolation}/${f}`));
      // The frames move: consecutive frames differ, and the first and last keys are the rest and twist.
      expect(maxAbsDiff(positions(`frames-${interpolation}/frame_0003.obj`), positions(`frames-${interpolation}/frame_0004.obj`))).toBeGreaterThan(1e-3);
      expect(maxAbsDiff(positions(`frames-${interpolation}/frame_0000.obj`), positions('bar.obj'))).toBeLessThan(1e-9);
    });
  }

  it('the interpolations differ between keys (smooth and similarity are not linear)', () => {
    const [lin, smooth, sim] = (['linear', 'smooth', 'similarity'] as const).map((m) => positions(interpolatedCages(`mid-${m}`, m, 8)[5]));
    expect(maxAbsDiff(lin, smooth)).toBeGreaterThan(1e-3);
    expect(maxAbsDiff(lin, sim)).toBeGreaterThan(1e-3);
  });

  it('writes a GLB that the Khronos validator accepts and three plays as deform gives each frame', async () => {
    const r = cli('animate', '--mesh', 'bar.obj', '--cage', 'bar.cage.obj', '--keys', 'keys.json', '--fps', '6', '--interpolation', 'similarity', '--out', 'anim.glb', '--json');
    expect(r.err).toBe('');
    expect(r.code).toBe(0);
    const figures = JSON.parse(r.out);
    expect(figures).toMatchObject({ frames: 7, fps: 6, keys: 3, interpolation: 'similarity', poses: 7, out: 'anim.glb' });
    const glb = new Uint8Array(readFileSync(join(dir, 'anim.glb')));
    expect(await glbErrors(glb)).toEqual([]);
    const played = await playGlb(glb);
    const times = frameTimes(0, 1, 6);
    expect(Array.from(played.times)).toEqual(Array.from(Float32Array.from(times)));
    const cages = interpolatedCages('glb', 'similarity', 6);
    cli('deform', '--mesh', 'bar.obj', '--cage', 'bar.cage.obj', '--deformed-cage', ...cages, '--out', 'glb-expected/f_%d.obj');
    const mesh = parseObj(read('bar.obj'), 'bar.obj');
    const rest = mesh.positions;
    let d = 0;
    for (let c = 0; c < 3; c++) {
      const xs = Array.from(rest).filter((_, i) => i % 3 === c);
      d += (Math.max(...xs) - Math.min(...xs)) ** 2;
    }
    const diameter = Math.sqrt(d);
    for (let k = 0; k < times.length; k++) {
      expect(maxAbsDiff(played.frame(k), positions(`glb-expected/f_${k}.obj`)), `frame ${k}`).toBeLessThanOrEqual(1e-5 * diameter);
    }
    expect(maxAbsDiff(played.frame(2), positions('glb-expected/f_3.obj'))).toBeGreaterThan(1e-3 * diameter);
    expect(played.triangles.length).toBeGreaterThan(0);
  });

  it('animates a 2D cage (z = 0) as deform does', () => {
    write('sq.obj', 'v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n');
    write('sq-turn.obj', 'v 1 -1 0\nv 2.2 1 0\nv 0.5 1.8 0\nv 0 0.7 0\nf 1 2 3 4\n');
    write('pts.obj', 'v 0.5 0.5 0\nv 1 0.4 0\nv 1.5 0.6 0\nv 1 0.8 0\nf 1 2 4\n');
    const keys = { keys: [{ time: 0.1, cage: 'sq.obj' }, { time: 0.6, cage: 'sq-turn.obj' }] };
    write('keys2.json', JSON.stringify(keys));
    const r = cli('animate', '--mesh', 'pts.obj', '--cage', 'sq.obj', '--keys', 'keys2.json', '--fps', '10', '--interpolation', 'similarity', '--out', 'frames2d', '--threads', '1');
    expect(r.err).toBe('');
    const cages = interpolatedCages('sq2d', 'similarity', 10, 2, keys, 'sq.obj');
    expect(cages).toHaveLength(6); // 0.1 … 0.6
    cli('deform', '--mesh', 'pts.obj', '--cage', 'sq.obj', '--deformed-cage', ...cages, '--out', 'frames2d-expected/frame_%04d.obj');
    for (let k = 0; k < 6; k++) {
      const f = `frame_${String(k).padStart(4, '0')}.obj`;
      expect(read(`frames2d/${f}`), f).toBe(read(`frames2d-expected/${f}`));
    }
  });

  it('bad keys files and options are one-line errors naming the file and the key', () => {
    const run = (keys: string, ...extra: string[]) => cli('animate', '--mesh', 'bar.obj', '--cage', 'bar.cage.obj', '--keys', keys, '--out', 'bad/', ...extra);
    write('k-json.json', '{"keys": [');
    expectCliError(run('k-json.json'), 1, /^somigliana: k-json\.json: not valid JSON/);
    write('k-shape.json', '{"frames": []}');
    expectCliError(run('k-shape.json'), 1, /k-shape\.json: expected \{"keys": \[/);
    write('k-empty.json', '{"keys": []}');
    expectCliError(run('k-empty.json'), 1, /k-empty\.json: "keys" is empty/);
    write('k-time.json', '{"keys": [{"time": 0, "cage": "bar.cage.obj"}, {"time": "1", "cage": "bar.cage.obj"}]}');
    expectCliError(run('k-time.json'), 1, /k-time\.json: keys\[1\]\.time must be a number of seconds, got "1"/);
    write('k-order.json', '{"keys": [{"time": 0, "cage": "bar.cage.obj"}, {"time": 1, "cage": "poses/bend.obj"}, {"time": 1, "cage": "bar.cage.obj"}]}');
    expectCliError(run('k-order.json'), 1, /k-order\.json: keys\[2\]\.time \(1\) must be after keys\[1\]\.time \(1\)/);
    write('k-cage.json', '{"keys": [{"time": 0, "cage": "bar.cage.obj"}, {"time": 1}]}');
    expectCliError(run('k-cage.json'), 1, /k-cage\.json: keys\[1\]\.cage must be the name of an OBJ file/);
    write('k-missing.json', '{"keys": [{"time": 0, "cage": "bar.cage.obj"}, {"time": 1, "cage": "poses/none.obj"}]}');
    expectCliError(run('k-missing.json'), 1, /k-missing\.json: keys\[1\]: poses\/none\.obj: cannot read \(ENOENT\)/);
    write('poses/short.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n');
    write('k-count.json', '{"keys": [{"time": 0, "cage": "bar.cage.obj"}, {"time": 1, "cage": "poses/short.obj"}]}');
    expectCliError(run('k-count.json'), 1, /k-count\.json: keys\[1\]: poses\/short\.obj has 3 vertices; the rest cage bar\.cage\.obj has 74/);
    write('poses/broken.obj', 'v 0 0 0\nv 1 x 0\n');
    write('k-parse.json', '{"keys": [{"time": 0, "cage": "poses/broken.obj"}]}');
    expectCliError(run('k-parse.json'), 1, /k-parse\.json: keys\[0\]: .*poses\/broken\.obj.*2/);
    expectCliError(run('keys.json', '--interpolation', 'cubic'), 2, /--interpolation must be linear, smooth or similarity, got 'cubic'/);
    expectCliError(run('keys.json', '--fps', '0'), 2, /--fps must be a number of frames a second/);
    expectCliError(run('keys.json', '--deformed-cage', 'x.obj'), 2, /animate takes its cages from --keys/);
    expectCliError(cli('animate', '--mesh', 'bar.obj', '--cage', 'bar.cage.obj', '--keys', 'keys.json', '--out', 'a.obj'), 2, /--out must name a \.glb file or a folder/);
    expectCliError(cli('animate', '--mesh', 'bar.obj', '--cage', 'bar.cage.obj', '--out', 'a.glb'), 2, /missing --keys/);
    expect(existsSync(join(dir, 'bad'))).toBe(false);
  });
});
