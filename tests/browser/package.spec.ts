// The npm package's examples in a browser: the packed tarball installed into a consumer project
// (consumer.ts), then examples/vite-app built with vite and served by vite's dev server, and
// examples/webpack-app built with webpack (its two pages: the main entry with init(), and
// somigliana/inline), each loaded in headless Chromium and compared with the same computation in
// Node. The tarball's contents, the Node example, the CLI and the consumer type check are
// tests/package.test.ts (vitest).
//
// Needs a built dist/ (`npm run build`; `npm test` builds first) and the repository's vite and
// webpack (devDependencies).
import { type Browser, expect, test } from '@playwright/test';
import { cpSync, existsSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:http';
import type { AddressInfo } from 'node:net';
import { extname, join } from 'node:path';
import { bin, makeConsumer, ok, root } from './consumer.ts';

let tmp = '';
let app = '';

test.beforeAll(async () => {
  ({ tmp, app } = await makeConsumer());
});

test.afterAll(() => {
  if (tmp && !process.env.KEEP_TMP) rmSync(tmp, { recursive: true, force: true });
});

/** What the page computes in 2D, computed in Node with the same installed package. */
async function expectedChecksum(): Promise<number> {
  writeFileSync(
    join(app, 'expected.mjs'),
    `import { init, Cage, SomiglianaDeformer2D } from 'somigliana';
await init();
const grid = [];
for (let i = 0; i <= 20; i++) for (let j = 0; j <= 20; j++) grid.push(-0.9 + 0.09 * i, -0.9 + 0.09 * j);
const d = SomiglianaDeformer2D.create(Cage.polygon([-1, -1, 1, -1, 1, 1, -1, 1]), grid);
const moved = d.deform([-1, -1, 1, -1, 1.6, 1.4, -1, 1], { nu: 0.3 });
console.log(moved.reduce((sum, x, k) => sum + x * (1 + (k % 7)), 0));
`,
  );
  const expected = Number((await ok(process.execPath, ['expected.mjs'], app)).trim());
  expect(Number.isFinite(expected)).toBe(true);
  return expected;
}

/** What a page did in headless Chromium: what it published on `window.somigliana`, its errors, its requests. */
interface PageRun {
  result: Record<string, unknown>;
  errors: string[];
  requests: string[];
}

/** Opens `url` in headless Chromium, waits for `window.somigliana` and collects page errors,
 * console errors, failed requests, responses ≥ 400 and every requested URL. */
async function openPage(browser: Browser, url: string, screenshot: string): Promise<PageRun> {
  const page = await browser.newPage();
  try {
    const errors: string[] = [];
    const requests: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    page.on('request', (r) => requests.push(r.url()));
    page.on('requestfailed', (r) => errors.push(`failed: ${r.url()} (${r.failure()?.errorText})`));
    page.on('response', (r) => r.status() >= 400 && errors.push(`${r.status()} ${r.url()}`));
    await page.goto(url);
    await page.waitForFunction(() => (window as { somigliana?: unknown }).somigliana !== undefined, null, { timeout: 30_000 });
    const result = await page.evaluate(() => (window as unknown as { somigliana: Record<string, unknown> }).somigliana);
    await page.screenshot({ path: join(tmp, screenshot) });
    return { result, errors, requests };
  } finally {
    await page.close();
  }
}

function expectChecksum(r: Record<string, unknown>, expected: number): void {
  expect(r.error).toBeUndefined();
  expect(r.ok).toBe(true);
  expect(Math.abs((r.checksum2d as number) - expected)).toBeLessThan(1e-6 * Math.max(1, Math.abs(expected)));
}

/** Opens the vite example at `url` in headless Chromium and checks what it published on `window.somigliana`. */
async function checkPage(browser: Browser, url: string, screenshot: string): Promise<void> {
  const expected = await expectedChecksum();
  const { result: r, errors } = await openPage(browser, url, screenshot);
  expectChecksum(r, expected);
  expect(r.poolError as number).toBeLessThan(1e-5);
  expect(r.threeError as number).toBeLessThan(1e-5);
  expect(errors).toEqual([]);
}

/** Serves `dir` over HTTP on 127.0.0.1 (index.html for `/`, 404 outside `dir`) while `body` runs. */
async function serveStatic(dir: string, body: (origin: string) => Promise<void>): Promise<void> {
  const types: Record<string, string> = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css' };
  const server = createServer((req, res) => {
    const path = join(dir, decodeURIComponent(new URL(req.url ?? '/', 'http://x').pathname));
    const file = path.endsWith('/') ? join(path, 'index.html') : path;
    if (!file.startsWith(dir) || !existsSync(file)) {
      res.writeHead(404).end();
      return;
    }
    res.writeHead(200, { 'content-type': types[extname(file)] ?? 'application/octet-stream' }).end(readFileSync(file));
  });
  await new Promise<void>((r) => server.listen(0, '127.0.0.1', r));
  try {
    await body(`http://127.0.0.1:${(server.address() as AddressInfo).port}`);
  } finally {
    await new Promise((r) => server.close(r));
  }
}

test.describe('in a browser', () => {
  test('the vite example, built with the installed package (vite build), loads in headless Chromium and deforms', async ({ browser }) => {
    await ok(bin('vite'), ['build', '--logLevel', 'warn', '--outDir', 'dist', '--emptyOutDir'], app, 120_000);
    const built = readdirSync(join(app, 'dist', 'assets'));
    expect(built.some((f) => f.endsWith('.wasm')), `a .wasm asset among ${built.join(', ')}`).toBe(true);

    await serveStatic(join(app, 'dist'), (origin) => checkPage(browser, `${origin}/`, 'vite-build.png'));
  });

  test("the vite example runs in vite's dev server (dependency pre-bundling) without warnings", async ({ browser }) => {
    const { createServer: createViteServer, createLogger } = await import('vite');
    const logger = createLogger('warn', { allowClearScreen: false });
    const complaints: string[] = [];
    logger.warn = (msg) => void complaints.push(msg);
    logger.error = (msg) => void complaints.push(msg);
    const server = await createViteServer({ root: app, configFile: false, customLogger: logger, server: { host: '127.0.0.1', port: 0, strictPort: false } });
    try {
      await server.listen();
      const { port } = server.httpServer!.address() as AddressInfo;
      await checkPage(browser, `http://127.0.0.1:${port}/`, 'vite-dev.png');
      expect(complaints).toEqual([]);
    } finally {
      await server.close();
    }
  });

  test('the webpack example (webpack 5, no loader or plugin) loads the .wasm after init(), and the inline entry fetches none', async ({ browser }) => {
    // The example inside the consumer project: 'somigliana' resolves to its node_modules; the
    // repository's webpack builds it.
    const wp = join(app, 'webpack-app');
    cpSync(join(root, 'examples', 'webpack-app'), wp, { recursive: true, filter: (p) => !/node_modules|dist$/.test(p) });
    const log = await ok(bin('webpack'), ['--config', 'webpack.config.mjs'], wp, 90_000);
    expect(log).toMatch(/compiled successfully/);
    expect(log).not.toMatch(/WARNING|ERROR/);
    const built = readdirSync(join(wp, 'dist'));
    const wasm = built.filter((f) => f.endsWith('.wasm'));
    expect(wasm, `one .wasm asset among ${built.join(', ')}`).toHaveLength(1);
    expect(readFileSync(join(wp, 'dist', 'main.js'), 'utf8').includes(wasm[0]), `dist/main.js names ${wasm[0]}`).toBe(true);
    expect(readFileSync(join(wp, 'dist', 'inline.js'), 'utf8').includes(wasm[0]), `dist/inline.js names ${wasm[0]}`).toBe(false);

    const expected = await expectedChecksum();
    await serveStatic(wp, async (origin) => {
      const main = await openPage(browser, `${origin}/index.html`, 'webpack-main.png');
      expectChecksum(main.result, expected);
      expect(main.result.entry).toBe('somigliana');
      expect(main.errors).toEqual([]);
      expect(main.requests).toContain(`${origin}/dist/${wasm[0]}`);

      const inline = await openPage(browser, `${origin}/inline.html`, 'webpack-inline.png');
      expectChecksum(inline.result, expected);
      expect(inline.result.entry).toBe('somigliana/inline');
      expect(inline.errors).toEqual([]);
      expect(inline.requests.filter((u) => /\.wasm(\?|$)/.test(u))).toEqual([]);
      expect(inline.requests).toContain(`${origin}/dist/inline.js`);
    });
  });
});
