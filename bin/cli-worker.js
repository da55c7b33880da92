// A worker thread of `somigliana deform --threads N`: its own wasm instance (from the module
// the main thread compiled), computing the chunks it is sent (cli-engine.js). Messages:
// in { setup: { module, spec, results } } once, then { id, points, memoryLimit }; out, on the
// port `results`: { id, blocks, pou, precomputeMs, deformMs, formatMs, startedAt, endedAt }
// (blocks: the `v` lines of each pose as bytes, handed over) or { id, error: { code, message } }.
import { parentPort, workerData } from 'node:worker_threads';
import { chunkEngine } from './cli-engine.js';

const lib = await import(workerData.lib);
let engine = null;
let results = null;
parentPort.on('message', ({ setup, id, points, memoryLimit }) => {
  if (setup) {
    lib.initSync(setup.module);
    engine = chunkEngine(lib, setup.spec);
    results = setup.results;
    return;
  }
  try {
    const r = engine.run(points, memoryLimit);
    results.postMessage({ id, ...r }, r.blocks.map((b) => b.buffer));
  } catch (e) {
    results.postMessage({ id, error: { code: e?.code, message: String(e?.message ?? e) } });
  }
});
