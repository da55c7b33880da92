/**
 * `somigliana/inline`: the main entry with the wasm core embedded (base64) and instantiated
 * synchronously on import, for bundlers and runtimes that cannot load `.wasm` files. Nothing is
 * fetched or read from disk; `init()` may still be awaited and returns at once. Costs about a
 * third more bytes than the `.wasm` file and compiles on the main thread.
 *
 * ```ts
 * import { Cage, SomiglianaDeformer2D } from 'somigliana/inline';
 * using cage = Cage.polygon([0, 0, 1, 0, 1, 1, 0, 1]);
 * ```
 * @module somigliana/inline
 */
import { wasmBase64 } from '../pkg/somigliana_core_inline.js';
import { initSync } from './wasm.js';

function decodeBase64(text: string): Uint8Array {
  const fromBase64 = (Uint8Array as unknown as { fromBase64?: (s: string) => Uint8Array }).fromBase64;
  if (typeof fromBase64 === 'function') return fromBase64(text);
  const bin = atob(text);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

initSync(decodeBase64(wasmBase64));

export * from './index.js';
