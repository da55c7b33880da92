// A worker thread of `somigliana deform --threads N`: its own wasm instance (from the module
// the main thread compiled), computing the chunks it is sent (cli-engine.js). Messages:
// in { id, points } → out { id, blocks, pou, precomputeMs, deformMs, formatMs } or { id, error: { code, message } }.
import { parentPort, workerData } from 'node:worker_threads';
import { chunkEngine } from './cli-engine.js';

const lib = await import(workerData.lib);
lib.initSync(workerData.module);
const engine = chunkEngine(lib, workerData.spec);
parentPort.on('message', ({ id, points }) => {
  try {
    parentPort.postMessage({ id, ...engine.run(points) });
  } catch (e) {
    parentPort.postMessage({ id, error: { code: e?.code, message: String(e?.message ?? e) } });
  }
});
