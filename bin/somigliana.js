#!/usr/bin/env node
// somigliana: deform a mesh with a cage from the command line (see USAGE).
// The commands are in COMMANDS: each parses its own arguments and runs.
import { readFileSync } from 'node:fs';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { dirname, join } from 'node:path';
import { prestart } from './cli-pool.js';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const libUrl = pathToFileURL(join(root, 'dist', 'src', 'index.js')).href;
// deform's worker threads start before the rest is loaded (their own start takes about as long).
const started = prestart(process.argv.slice(2), libUrl);
const [{ UsageError }, { parseDeform, runDeform }, { parseJoin, runJoin }, { parseCage, runCage }, { parseAnimate, runAnimate }] = await Promise.all(
  ['./cli-common.js', './cli-deform.js', './cli-shard.js', './cli-cage.js', './cli-animate.js'].map((m) => import(m)),
);

const USAGE = `usage: somigliana deform --mesh M.obj --cage C.obj --deformed-cage D.obj [D2.obj …] --out OUT
         [--method somigliana|green|mvc] [--nu 0.3] [--blend 0]
         [--bulging none|solid-angle|swept-volume] [--sigma 0] [--rotations vertex|point]
         [--precision f64|f32] [--threads N] [--chunk POINTS] [--memory-limit BYTES]
         [--range START:END] [--quiet | --progress] [--json]
       somigliana join --mesh M.obj --out OUT.obj SHARD.obj [SHARD.obj …]
       somigliana cage --mesh M.obj --out C.obj [--faces 200] [--offset 0] [--progress] [--json]
       somigliana animate --mesh M.obj --cage C.obj --keys keys.json --out anim.glb|FOLDER/
         [--fps 30] [--interpolation linear|smooth|similarity] [the flags of deform but --range]

deform moves the mesh's vertices by the move of the cage from C.obj to each deformed cage and
writes OUT (same vertex order; every other line unchanged). A 2D cage is an OBJ with z = 0 given
as one polygon face or one closed 'l' polyline; the dimension is detected from z. Defaults:
method somigliana, nu 0.3, blend 0, bulging swept-volume, sigma 0, rotations vertex (point: one
rotation per point, which keeps strong bends inside the cage), precision f64.
  Several deformed cages (the flag repeated, or several files after it) share one precompute;
  --out then names a folder (existing, or ending in '/': FOLDER/<pose name>.obj) or a pattern
  with {name} (the pose file's name without extension) or %d / %04d (its 0-based position),
  e.g. out_{name}.obj or frames/frame_%04d.obj; missing folders are made.
  The coordinates are computed in chunks of points (--chunk, default 1024 or fewer for large
  cages) spread over --threads threads (this one and N − 1 workers; default: the number of
  cores); memory stays bounded by a chunk per thread and the output does not depend on either.
  --memory-limit (default 3.5e9) bounds the coordinates held at once; only a limit below one
  point's refuses.
  --range START:END (0-based, END excluded) computes points START…END−1 only and writes a shard
  (a header line, then their 'v' records); join checks that shards come from the same mesh,
  cage, pose and parameters and tile the mesh without gap or overlap, and writes the file one
  run would have written, byte for byte.
  A progress bar goes to stderr when it is a terminal and the run takes over a second;
  --progress always shows it (line by line when stderr is not a terminal), --quiet never.
  --json prints figures to stdout, among them maxRSSBytes (the process's peak memory).
cage writes an automatic cage for any triangle mesh (holes, several parts and soups included):
  closed, outward, free of self-intersections, every mesh vertex strictly inside, with --faces
  (20 … 5000) ± 20 % triangles; --offset (0 … 0.25, a fraction of the mesh's bounding-box
  diagonal) moves it out; use it as --cage for deform.
animate interpolates the cages of keys.json, {"keys": [{"time": 0, "cage": "rest.obj"}, …]} (times
  in seconds, increasing; cage files relative to the JSON, each with the rest cage's vertices in
  its order), at t = k / fps from the first key's time to the last's inclusive, deforms the mesh
  by every frame's cage with one precompute, and writes FOLDER/frame_0000.obj, frame_0001.obj, …
  or one GLB (one morph target per frame, its weights animated by a LINEAR sampler).
  Defaults: fps 30, interpolation linear.
  linear and smooth (a Catmull-Rom cubic) interpolate the vertex positions through the keys;
  similarity takes out each key's best-fit similarity and interpolates its log scale and
  centroid linearly, its rotation by slerp and the rest (in the rest frame) linearly.`;

function fail(message, code = 1) {
  process.stderr.write(`somigliana: ${message.split('\n')[0]}\n`);
  process.exit(code);
}

let lib;
let codes;
try {
  lib = await import(libUrl);
  codes = await import(pathToFileURL(join(root, 'dist', 'src', 'codes.generated.js')).href);
} catch (e) {
  fail(`the library is not built (${e.message}); run 'npm run build' first`);
}

/** Each command: parse(argv after the name) → options; run(options) → done. */
const COMMANDS = {
  deform: { parse: parseDeform, run: (o) => runDeform(o, lib, libUrl, codes, started) },
  join: { parse: parseJoin, run: (o) => runJoin(o, lib) },
  cage: { parse: parseCage, run: (o) => runCage(o, lib) },
  animate: { parse: parseAnimate, run: (o) => runAnimate(o, lib, libUrl, codes) },
};

async function main() {
  const argv = process.argv.slice(2);
  if (argv.length === 0 || argv[0] === '--help' || argv[0] === '-h') {
    process.stdout.write(`${USAGE}\n`);
    return;
  }
  if (argv[0] === '--version') {
    process.stdout.write(`${JSON.parse(readFileSync(join(root, 'package.json'), 'utf8')).version}\n`);
    return;
  }
  const command = Object.hasOwn(COMMANDS, argv[0]) ? COMMANDS[argv[0]] : undefined;
  let o;
  try {
    if (!command) throw new UsageError(`unknown command '${argv[0]}'; expected ${Object.keys(COMMANDS).join(' or ')} (see --help)`);
    o = command.parse(argv.slice(1));
  } catch (e) {
    if (e instanceof UsageError) fail(e.message, 2);
    throw e;
  }
  await command.run(o);
}

main().catch((e) => fail(e.message ?? String(e), 1));
