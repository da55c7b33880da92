// The library, as the generator uses it: its compiled entry (dist/, made by
// `node scripts/build.mjs`), loaded once. Its cage validation (`Cage.mesh`) and inside test
// (`Cage.inside`) are the authority the sample models are checked against.
import { existsSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { fail } from './util.mjs';

const entry = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..', 'dist', 'src', 'index.js');
if (!existsSync(entry)) {
  console.error(`make-models: ${path.relative(process.cwd(), entry)} is missing; run \`node scripts/build.mjs\` first`);
  process.exit(1);
}

/** The library's public entry. */
export const lib = await import(pathToFileURL(entry).href);
await lib.init();

/**
 * The closed triangle surface `pos`/`tri` validated by `Cage.mesh` (closed, edge-manifold,
 * consistently oriented, no duplicate or unused vertex, no degenerate or intersecting faces,
 * non-zero volume); fails unless it is valid and already oriented outward. `use` gets the cage,
 * which is freed afterwards.
 */
export function withCage(label, pos, tri, use) {
  let cage;
  try {
    cage = lib.Cage.mesh(pos, tri);
  } catch (e) {
    if (e instanceof lib.CageError) fail(`${label}: ${e.message} [${e.code}]`);
    throw e;
  }
  try {
    if (cage.reoriented) fail(`${label}: the faces point inward (they must be counter-clockwise seen from outside)`);
    return use(cage);
  } finally {
    cage.dispose();
  }
}

/** For each point (flat xyz): 1 when strictly inside the cage `pos`/`tri`, else 0 (`Cage.inside`). */
export function insideCage(label, pos, tri, points) {
  return withCage(label, pos, tri, (cage) => cage.inside(points));
}
