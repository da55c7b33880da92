// What the page tests share: the vite server's URL, screenshots decoded to pixels (pngjs), the
// colour and difference measures the checks use, and a collector of console and page errors.
import { mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import pngjs from 'pngjs';

export const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
/** Screenshots for inspection (not compared with stored images). */
export const shots = join(root, 'test-results');
mkdirSync(shots, { recursive: true });

/** Screenshots of the drawing alone: the toolbar, status line and error panel are hidden. */
export const CANVAS_ONLY = { style: '.panel { visibility: hidden !important; }' };

/** The demo server's base URL (playwright.config.ts starts vite and sets it). */
export function baseUrl() {
  const url = process.env.SOMIGLIANA_BASE_URL;
  if (!url) throw new Error('SOMIGLIANA_BASE_URL is not set: run the page tests through playwright.config.ts (node_modules/.bin/playwright test)');
  return url;
}

/** Fails the test with `message` unless `cond` holds; the error points at the caller's line. */
export function assert(cond, message) {
  if (cond) return;
  const error = new Error(message);
  Error.captureStackTrace(error, assert);
  throw error;
}

/** @returns {{ width: number, height: number, channels: number, data: Uint8Array }} RGBA pixels of a PNG. */
export function decodePng(buf) {
  const png = pngjs.PNG.sync.read(buf);
  return { width: png.width, height: png.height, channels: 4, data: png.data };
}

/** Distinct RGB colours and the share of the most common one. */
export function colourStats(img) {
  const counts = new Map();
  for (let i = 0; i < img.data.length; i += img.channels) {
    const key = (img.data[i] << 16) | (img.data[i + 1] << 8) | img.data[i + 2];
    counts.set(key, (counts.get(key) ?? 0) + 1);
  }
  const top = Math.max(...counts.values());
  return { distinct: counts.size, dominant: top / (img.width * img.height) };
}

/** Pixels whose colour differs by more than `tolerance` in some channel. */
export function pixelDiff(a, b, tolerance = 8) {
  if (a.width !== b.width || a.height !== b.height) return a.width * a.height;
  let n = 0;
  for (let i = 0; i < a.data.length; i += a.channels) {
    for (let k = 0; k < 3; k++) {
      if (Math.abs(a.data[i + k] - b.data[i + k]) > tolerance) {
        n++;
        break;
      }
    }
  }
  return n;
}

/** Share of the pixels whose colour passes `test(r, g, b)`. */
export function share(img, test) {
  let n = 0;
  for (let i = 0; i < img.data.length; i += img.channels) if (test(img.data[i], img.data[i + 1], img.data[i + 2])) n++;
  return n / (img.width * img.height);
}

/** In the page: resolves after two animation frames (the last change is drawn). */
export const twoFrames = () => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));

/** Collects `page`'s console errors and uncaught exceptions into `errors`, prefixed by `label`. */
export function watchErrors(page, errors, label = '') {
  const prefix = label ? `${label} ` : '';
  page.on('console', (msg) => {
    if (msg.type() === 'error') errors.push(`${prefix}console.error: ${msg.text()} (${msg.location().url})`);
  });
  page.on('pageerror', (err) => errors.push(`${prefix}page error: ${err.message}`));
}

/** Waits until the editor's autosave holds its current state: a localStorage entry equal to the state link's `#state=`. */
export function waitAutosaved(page) {
  return page.waitForFunction(
    () => {
      const state = window.__editor.stateUrl().split('#state=')[1];
      for (let i = 0; i < localStorage.length; i++) if (localStorage.getItem(localStorage.key(i)) === state) return true;
      return false;
    },
    null,
    { timeout: 20_000 },
  );
}
