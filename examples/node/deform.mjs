#!/usr/bin/env node
// Deforms a mesh by the move of its cage and writes the result as OBJ, with the library alone.
//
//   node deform.mjs [MESH CAGE DEFORMED_CAGE OUT]
//
// Defaults: the repository's bar model and its bend pose (public/models), written to bar-bend.obj.
// Storage is f64 and the result is read in f64, as the CLI does, so that the output equals
// `somigliana deform --mesh MESH --cage CAGE --deformed-cage DEFORMED_CAGE --out OUT`.
import { readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { init, parseObj, writeObj, objTriangles, Cage, SomiglianaDeformer3D } from 'somigliana';

const models = fileURLToPath(new URL('../../public/models/', import.meta.url));
const [mesh = `${models}bar.obj`, cage = `${models}bar.cage.obj`, deformed = `${models}bar.pose-bend.obj`, out = 'bar-bend.obj'] =
  process.argv.slice(2);
const read = (path) => parseObj(readFileSync(path, 'utf8'), path);

await init(); // reads the .wasm next to the package's bindings
const meshObj = read(mesh);
const cageObj = read(cage);
// Cage.mesh wants triangles: objTriangles fans the cage's polygons.
const restCage = Cage.mesh(cageObj.positions, objTriangles(cageObj));
const deformer = SomiglianaDeformer3D.create(restCage, meshObj.positions, { precision: 'f64' });
try {
  const moved = deformer.deformF64(read(deformed).positions, { nu: 0.3, blend: 0, bulging: 'swept-volume', sigma: 0 });
  writeFileSync(out, writeObj(meshObj, moved, 3));
  console.log(`${out}: ${deformer.count} vertices deformed (${(deformer.bytes / 1e6).toFixed(1)} MB of coordinates)`);
} finally {
  deformer.free(); // wasm memory is not garbage-collected: free it (or `using`, where supported)
  restCage.free();
}
