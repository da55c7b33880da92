// The editor's store of computed coordinates in IndexedDB, so that reloading a page (or going
// back to a model) reads them instead of computing them again.
//
// An entry is keyed by a SHA-256 of what the coordinates depend on: the mesh positions, the rest
// cage (positions and faces), the method, the storage precision and the byte format and library
// version (`CageDeformer.bytesFormat()`). It holds the pool's `toBytes()`, one buffer per shard.
// Entries are kept within a byte budget (1 GB by default): when a new one would exceed it, the
// least recently used are dropped first. A stored entry that the library refuses (corrupted,
// truncated, another version or cage: `CageDeformer.fromBytes` checks a checksum and the cage's
// hash) is deleted and the coordinates are computed again; it is never used.
//
// Without IndexedDB or `crypto.subtle` (e.g. a page served over plain http from another host)
// nothing is stored and every precompute runs.
import { CageDeformer, SomiglianaError } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import { DeformerPool } from '../../src/pool.ts';
import type { PoolOptions } from '../../src/pool.ts';

/** What the store did since the page loaded (the browser tests read it as `window.__coordCache`). */
export const cacheCounters = { computed: 0, loaded: 0, stored: 0, refused: 0, dropped: 0 };

declare global {
  interface Window {
    __coordCache?: typeof cacheCounters;
  }
}
if (typeof window !== 'undefined') window.__coordCache = cacheCounters;

/** One entry's bookkeeping (the bytes themselves are in a second object store). */
export interface EntryMeta {
  key: string;
  bytes: number;
  /** `Date.now()` of the last write or read. */
  used: number;
}

/**
 * The keys to drop so that `incoming` more bytes fit in `budget`: least recently used first.
 * `null` when the new entry alone exceeds the budget (it is then not stored).
 */
export function evictions(entries: readonly EntryMeta[], incoming: number, budget: number): string[] | null {
  if (incoming > budget) return null;
  let total = entries.reduce((a, e) => a + e.bytes, 0) + incoming;
  const drop: string[] = [];
  for (const e of [...entries].sort((a, b) => a.used - b.used)) {
    if (total <= budget) break;
    drop.push(e.key);
    total -= e.bytes;
  }
  return drop;
}

const DB = 'somigliana-coordinates';
const META = 'meta';
const DATA = 'data';

function request<T>(r: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(r.error ?? new Error('IndexedDB request failed'));
  });
}

function done(tx: IDBTransaction): Promise<void> {
  return new Promise((resolve, reject) => {
    tx.oncomplete = () => resolve();
    tx.onerror = () => reject(tx.error ?? new Error('IndexedDB transaction failed'));
    tx.onabort = () => reject(tx.error ?? new Error('IndexedDB transaction aborted'));
  });
}

/** Hex SHA-256 of the inputs of a precompute; null where `crypto.subtle` is missing. */
export async function coordinateKey(mesh: ArrayLike<number>, cagePositions: ArrayLike<number>, cageFaces: ArrayLike<number>, method: Method, precision: 'f32' | 'f64'): Promise<string | null> {
  if (typeof crypto === 'undefined' || !crypto.subtle) return null;
  const head = new TextEncoder().encode(`${CageDeformer.bytesFormat()}|${method}|${precision}|${mesh.length}|${cagePositions.length}|${cageFaces.length}|`);
  const parts = [head, new Uint8Array(Float64Array.from(mesh).buffer), new Uint8Array(Float64Array.from(cagePositions).buffer), new Uint8Array(Uint32Array.from(cageFaces).buffer)];
  const all = new Uint8Array(parts.reduce((a, p) => a + p.length, 0));
  let at = 0;
  for (const p of parts) {
    all.set(p, at);
    at += p.length;
  }
  const digest = new Uint8Array(await crypto.subtle.digest('SHA-256', all));
  return Array.from(digest, (b) => b.toString(16).padStart(2, '0')).join('');
}

/** The IndexedDB store of coordinates. */
export class CoordCache {
  private db: Promise<IDBDatabase | null> | null = null;

  constructor(readonly budget = 1e9) {}

  private open(): Promise<IDBDatabase | null> {
    if (!this.db) {
      this.db = new Promise((resolve) => {
        if (typeof indexedDB === 'undefined') return resolve(null);
        const r = indexedDB.open(DB, 1);
        r.onupgradeneeded = () => {
          r.result.createObjectStore(META, { keyPath: 'key' });
          r.result.createObjectStore(DATA);
        };
        r.onsuccess = () => resolve(r.result);
        r.onerror = () => resolve(null);
        r.onblocked = () => resolve(null);
      });
    }
    return this.db;
  }

  /** The stored shards of `key` (and marks them used), or null. */
  async get(key: string): Promise<Uint8Array[] | null> {
    const db = await this.open();
    if (!db) return null;
    const tx = db.transaction([META, DATA], 'readwrite');
    const meta = (await request(tx.objectStore(META).get(key))) as EntryMeta | undefined;
    const data = (await request(tx.objectStore(DATA).get(key))) as unknown;
    if (meta) tx.objectStore(META).put({ ...meta, used: Date.now() } satisfies EntryMeta);
    await done(tx);
    if (!meta || !Array.isArray(data) || !data.every((d) => d instanceof Uint8Array)) return null;
    return data as Uint8Array[];
  }

  /** Stores `parts` under `key`, dropping the least recently used entries beyond the budget. */
  async put(key: string, parts: Uint8Array[]): Promise<boolean> {
    const db = await this.open();
    if (!db) return false;
    const bytes = parts.reduce((a, p) => a + p.byteLength, 0);
    const tx = db.transaction([META, DATA], 'readwrite');
    const all = ((await request(tx.objectStore(META).getAll())) as EntryMeta[]).filter((e) => e.key !== key);
    const drop = evictions(all, bytes, this.budget);
    if (drop === null) {
      tx.abort();
      return false;
    }
    for (const k of drop) {
      tx.objectStore(META).delete(k);
      tx.objectStore(DATA).delete(k);
    }
    tx.objectStore(DATA).put(parts, key);
    tx.objectStore(META).put({ key, bytes, used: Date.now() } satisfies EntryMeta);
    await done(tx);
    cacheCounters.dropped += drop.length;
    return true;
  }

  /** Deletes the entry of `key`. */
  async delete(key: string): Promise<void> {
    const db = await this.open();
    if (!db) return;
    const tx = db.transaction([META, DATA], 'readwrite');
    tx.objectStore(META).delete(key);
    tx.objectStore(DATA).delete(key);
    await done(tx);
  }

  /** Every entry's bookkeeping (oldest use first). */
  async entries(): Promise<EntryMeta[]> {
    const db = await this.open();
    if (!db) return [];
    const tx = db.transaction(META, 'readonly');
    const all = (await request(tx.objectStore(META).getAll())) as EntryMeta[];
    return all.sort((a, b) => a.used - b.used);
  }
}

/** The codes with which the library refuses stored bytes. */
const REFUSED = new Set(['bad-bytes', 'version-mismatch', 'cage-mismatch']);

/**
 * `DeformerPool.create` through the store: the stored coordinates when there are valid ones,
 * else computed (and then stored, in the background). Cancellation and every other error
 * propagate as from `DeformerPool.create`.
 */
export async function cachedPool(
  cache: CoordCache,
  cage: { positions: ArrayLike<number>; faces: ArrayLike<number> },
  points: ArrayLike<number>,
  options: PoolOptions & { method: Method },
): Promise<DeformerPool> {
  const precision = options.precision ?? 'f32';
  // Each step as a performance measure (`coordinates: key` etc.), so that a profile or the
  // browser benchmark can attribute the precompute's wall time.
  const t0 = performance.now();
  const key = await coordinateKey(points, cage.positions, cage.faces, options.method, precision).catch(() => null);
  const t1 = performance.now();
  performance.measure('coordinates: key', { start: t0, end: t1 });
  const stored = key ? await cache.get(key).catch(() => null) : null;
  performance.measure('coordinates: lookup', { start: t1 });
  if (key && stored) {
    try {
      const pool = await DeformerPool.create(cage, points, { ...options, stored });
      cacheCounters.loaded++;
      return pool;
    } catch (e) {
      if (!(e instanceof SomiglianaError && REFUSED.has(e.code))) throw e;
      // A stale or damaged entry: never used, computed again below.
      cacheCounters.refused++;
      await cache.delete(key).catch(() => undefined);
    }
  }
  const t2 = performance.now();
  const pool = await DeformerPool.create(cage, points, options);
  performance.measure('coordinates: compute', { start: t2 });
  cacheCounters.computed++;
  if (key) {
    pool
      .toBytes()
      .then((parts) => cache.put(key, parts))
      .then((ok) => {
        if (ok) cacheCounters.stored++;
      })
      .catch(() => undefined);
  }
  return pool;
}
