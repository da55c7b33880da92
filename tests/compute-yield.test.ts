// CageDeformer.compute yields between chunks without a timer: browsers clamp nested
// setTimeout(0) to 4 ms, which between chunks of a few milliseconds left a worker idle for as
// long as it computed. Node yields with setImmediate, a page or worker (no setImmediate) with a
// message to itself; neither calls setTimeout, and the result is the synchronous one, bit for bit.
import { afterEach, beforeAll, describe, expect, it, vi } from 'vitest';
import { Cage, CageDeformer, init } from '../web/src/index.ts';
import { CUBE, CUBE_FACES } from './helpers.ts';

beforeAll(async () => {
  await init();
});
afterEach(() => {
  vi.restoreAllMocks();
  vi.unstubAllGlobals();
});

const points = Array.from({ length: 3 * 50 }, (_, i) => 0.2 + 1.6 * (((i * 37) % 101) / 101));

async function run(): Promise<{ same: boolean; progress: number }> {
  using cage = Cage.mesh(CUBE, CUBE_FACES);
  let progress = 0;
  using d = await CageDeformer.compute(cage, points, { chunk: 8, onProgress: () => progress++ });
  using ref = CageDeformer.create(cage, points);
  const a = new Uint8Array(d.deformF64(CUBE.map((x) => x * 1.1)).buffer);
  const b = new Uint8Array(ref.deformF64(CUBE.map((x) => x * 1.1)).buffer);
  return { same: a.every((x, i) => x === b[i]), progress };
}

describe('CageDeformer.compute yields without timers', () => {
  it('in Node, with setImmediate', async () => {
    const timeout = vi.spyOn(globalThis, 'setTimeout');
    const immediate = vi.spyOn(globalThis, 'setImmediate');
    const r = await run();
    expect(r).toEqual({ same: true, progress: 7 });
    expect(timeout).not.toHaveBeenCalled();
    expect(immediate).toHaveBeenCalledTimes(6);
  });

  it('where there is no setImmediate (pages, workers), with a MessageChannel', async () => {
    vi.stubGlobal('setImmediate', undefined);
    const timeout = vi.spyOn(globalThis, 'setTimeout');
    const post = vi.spyOn(MessagePort.prototype, 'postMessage');
    const r = await run();
    expect(r).toEqual({ same: true, progress: 7 });
    expect(timeout).not.toHaveBeenCalled();
    expect(post).toHaveBeenCalledTimes(6);
  });
});
