// A worker thread of `somigliana deform --threads N`: its own wasm instance (from the module
// the main thread compiled), computing the chunks it is sent (cli-engine.js). Messages:
// in { id, points, memoryLimit } → out { id, blocks, pou, precomputeMs, deformMs, formatMs }
// (blocks: the `v` lines of each pose as bytes, handed over) or { id, error: { code, message } }.
import { parentPort, workerData } from 'node:worker_threads';
import { chunkEngine } from './cli-engine.js';

const lib = await import(workerData.lib);
lib.initSync(workerData.module);
const engine = chunkEngine(lib, workerData.spec);
parentPort.on('message', ({ id, points, memoryLimit }) => {
  try {
    const r = engine.run(points, memoryLimit);
    parentPort.postMessage({ id, ...r }, r.blocks.map((b) => b.buffer));
  } catch (e) {
    parentPort.postMessage({ id, error: { code: e?.code, message: String(e?.message ?? e) } });
  }
});
