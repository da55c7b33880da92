// Shared set-up of the property tests (tests/prop-*.test.ts): fast-check with a fixed seed,
// and a bounded call that runs a function in a worker thread so that an input that makes it
// loop forever fails the property (and is shrunk) instead of hanging the test run.
//
// - FC_SEED=<int> replaces the fixed seed (to explore, or to replay a failure); fast-check
//   prints the seed and the counterexample's path on failure, and `seeded` adds the
//   seed to every assertion message.
// - FC_RUNS=<n> replaces every property's run count.
// - PROP_HANG_MS=<ms> replaces the hang bound of a bounded call (20 s).
import fc from 'fast-check';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { Worker } from 'node:worker_threads';
import { build } from 'rolldown';

/** The seed every property starts from unless FC_SEED says otherwise. */
export const SEED = process.env.FC_SEED === undefined ? 0x5011_61a9 : Number.parseInt(process.env.FC_SEED, 10);
if (!Number.isSafeInteger(SEED)) throw new Error(`FC_SEED=${process.env.FC_SEED} is not an integer`);
fc.configureGlobal({ seed: SEED });

/** `runs`, or FC_RUNS when set. */
export function runs(n: number): number {
  return process.env.FC_RUNS === undefined ? n : Number.parseInt(process.env.FC_RUNS, 10);
}

/** Options for `fc.assert` with the run count and the seed in the report. */
export function params<T>(numRuns: number): fc.Parameters<T> {
  return { numRuns: runs(numRuns), seed: SEED };
}

/** What a bounded call gave: its value, or a description of what it threw. */
export type Outcome =
  | { kind: 'value'; value: unknown }
  | { kind: 'threw'; name: string; ctor: string; code: unknown; message: string; chain: string[] };

/**
 * Upper bound of one call's wall time before it counts as a hang. This is a liveness bound,
 * not a performance check: the calls under test take microseconds to milliseconds, and a
 * loaded machine stays far below it.
 */
export const HANG_MS = Number(process.env.PROP_HANG_MS ?? 20_000);

const WORKER_SOURCE = `
import { parentPort, workerData } from 'node:worker_threads';
const mod = await import(workerData.module);
if (workerData.setup) await mod[workerData.setup.fn](...workerData.setup.args);
parentPort.on('message', async ({ id, fn, args }) => {
  try {
    const value = await mod[fn](...args);
    parentPort.postMessage({ id, outcome: { kind: 'value', value } });
  } catch (e) {
    const chain = [];
    for (let p = e === null || e === undefined ? null : Object.getPrototypeOf(e); p && p !== Object.prototype; p = Object.getPrototypeOf(p)) chain.push(p.constructor?.name ?? '?');
    parentPort.postMessage({ id, outcome: { kind: 'threw', name: String(e?.name), ctor: String(e?.constructor?.name), code: e?.code, message: String(e?.message ?? e), chain } });
  }
});
parentPort.postMessage({ ready: true });
`;

/**
 * A module bundled (TypeScript included, `external` left to Node) and loaded in a worker
 * thread; `call(fn, ...args)` runs one of its exports there and resolves with the outcome,
 * or rejects with a hang report after `HANG_MS` (the worker is then replaced).
 */
export class BoundedModule {
  private worker: Worker | null = null;
  private ready: Promise<void> | null = null;
  private next = 0;
  private dir = '';
  private file = '';

  /**
   * @param entry the module (TypeScript or JavaScript) whose exports `call` runs
   * @param external imports left to Node (e.g. packages with their own files)
   * @param setup an export run once in each new worker before the first call
   */
  constructor(
    private readonly entry: string,
    private readonly external: (string | RegExp)[] = [],
    private readonly setup?: { fn: string; args: unknown[] },
  ) {}

  /** Bundles the entry module; call once (in `beforeAll`). */
  async load(): Promise<void> {
    // Inside the project, so that the bundle's external imports resolve from node_modules.
    const cache = join(import.meta.dirname, '..', 'node_modules', '.cache');
    mkdirSync(cache, { recursive: true });
    this.dir = mkdtempSync(join(cache, 'somigliana-prop-'));
    this.file = join(this.dir, 'bundle.mjs');
    await build({ input: this.entry, external: this.external, platform: 'node', logLevel: 'silent', output: { file: this.file, format: 'esm' } });
  }

  private start(): Promise<void> {
    if (!this.ready) {
      const w = new Worker(WORKER_SOURCE, { eval: true, workerData: { module: pathToFileURL(this.file).href, setup: this.setup } });
      this.worker = w;
      this.ready = new Promise((resolve, reject) => {
        const onMessage = (m: { ready?: boolean }) => {
          if (m.ready) {
            w.off('message', onMessage);
            w.off('error', reject);
            resolve();
          }
        };
        w.on('message', onMessage);
        w.once('error', reject);
      });
    }
    return this.ready;
  }

  async call(fn: string, ...args: unknown[]): Promise<Outcome> {
    await this.start();
    const w = this.worker!;
    const id = this.next++;
    return new Promise<Outcome>((resolve, reject) => {
      const timer = setTimeout(() => {
        w.off('message', onMessage);
        void w.terminate();
        this.worker = null;
        this.ready = null;
        reject(new Error(`${fn} did not return within ${HANG_MS} ms (a hang) for input ${preview(args)}`));
      }, HANG_MS);
      const onMessage = (m: { id?: number; outcome?: Outcome }) => {
        if (m.id !== id) return;
        clearTimeout(timer);
        w.off('message', onMessage);
        resolve(m.outcome!);
      };
      w.on('message', onMessage);
      w.postMessage({ id, fn, args });
    });
  }

  async close(): Promise<void> {
    await this.worker?.terminate();
    this.worker = null;
    this.ready = null;
    if (this.dir) rmSync(this.dir, { recursive: true, force: true });
  }
}

function preview(args: unknown[]): string {
  const s = JSON.stringify(args, (_k, v) => (ArrayBuffer.isView(v) ? Array.from(v as Uint8Array).slice(0, 64) : v));
  return s === undefined ? String(args) : s.length > 300 ? `${s.slice(0, 300)}…` : s;
}

/** A failure message that carries the seed, for `expect(…, message)`. */
export function seeded(message: string): string {
  return `${message} (FC_SEED=${SEED} reproduces it)`;
}
