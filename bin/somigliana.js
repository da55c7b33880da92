#!/usr/bin/env node
// somigliana: deform a mesh with a cage from the command line.
// Usage: somigliana deform --mesh M.obj --cage C.obj --deformed-cage D.obj --out OUT.obj
//          [--method somigliana|green|mvc] [--nu 0.3] [--blend 0]
//          [--bulging none|solid-angle|swept-volume] [--sigma 0] [--precision f64|f32] [--json]
import { readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';

const USAGE = `usage: somigliana deform --mesh M.obj --cage C.obj --deformed-cage D.obj --out OUT.obj
         [--method somigliana|green|mvc] [--nu 0.3] [--blend 0]
         [--bulging none|solid-angle|swept-volume] [--sigma 0] [--precision f64|f32]
         [--memory-limit BYTES] [--json]
Deforms the mesh's vertices by the move of the cage from C.obj to D.obj and writes OUT.obj
(same vertex order and faces). A 2D cage is an OBJ with z = 0 given as one polygon face or one
closed 'l' polyline; the dimension is detected from z. Defaults: method somigliana, nu 0.3,
blend 0, bulging swept-volume, sigma 0, precision f64.`;

class UsageError extends Error {}

function fail(message, code = 1) {
  process.stderr.write(`somigliana: ${message.split('\n')[0]}\n`);
  process.exit(code);
}

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
let lib;
try {
  lib = await import(join(root, 'dist', 'src', 'index.js'));
} catch (e) {
  fail(`the library is not built (${e.message}); run 'npm run build' first`);
}

const FLAGS = {
  '--mesh': 'mesh',
  '--cage': 'cage',
  '--deformed-cage': 'deformed',
  '--out': 'out',
  '--method': 'method',
  '--nu': 'nu',
  '--blend': 'blend',
  '--bulging': 'bulging',
  '--sigma': 'sigma',
  '--precision': 'precision',
  '--memory-limit': 'memoryLimit',
};

function parseArgs(argv) {
  if (argv.length === 0 || argv[0] === '--help' || argv[0] === '-h') {
    process.stdout.write(`${USAGE}\n`);
    process.exit(0);
  }
  if (argv[0] === '--version') {
    process.stdout.write(`${JSON.parse(readFileSync(join(root, 'package.json'), 'utf8')).version}\n`);
    process.exit(0);
  }
  if (argv[0] !== 'deform') throw new UsageError(`unknown command '${argv[0]}'; expected 'deform' (see --help)`);
  const o = { method: 'somigliana', nu: '0.3', blend: '0', bulging: 'swept-volume', sigma: '0', precision: 'f64', json: false };
  const seen = new Set();
  for (let i = 1; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--json') {
      o.json = true;
      continue;
    }
    const [flag, inline] = a.includes('=') ? [a.slice(0, a.indexOf('=')), a.slice(a.indexOf('=') + 1)] : [a, undefined];
    const key = FLAGS[flag];
    if (!key) throw new UsageError(`unknown option '${flag}' (see --help)`);
    if (seen.has(key)) throw new UsageError(`option ${flag} given twice`);
    seen.add(key);
    const value = inline ?? argv[++i];
    if (value === undefined || (inline === undefined && value.startsWith('--'))) throw new UsageError(`option ${flag} needs a value`);
    o[key] = value;
  }
  for (const [flag, key] of [['--mesh', 'mesh'], ['--cage', 'cage'], ['--deformed-cage', 'deformed'], ['--out', 'out']]) {
    if (!o[key]) throw new UsageError(`missing ${flag}`);
  }
  const num = (flag, v, ok, range) => {
    const x = Number(v);
    if (v.trim() === '' || !Number.isFinite(x) || !ok(x)) throw new UsageError(`${flag} must be ${range}, got '${v}'`);
    return x;
  };
  o.nu = num('--nu', o.nu, (x) => x >= 0 && x < 0.5, 'a number in [0, 0.5)');
  o.blend = num('--blend', o.blend, (x) => x >= 0 && x <= 1, 'a number in [0, 1]');
  o.sigma = num('--sigma', o.sigma, (x) => x >= 0, 'a number ≥ 0');
  if (o.memoryLimit !== undefined) o.memoryLimit = num('--memory-limit', o.memoryLimit, (x) => x > 0, 'a positive number of bytes');
  if (!['somigliana', 'green', 'mvc'].includes(o.method)) throw new UsageError(`--method must be somigliana, green or mvc, got '${o.method}'`);
  if (!['none', 'solid-angle', 'swept-volume'].includes(o.bulging)) {
    throw new UsageError(`--bulging must be none, solid-angle or swept-volume, got '${o.bulging}'`);
  }
  if (!['f32', 'f64'].includes(o.precision)) throw new UsageError(`--precision must be f32 or f64, got '${o.precision}'`);
  return o;
}

function readObj(path) {
  let text;
  try {
    text = readFileSync(path, 'utf8');
  } catch (e) {
    throw new Error(`${path}: cannot read (${e.code ?? e.message})`);
  }
  return lib.parseObj(text, path);
}

/** Cage positions and faces from an OBJ, in the cage's dimension. */
function cageFrom(obj, path) {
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
    const pos = new Float64Array(2 * loop.length);
    loop.forEach((v, i) => {
      pos[2 * i] = p[2 * v];
      pos[2 * i + 1] = p[2 * v + 1];
    });
    return { dim: 2, positions: pos, order: loop };
  }
  if (obj.faces.length === 0) throw new Error(`${path}: a 3D cage needs triangle faces ('f' records); found none`);
  return { dim: 3, positions: obj.positions, faces: lib.objTriangles(obj), order: null };
}

function reorder(pos, order, dim) {
  if (!order) return pos;
  const out = new Float64Array(order.length * dim);
  order.forEach((v, i) => {
    for (let k = 0; k < dim; k++) out[dim * i + k] = pos[dim * v + k];
  });
  return out;
}

async function main() {
  let o;
  try {
    o = parseArgs(process.argv.slice(2));
  } catch (e) {
    if (e instanceof UsageError) fail(e.message, 2);
    throw e;
  }
  await lib.init();
  const mesh = readObj(o.mesh);
  const cageObj = readObj(o.cage);
  const defObj = readObj(o.deformed);
  const c = cageFrom(cageObj, o.cage);
  if (mesh.dim === 3 && c.dim === 2) throw new Error(`${o.mesh}: the mesh is 3D (non-zero z) but the cage ${o.cage} is 2D (all z = 0)`);
  const dim = c.dim;
  if (defObj.positions.length !== cageObj.positions.length) {
    throw new Error(`${o.deformed}: the deformed cage has ${defObj.positions.length / 3} vertices; the rest cage ${o.cage} has ${cageObj.positions.length / 3}`);
  }
  if (dim === 2 && defObj.dim !== 2) throw new Error(`${o.deformed}: a deformed 2D cage must have z = 0 for every vertex`);
  const deformed = reorder(lib.objPositions(defObj, dim), c.order, dim);
  const points = lib.objPositions(mesh, dim);
  let cage;
  try {
    cage = dim === 2 ? lib.Cage.polygon(c.positions) : lib.Cage.mesh(c.positions, c.faces);
  } catch (e) {
    const where = dim === 2 ? '0-based vertex indices in boundary order' : '0-based vertex indices; faces counted after splitting polygons into triangles';
    throw new Error(`${o.cage}: ${String(e.message).replace(/^Cage\.\w+: /, '')} (${where})`);
  }
  for (const w of cage.warnings) process.stderr.write(`somigliana: warning: ${o.cage}: ${w}\n`);
  const t0 = performance.now();
  const deformer = lib.CageDeformer.create(cage, points, {
    method: o.method,
    precision: o.precision,
    memoryLimit: o.memoryLimit ?? 3.5e9,
  });
  const t1 = performance.now();
  const params = { nu: o.nu, blend: o.blend, bulging: o.bulging, sigma: o.sigma };
  const out = deformer.deformF64(deformed, params);
  const t2 = performance.now();
  writeFileSync(o.out, lib.writeObj(mesh, out, dim));
  if (o.json) {
    process.stdout.write(
      `${JSON.stringify({
        method: o.method,
        dim,
        points: points.length / dim,
        cageVertices: cage.vertexCount,
        cageFaces: cage.faceCount,
        precomputeMs: t1 - t0,
        deformMs: t2 - t1,
        storedBytes: deformer.bytes,
        partitionOfUnityError: deformer.partitionOfUnityError(o.nu),
        params,
        out: o.out,
      })}\n`,
    );
  }
  deformer.dispose();
  cage.dispose();
}

main().catch((e) => fail(e.message ?? String(e), 1));
