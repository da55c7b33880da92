// The content's picture: the page's default one, or the user's own, read from a file (at most
// 1024 px on a side). A picture cannot go into a link, so the undo history's states name it by
// id and the pictures they name are kept here; the picture in use is also kept in IndexedDB
// (up to MAX_STORED bytes as PNG) so that a reload shows it again.
import { defaultPicture } from './artwork.ts';
import type { Texture } from './scene.ts';
import { TeachError } from './state.ts';

export type Picture = Texture & { canvas: HTMLCanvasElement };

export const DEFAULT_PICTURE = 'default';
/** Longest side of a user's picture, pixels (a larger one is scaled down). */
const MAX_SIDE = 1024;
/** The largest picture (PNG bytes) kept for the next visit; a larger one lasts until the tab closes. */
export const MAX_STORED = 8 * 1024 * 1024;

const DB = 'somigliana-teach';
const STORE = 'pictures';

function fromCanvas(c: HTMLCanvasElement, id: string): Picture {
  return { image: c, canvas: c, id, width: c.width, height: c.height };
}

async function toCanvas(source: Blob, maxSide = Infinity): Promise<HTMLCanvasElement> {
  const bitmap = await createImageBitmap(source);
  const k = Math.min(1, maxSide / Math.max(bitmap.width, bitmap.height));
  const c = document.createElement('canvas');
  c.width = Math.max(1, Math.round(bitmap.width * k));
  c.height = Math.max(1, Math.round(bitmap.height * k));
  c.getContext('2d')!.drawImage(bitmap, 0, 0, c.width, c.height);
  bitmap.close();
  return c;
}

let serial = 0;

/** The user's picture from `file`; a file the browser cannot read as an image is a TeachError. */
export async function readPicture(file: File): Promise<Picture> {
  let canvas: HTMLCanvasElement;
  try {
    canvas = await toCanvas(file, MAX_SIDE);
  } catch {
    const type = file.type ? ` (${file.type})` : '';
    throw new TeachError(
      'not-an-image',
      `teach: “${file.name}”${type} is not a picture this browser can read; choose a PNG, JPEG, GIF, WebP or BMP file. The current picture stays.`,
    );
  }
  return fromCanvas(canvas, `user${Date.now()}-${++serial}`);
}

function openDb(): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    const req = indexedDB.open(DB, 1);
    req.onupgradeneeded = () => req.result.createObjectStore(STORE);
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error ?? new Error('IndexedDB open failed'));
  });
}

/** The pictures the undo history names, by id, and the one kept for the next visit. */
export class Pictures {
  private readonly byId = new Map<string, Picture>();
  /** The id of the picture kept in IndexedDB (null: none, or not yet written). */
  stored: string | null = null;
  /** The picture the slot should hold; writes run one after another, the last one wins. */
  private wanted: string | null = null;
  private writes: Promise<void> = Promise.resolve();

  constructor() {
    this.add(fromCanvas(defaultPicture(), DEFAULT_PICTURE));
  }

  add(p: Picture): void {
    this.byId.set(p.id, p);
  }

  /** The picture named `id`, or the default one when it is not (or no longer) known. */
  get(id: string | undefined): Picture {
    return this.byId.get(id ?? DEFAULT_PICTURE) ?? this.byId.get(DEFAULT_PICTURE)!;
  }

  /** Forgets the pictures no state names any more (the default one stays). */
  keepOnly(ids: Iterable<string>): void {
    const keep = new Set(ids);
    for (const id of this.byId.keys()) if (id !== DEFAULT_PICTURE && !keep.has(id)) this.byId.delete(id);
  }

  /** Keeps `p` for the next visit (one slot); the default picture needs no slot. Failures are quiet. */
  persist(p: Picture): void {
    if (p.id === DEFAULT_PICTURE || p.id === this.wanted) return;
    this.wanted = p.id;
    this.writes = this.writes.then(() => this.write(p));
  }

  private async write(p: Picture): Promise<void> {
    if (this.wanted !== p.id) return; // a later picture replaces it anyway
    try {
      const blob = await new Promise<Blob | null>((resolve) => p.canvas.toBlob(resolve, 'image/png'));
      if (!blob || blob.size > MAX_STORED || this.wanted !== p.id) return;
      const db = await openDb();
      await new Promise<void>((resolve, reject) => {
        const tx = db.transaction(STORE, 'readwrite');
        tx.objectStore(STORE).put({ id: p.id, blob }, 'last');
        tx.oncomplete = () => resolve();
        tx.onerror = () => reject(tx.error ?? new Error('IndexedDB write failed'));
      });
      db.close();
      this.stored = p.id;
    } catch {
      // private browsing or quota: the picture lasts until the tab closes
    }
  }

  /** Reads the picture `id` kept by the last visit, when it is the one kept; true when found. */
  async restore(id: string): Promise<boolean> {
    if (this.byId.has(id)) return true;
    try {
      const db = await openDb();
      const rec = await new Promise<{ id: string; blob: Blob } | undefined>((resolve, reject) => {
        const req = db.transaction(STORE, 'readonly').objectStore(STORE).get('last');
        req.onsuccess = () => resolve(req.result as { id: string; blob: Blob } | undefined);
        req.onerror = () => reject(req.error ?? new Error('IndexedDB read failed'));
      });
      db.close();
      if (!rec || rec.id !== id) return false;
      this.add(fromCanvas(await toCanvas(rec.blob), id));
      this.stored = this.wanted = id;
      return true;
    } catch {
      return false;
    }
  }
}
