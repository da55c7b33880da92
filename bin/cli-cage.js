// `somigliana cage`: an automatic cage for a triangle mesh (the library's generateCage), written
// as an OBJ that `somigliana deform --cage` and the editor read.
import { writeFileSync } from 'node:fs';
import { UsageError, number, readObj, whole } from './cli-common.js';

/** The options of `cage` from its arguments (after the command name). */
export function parseCage(argv) {
  const o = { faces: 200, offset: 0, json: false, progress: false };
  const seen = new Set();
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const [flag, inline] = a.includes('=') ? [a.slice(0, a.indexOf('=')), a.slice(a.indexOf('=') + 1)] : [a, undefined];
    if (flag === '--json' || flag === '--progress') {
      o[flag.slice(2)] = true;
      continue;
    }
    if (!['--mesh', '--out', '--faces', '--offset'].includes(flag)) throw new UsageError(`unknown option '${flag}' for cage (see --help)`);
    if (seen.has(flag)) throw new UsageError(`option ${flag} given twice`);
    seen.add(flag);
    const value = inline ?? argv[++i];
    if (value === undefined || (inline === undefined && value.startsWith('--')) || value === '') throw new UsageError(`option ${flag} needs a value`);
    if (flag === '--faces') {
      o.faces = whole('--faces', value, 20);
      if (o.faces > 5000) throw new UsageError(`--faces must be a whole number from 20 to 5000, got '${value}'`);
    } else if (flag === '--offset') o.offset = number('--offset', value, (x) => x >= 0 && x <= 0.25, 'a number from 0 to 0.25 (a fraction of the mesh diagonal)');
    else o[flag.slice(2)] = value;
  }
  if (!o.mesh) throw new UsageError('missing --mesh (the triangle mesh to enclose)');
  if (!o.out) throw new UsageError('missing --out (the cage OBJ to write)');
  return o;
}

/** Generates the cage and writes it; `--json` prints the figures. */
export async function runCage(o, lib) {
  // initSync: the library's async init takes some 30 ms longer in Node for the same instance.
  lib.initSync(await lib.compileWasm());
  const obj = readObj(lib, o.mesh);
  const tris = lib.objTriangles(obj);
  if (tris.length === 0) throw new Error(`${o.mesh}: the mesh has no faces ('f' records) to enclose`);
  const t0 = performance.now();
  let last = -1;
  let cage;
  try {
    cage = await lib.generateCage(obj.positions, tris, {
      faces: o.faces,
      offset: o.offset,
      onProgress: o.progress
        ? (p, stage) => {
            const pct = Math.floor(p * 10) * 10;
            if (pct > last) {
              last = pct;
              process.stderr.write(`cage: ${pct}% (${stage})\n`);
            }
          }
        : undefined,
    });
  } catch (e) {
    throw new Error(`${o.mesh}: ${String(e.message).replace(/^generateCage: /, '')}`);
  }
  const ms = performance.now() - t0;
  const nv = cage.positions.length / 3;
  const nf = cage.faces.length / 3;
  const lines = [`# somigliana cage: ${nf} faces (target ${o.faces}, offset ${o.offset}) around ${o.mesh}`];
  for (let i = 0; i < nv; i++) lines.push(`v ${cage.positions[3 * i]} ${cage.positions[3 * i + 1]} ${cage.positions[3 * i + 2]}`);
  for (let k = 0; k < nf; k++) lines.push(`f ${cage.faces[3 * k] + 1} ${cage.faces[3 * k + 1] + 1} ${cage.faces[3 * k + 2] + 1}`);
  try {
    writeFileSync(o.out, `${lines.join('\n')}\n`);
  } catch (e) {
    throw new Error(`${o.out}: cannot write (${e.code ?? e.message})`);
  }
  if (o.json) process.stdout.write(`${JSON.stringify({ out: o.out, vertices: nv, faces: nf, target: o.faces, offset: o.offset, ms: Math.round(ms) })}\n`);
}
