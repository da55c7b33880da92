// The editor's store of computed coordinates (web/demo/editor/coordcache.ts): a reload reads the
// coordinates from IndexedDB instead of computing them (counted by the page's
// window.__coordCache) and deforms exactly as before; an entry damaged in IndexedDB is refused
// by the library, computed again and replaced, never used.
import { test } from '@playwright/test';
import { assert, baseUrl, watchErrors, waitAutosaved } from './kit.mjs';

test.describe.configure({ mode: 'serial' });

/** @type {import('@playwright/test').BrowserContext} */
let context;
/** @type {import('@playwright/test').Page} */
let page;
const errors = [];
test.beforeAll(async ({ browser }) => {
  context = await browser.newContext({ viewport: { width: 1000, height: 700 }, deviceScaleFactor: 1 });
  page = await context.newPage();
  watchErrors(page, errors, 'editor');
});
test.afterAll(async () => {
  await context?.close();
});

const waitReady = () => page.waitForFunction(() => window.__editor?.ready === true, null, { timeout: 90_000 });
const counters = () => page.evaluate(() => ({ ...window.__coordCache }));
const checksum = () => page.evaluate(() => window.__editor.checksum());
/** Waits until every computed precompute of this page load is in IndexedDB. */
const stored = () => page.waitForFunction(() => window.__coordCache.stored >= window.__coordCache.computed, null, { timeout: 60_000 });
/** Waits until the autosave holds the current state (localStorage has the state link's `#state=`). */
const autosaved = () => waitAutosaved(page);
/** In the page: the stored entries, or (with `flip`) flips one byte in the middle of every stored shard first. */
const entries = (flip = false) =>
  page.evaluate(async (flip) => {
    const request = (r) => new Promise((resolve, reject) => ((r.onsuccess = () => resolve(r.result)), (r.onerror = () => reject(r.error))));
    const db = await request(indexedDB.open('somigliana-coordinates', 1));
    const tx = db.transaction(['meta', 'data'], 'readwrite');
    const keys = await request(tx.objectStore('data').getAllKeys());
    const out = [];
    for (const key of keys) {
      const shards = await request(tx.objectStore('data').get(key));
      if (flip) {
        for (const s of shards) s[s.length >> 1] ^= 0x5a;
        tx.objectStore('data').put(shards, key);
      }
      out.push({ key, shards: shards.length, bytes: shards.reduce((a, s) => a + s.length, 0) });
    }
    await new Promise((resolve) => (tx.oncomplete = resolve));
    db.close();
    return out;
  }, flip);

test('the first load computes and stores the coordinates', async () => {
  await page.goto(baseUrl(), { waitUntil: 'load' });
  await waitReady();
  // A pose, kept by the autosave, so that the reloads below deform the mesh.
  const rest = await checksum();
  await page.evaluate(() => window.__editor.select([0, 1, 2]));
  await page.locator('#view').click({ position: { x: 5, y: 5 } }).catch(() => undefined);
  await page.evaluate(() => window.__editor.select([0, 1, 2]));
  await page.keyboard.press('r'); // the gizmo's scale mode
  await page.evaluate(() => window.__editor.applyToSelection({ scale: 0.8 }));
  await page.evaluate(() => window.__editor.settled());
  assert(Math.abs((await checksum()) - rest) > 1e-4, 'the scaled cage did not deform the mesh');
  await autosaved();
  await stored();
  const c = await counters();
  assert(c.computed >= 1 && c.loaded === 0 && c.refused === 0, `first load: ${JSON.stringify(c)}`);
  const e = await entries();
  assert(e.length === c.computed && e.every((x) => x.shards >= 1 && x.bytes > 1000), `stored entries: ${JSON.stringify(e)}`);
});

test('a reload reads them instead of computing, and deforms exactly as before', async () => {
  const before = await checksum();
  await page.reload({ waitUntil: 'load' });
  await waitReady();
  const c = await counters();
  assert(c.computed === 0 && c.loaded >= 1 && c.refused === 0, `reload: ${JSON.stringify(c)}`);
  const after = await checksum();
  assert(after === before && Number.isFinite(after) && after !== 0, `deformed mesh checksum ${after}, before the reload ${before}`);
});

test('a corrupted entry is refused, computed again and replaced', async () => {
  const before = await checksum();
  const damaged = await entries(true);
  assert(damaged.length >= 1, 'nothing stored to damage');
  await page.reload({ waitUntil: 'load' });
  await waitReady();
  const c = await counters();
  assert(c.refused >= 1 && c.computed >= 1 && c.loaded === 0, `after the damage: ${JSON.stringify(c)}`);
  assert((await checksum()) === before, 'the recomputed coordinates deform as the stored ones did');
  await stored();
  await page.reload({ waitUntil: 'load' });
  await waitReady();
  const again = await counters();
  assert(again.computed === 0 && again.loaded >= 1 && again.refused === 0, `the replaced entry is read: ${JSON.stringify(again)}`);
  assert((await checksum()) === before, 'and deforms as before');
  assert(errors.length === 0, errors.join('\n'));
});
