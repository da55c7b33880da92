/** Typed errors of the library. Every message names the element or parameter at fault. */

import { CAGE_CODES } from './codes.generated.js';

/** Any failure reported by the engine; `code` is stable and machine-readable. */
export class SomiglianaError extends Error {
  /** e.g. `points-outside`, `invalid-parameter`, `memory-limit`, `cancelled`, `bad-argument`. */
  readonly code: string;
  constructor(code: string, message: string) {
    super(message);
    this.name = 'SomiglianaError';
    this.code = code;
  }
}

/** The cage is invalid; `code` says how (`self-intersection`, `zero-length-edge`, `open-edges`, …). */
export class CageError extends SomiglianaError {
  constructor(code: string, message: string) {
    super(code, message);
    this.name = 'CageError';
  }
}

const CAGE_CODE_SET: ReadonlySet<string> = new Set(CAGE_CODES);

/** Turns an error thrown by the wasm core (`"[code] message"`) into a typed error, prefixed by `component`. */
export function translate(e: unknown, component: string): Error {
  const msg = e instanceof Error ? e.message : String(e);
  const m = /^\[([a-z-]+)\] ([\s\S]*)$/.exec(msg);
  if (!m) return e instanceof Error ? e : new Error(`${component}: ${msg}`);
  const [, code, text] = m;
  return CAGE_CODE_SET.has(code) ? new CageError(code, `${component}: ${text}`) : new SomiglianaError(code, `${component}: ${text}`);
}

/** Runs `f`, translating wasm errors. */
export function guard<T>(component: string, f: () => T): T {
  try {
    return f();
  } catch (e) {
    throw translate(e, component);
  }
}
