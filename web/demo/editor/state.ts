// The editor's shareable state (model, method, parameters, cage pose, camera), its encoding in
// the URL (`#state=…`, base64url JSON), its autosave in localStorage, and the last imported
// model kept in IndexedDB.
import type { Bulging, Method, Rotations } from '../../src/index.ts';
import type { CageSource, UpAxis } from './models.ts';
import { decodeAnim } from './poselib.ts';
import type { AnimState } from './poselib.ts';
import { base64url, loadText, saveText, stateFromUrl, unbase64url, urlWithState } from '../common/urlstate.ts';

export interface EditorParams {
  nu: number;
  blend: number;
  bulging: Bulging;
  sigma: number;
  /** docs/math.md#point-rotations; absent: the paper's vertex rotations. */
  rotations?: Rotations;
}

export interface EditorState {
  /** A built-in model name, or `custom:<file>` for an imported one (not restorable from a link). */
  model: string;
  method: Method;
  /** The second deformer of the side-by-side view, or null when off. */
  compare: Method | null;
  params: EditorParams;
  /** Moved cage vertices: [index, x, y, z] (absolute positions), the others at rest. */
  cage: [number, number, number, number][];
  /** Camera position and target. */
  camera: [number, number, number, number, number, number] | null;
  /** The pose library and timeline keys (poselib.ts), or none. */
  anim?: AnimState | null;
}

/**
 * A saved state the editor cannot read (a truncated or edited link, or another version): typed,
 * so that the page shows it in its error panel, not the console, and opens the default instead.
 */
export class StateError extends Error {
  readonly code: 'bad-state' | 'state-version';
  constructor(code: StateError['code'], message: string) {
    super(message);
    this.name = 'StateError';
    this.code = code;
  }
}

const VERSION = 1;
const STORAGE_KEY = 'somigliana.editor.state';
const METHODS: readonly Method[] = ['somigliana', 'green', 'mvc'];
const BULGING: readonly Bulging[] = ['none', 'solid-angle', 'swept-volume'];

/** The moved vertices of `cage` relative to `rest` (exact: a link reproduces the same pixels). */
export function cageDelta(rest: ArrayLike<number>, cage: ArrayLike<number>): [number, number, number, number][] {
  const out: [number, number, number, number][] = [];
  for (let i = 0; i < rest.length / 3; i++) {
    const moved = [0, 1, 2].some((k) => cage[3 * i + k] !== rest[3 * i + k]);
    if (moved) out.push([i, cage[3 * i], cage[3 * i + 1], cage[3 * i + 2]]);
  }
  return out;
}

/** Applies a delta to a copy of `rest`; ignores indices out of range. */
export function applyDelta(rest: Float64Array, delta: EditorState['cage']): Float64Array {
  const out = Float64Array.from(rest);
  for (const [i, x, y, z] of delta) {
    if (Number.isInteger(i) && i >= 0 && 3 * i + 2 < out.length) out.set([x, y, z], 3 * i);
  }
  return out;
}

export function encodeState(s: EditorState): string {
  return base64url(JSON.stringify({ v: VERSION, ...s }));
}

/**
 * Decodes and validates a state; throws a StateError on garbage. `source` names where the text
 * came from in the message ('the link', or the autosave of the last visit).
 */
export function decodeState(text: string, fallback: EditorState, source = 'the link'): EditorState {
  let raw: unknown;
  try {
    raw = JSON.parse(unbase64url(text));
  } catch {
    throw new StateError('bad-state', `editor: the state in ${source} is not readable (truncated or edited?); the editor opens the sample bar instead`);
  }
  const o = (raw ?? {}) as Partial<EditorState> & { v?: number };
  if (o.v !== VERSION) throw new StateError('state-version', `editor: the state in ${source} has version ${String(o.v)}, this editor reads version ${VERSION}; the editor opens the sample bar instead`);
  const num = (x: unknown, d: number): number => (typeof x === 'number' && Number.isFinite(x) ? x : d);
  const p = (o.params ?? {}) as Partial<EditorParams>;
  return {
    model: typeof o.model === 'string' ? o.model : fallback.model,
    method: METHODS.includes(o.method as Method) ? (o.method as Method) : fallback.method,
    compare: METHODS.includes(o.compare as Method) ? (o.compare as Method) : null,
    params: {
      nu: Math.min(0.49, Math.max(0, num(p.nu, fallback.params.nu))),
      blend: Math.min(1, Math.max(0, num(p.blend, fallback.params.blend))),
      bulging: BULGING.includes(p.bulging as Bulging) ? (p.bulging as Bulging) : fallback.params.bulging,
      sigma: Math.max(0, num(p.sigma, fallback.params.sigma)),
      rotations: p.rotations === 'point' ? 'point' : 'vertex',
    },
    cage: Array.isArray(o.cage) ? o.cage.filter((e) => Array.isArray(e) && e.length === 4 && e.every((x) => typeof x === 'number' && Number.isFinite(x))) : [],
    camera: Array.isArray(o.camera) && o.camera.length === 6 && o.camera.every((x) => Number.isFinite(x)) ? (o.camera as EditorState['camera']) : null,
    anim: decodeAnim(o.anim),
  };
}

export { stateFromUrl };

export function urlFor(s: EditorState): string {
  return urlWithState(encodeState(s));
}

export function saveLocal(s: EditorState): void {
  saveText(STORAGE_KEY, encodeState(s));
}

export function loadLocal(): string | null {
  return loadText(STORAGE_KEY);
}

/** An imported model as stored for the next visit (IndexedDB: it may be megabytes). */
export interface StoredModel {
  id: string;
  title: string;
  meshPositions: Float64Array;
  meshFaces: Uint32Array;
  /** The OBJ source of the mesh when it was an OBJ file (for a faithful export). */
  meshObj?: string;
  cagePositions: Float64Array;
  cageFaces: Uint32Array;
  /** The file's up axis (the positions above are already turned y-up). */
  up?: UpAxis;
  /** How messages name the cage, and the OBJ face record of each triangle. */
  cageName?: string;
  cageFaceRecord?: Uint32Array;
  cageSource?: CageSource;
}

const DB = 'somigliana-editor';
const STORE = 'models';

function openDb(): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    const req = indexedDB.open(DB, 1);
    req.onupgradeneeded = () => req.result.createObjectStore(STORE);
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error);
  });
}

/** Keeps the last imported model (one slot) so that a reload restores it. Failures are ignored. */
export async function storeModel(m: StoredModel): Promise<void> {
  try {
    const db = await openDb();
    await new Promise<void>((resolve, reject) => {
      const tx = db.transaction(STORE, 'readwrite');
      tx.objectStore(STORE).put(m, 'last');
      tx.oncomplete = () => resolve();
      tx.onerror = () => reject(tx.error);
    });
    db.close();
  } catch {
    // private browsing or quota: the model is simply not kept
  }
}

/** The stored imported model with this id, or null. */
export async function loadStoredModel(id: string): Promise<StoredModel | null> {
  try {
    const db = await openDb();
    const m = await new Promise<StoredModel | undefined>((resolve, reject) => {
      const req = db.transaction(STORE, 'readonly').objectStore(STORE).get('last');
      req.onsuccess = () => resolve(req.result as StoredModel | undefined);
      req.onerror = () => reject(req.error);
    });
    db.close();
    return m && m.id === id ? m : null;
  } catch {
    return null;
  }
}
