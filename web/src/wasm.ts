/**
 * Loading the wasm core. Call `await init()` once before anything else.
 * - Browsers and bundlers: the `.wasm` is fetched from next to the bindings (vite and
 *   webpack 5 resolve `new URL(..., import.meta.url)` without plugins), or from `source`.
 * - Node 20: the `.wasm` is read from disk.
 */
import wasmInit, { initSync as wasmInitSync } from '../pkg/somigliana_core.js';
import { SomiglianaError } from './errors.js';

let ready = false;

function isNode(): boolean {
  const p = (globalThis as { process?: { versions?: { node?: string } } }).process;
  return typeof p?.versions?.node === 'string' && typeof (globalThis as { window?: unknown }).window === 'undefined';
}

/** Where the `.wasm` file lies, next to the generated bindings. */
export const wasmUrl: URL = new URL('../pkg/somigliana_core_bg.wasm', import.meta.url);

/** The `.wasm` file's bytes read from disk (Node). */
async function readCore(): Promise<Uint8Array<ArrayBuffer>> {
  const fsName = 'node:fs/promises';
  const fs = (await import(/* @vite-ignore */ /* webpackIgnore: true */ fsName)) as typeof import('node:fs/promises');
  return (await fs.readFile(wasmUrl)) as Uint8Array<ArrayBuffer>;
}

let compiled: Promise<WebAssembly.Module> | null = null;

/**
 * The wasm core compiled once per page (or process) and cached: `init(await compileWasm())` and
 * the worker pool's workers are all instantiated from the same `WebAssembly.Module`, so the bytes
 * are fetched and compiled once. Fetched from `wasmUrl` in browsers, read from disk in Node.
 * Rejects with a `SomiglianaError` of code `wasm-load` when the file cannot be fetched; a failed
 * attempt is not cached.
 */
export function compileWasm(): Promise<WebAssembly.Module> {
  if (!compiled) {
    compiled = (async () => {
      if (isNode()) return WebAssembly.compile(await readCore());
      const res = await fetch(wasmUrl);
      if (!res.ok) throw new SomiglianaError('wasm-load', `could not fetch the wasm core ${wasmUrl.href} (HTTP ${res.status})`);
      return WebAssembly.compile(await res.arrayBuffer());
    })();
    compiled.catch(() => (compiled = null));
  }
  return compiled;
}

/**
 * Loads and instantiates the wasm core (idempotent).
 * @param source optional bytes, `WebAssembly.Module`, `Response` or URL of the `.wasm` file.
 */
export async function init(source?: BufferSource | WebAssembly.Module | URL | string | Response): Promise<void> {
  if (ready) return;
  if (source === undefined && isNode()) source = await readCore();
  await wasmInit(source === undefined ? undefined : { module_or_path: source as never });
  ready = true;
}

/** Synchronous variant for bytes or a compiled module already at hand (e.g. in a worker). */
export function initSync(source: BufferSource | WebAssembly.Module): void {
  if (ready) return;
  wasmInitSync({ module: source });
  ready = true;
}

/** Throws a clear error when the core is used before `init()`. */
export function assertReady(component: string): void {
  if (!ready) throw new SomiglianaError('not-initialized', `${component}: the wasm core is not loaded; call \`await init()\` first`);
}
