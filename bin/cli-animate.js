// `somigliana animate`: the cage keys of a keys.json file interpolated at every frame time
// (the library's CageAnimation), every frame's cage applied to the mesh by the `deform` engine
// (one precompute shared by all frames: the frames are its poses), and the result written as a
// folder of OBJ frames or as one GLB (the library's writeGlb: one morph target per frame).
import { mkdtempSync, readFileSync, renameSync, rmSync, unlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { UsageError, cageFrom, number, readObj } from './cli-common.js';
import { outputPaths, parseDeform, runDeform } from './cli-deform.js';
import { scanMesh } from './cli-obj.js';

const OWN = { '--keys': 'keys', '--fps': 'fps', '--interpolation': 'interpolation' };
const INTERPOLATIONS = ['linear', 'smooth', 'similarity'];
const KEY_FORMAT = '{"keys": [{"time": 0, "cage": "rest.obj"}, {"time": 1.5, "cage": "pose.obj"}, …]}';

/** The options of `animate`: its own flags, then those of `deform` (as parseDeform checks them). */
export function parseAnimate(argv) {
  const own = { fps: '30', interpolation: 'linear' };
  const seen = new Set();
  const rest = [];
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const [flag, inline] = a.includes('=') ? [a.slice(0, a.indexOf('=')), a.slice(a.indexOf('=') + 1)] : [a, undefined];
    if (flag === '--deformed-cage') throw new UsageError('animate takes its cages from --keys, not --deformed-cage');
    if (flag === '--range') throw new UsageError('animate does not take --range (every frame covers the whole mesh)');
    if (!Object.hasOwn(OWN, flag)) {
      rest.push(a);
      continue;
    }
    const key = OWN[flag];
    if (seen.has(key)) throw new UsageError(`option ${flag} given twice`);
    seen.add(key);
    const value = inline ?? argv[++i];
    if (value === undefined || value === '' || (inline === undefined && value.startsWith('--'))) throw new UsageError(`option ${flag} needs a value`);
    own[key] = value;
  }
  if (!own.keys) throw new UsageError('missing --keys');
  const fps = number('--fps', own.fps, (x) => x > 0 && x <= 1000, 'a number of frames a second in (0, 1000]');
  if (!INTERPOLATIONS.includes(own.interpolation)) {
    throw new UsageError(`--interpolation must be linear, smooth or similarity, got '${own.interpolation}'`);
  }
  // The deform flags are checked by deform's own parser; the keys file stands in for the poses.
  const o = parseDeform([...rest, '--deformed-cage', own.keys]);
  if (/\.(obj|gltf)$/i.test(o.out)) throw new UsageError(`--out must name a .glb file or a folder (e.g. frames/), got '${o.out}'`);
  return { ...o, keys: own.keys, fps, interpolation: own.interpolation, glb: /\.glb$/i.test(o.out) };
}

/**
 * The keys of a keys.json file: each key's time and its cage's positions (`dim` per vertex, the
 * rest cage file's vertex order). Errors name the keys file and the key (`keys[i]`, 0-based as in
 * the JSON array).
 */
export function readKeys(lib, path, restObj, restPath, dim) {
  let data;
  try {
    data = JSON.parse(readFileSync(path, 'utf8'));
  } catch (e) {
    throw new Error(e.code ? `${path}: cannot read (${e.code})` : `${path}: not valid JSON (${e.message})`);
  }
  if (!data || typeof data !== 'object' || !Array.isArray(data.keys)) throw new Error(`${path}: expected ${KEY_FORMAT}`);
  if (data.keys.length === 0) throw new Error(`${path}: "keys" is empty; give at least one key`);
  const keys = [];
  data.keys.forEach((k, i) => {
    const where = `${path}: keys[${i}]`;
    if (!k || typeof k !== 'object' || Array.isArray(k)) throw new Error(`${where} must be an object {"time": seconds, "cage": "file.obj"}`);
    if (typeof k.time !== 'number' || !Number.isFinite(k.time)) throw new Error(`${where}.time must be a number of seconds, got ${JSON.stringify(k.time) ?? 'nothing'}`);
    if (i > 0 && !(k.time > keys[i - 1].time)) throw new Error(`${where}.time (${k.time}) must be after keys[${i - 1}].time (${keys[i - 1].time})`);
    if (typeof k.cage !== 'string' || k.cage === '') throw new Error(`${where}.cage must be the name of an OBJ file (relative to ${path}), got ${JSON.stringify(k.cage) ?? 'nothing'}`);
    const file = join(dirname(path), k.cage);
    let obj;
    try {
      obj = readObj(lib, file);
    } catch (e) {
      throw new Error(`${where}: ${e.message}`);
    }
    if (obj.positions.length !== restObj.positions.length) {
      throw new Error(`${where}: ${file} has ${obj.positions.length / 3} vertices; the rest cage ${restPath} has ${restObj.positions.length / 3} (same count and order needed)`);
    }
    if (dim === 2 && obj.dim !== 2) throw new Error(`${where}: ${file} must have z = 0 for every vertex (the rest cage ${restPath} is 2D)`);
    keys.push({ time: k.time, positions: lib.objPositions(obj, dim) });
  });
  return keys;
}

/** An OBJ of the cage's vertices only (what `deform` reads of a deformed cage), exact to the last bit. */
function cageText(p, dim) {
  let s = '';
  for (let i = 0; i < p.length; i += dim) s += `v ${p[i]} ${p[i + 1]} ${dim === 3 ? p[i + 2] : 0}\n`;
  return s;
}

/** Runs `animate`; the arguments are those of runDeform. */
export async function runAnimate(o, lib, libUrl, codes) {
  // initSync: the library's async init takes some 30 ms longer in Node for the same instance.
  lib.initSync(await lib.compileWasm());
  const restObj = readObj(lib, o.cage);
  const dim = cageFrom(lib, restObj, o.cage).dim;
  const keys = readKeys(lib, o.keys, restObj, o.cage, dim);
  let anim;
  try {
    anim = new lib.CageAnimation(lib.objPositions(restObj, dim), keys, { dim, interpolation: o.interpolation });
  } catch (e) {
    throw new Error(`${o.keys}: ${String(e.message).replace(/^CageAnimation: /, '').replace(/\bkey (\d+)/g, 'keys[$1]')}`);
  }
  const times = anim.frameTimes(o.fps);
  if (times.length === 0) throw new Error(`${o.keys}: no frame time k / ${o.fps} lies between the first key (${anim.start} s) and the last (${anim.end} s); raise --fps`);

  const tmp = mkdtempSync(join(tmpdir(), 'somigliana-animate-'));
  const cleanup = () => rmSync(tmp, { recursive: true, force: true });
  process.on('exit', cleanup);
  try {
    const cages = Array.from(times, (t, k) => {
      const p = join(tmp, `cage_${String(k).padStart(6, '0')}.obj`);
      writeFileSync(p, cageText(anim.at(t), dim));
      return p;
    });
    const pattern = o.glb ? join(tmp, 'mesh_%06d.obj') : join(o.out, 'frame_%04d.obj');
    const d = { ...o, deformed: cages, out: pattern, outputs: outputPaths(pattern, cages) };
    // deform prints its figures as one JSON line: taken here and printed with the animation's.
    let figures = null;
    const write = process.stdout.write;
    if (o.json) {
      process.stdout.write = (chunk, ...rest) => {
        if (figures === null && typeof chunk === 'string' && chunk.startsWith('{')) {
          figures = JSON.parse(chunk);
          return true;
        }
        return write.call(process.stdout, chunk, ...rest);
      };
    }
    try {
      await runDeform(d, lib, libUrl, codes);
    } finally {
      process.stdout.write = write;
    }
    if (o.glb) {
      const mesh = readObj(lib, o.mesh);
      const frames = d.outputs.map((p) => {
        const f = scanMesh(p, lib).positions;
        unlinkSync(p);
        return f;
      });
      const glb = lib.writeGlb({
        positions: mesh.positions,
        triangles: mesh.faces.length > 0 ? lib.objTriangles(mesh) : null,
        frames,
        times,
        name: o.mesh.replace(/^.*[\\/]/, '').replace(/\.[^.]*$/, ''),
      });
      const part = `${o.out}.partial`;
      writeFileSync(part, glb);
      renameSync(part, o.out);
    }
    if (o.json) {
      const out = { ...figures, keys: keys.length, frames: times.length, fps: o.fps, interpolation: o.interpolation, times: [times[0], times[times.length - 1]], out: o.out };
      if (o.glb) delete out.outputs;
      process.stdout.write(`${JSON.stringify(out)}\n`);
    }
  } finally {
    cleanup();
    process.off('exit', cleanup);
  }
}
