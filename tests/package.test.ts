// The npm package as a consumer gets it: `npm pack` the built repository, install the tarball
// into a temporary project, then (1) run examples/node/deform.mjs there and compare its OBJ with
// the CLI's, (2) build examples/vite-app with vite and examples/webpack-app with webpack (its
// two pages: the main entry with init(), and somigliana/inline) and load them in headless
// Chromium, (3) type-check a consumer file importing every entry with `tsc --noEmit`, and (4)
// use the inlined entry in Node with every way of reading the .wasm blocked.
//
// Needs a built dist/ (`npm run build`; `npm test` builds first) and the repository's vite and
// webpack (devDependencies). Installs only the tarball, three and @types/three (from the npm
// cache when it has them).
import { CHROMIUM_ARGS } from './browser/chromium.mjs';
import { ensureBrowser } from './browser/find-browser.mjs';
import { spawn } from 'node:child_process';
import { cpSync, existsSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:http';
import type { AddressInfo } from 'node:net';
import { tmpdir } from 'node:os';
import { dirname, extname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const models = join(root, 'public', 'models');
const bin = (name: string): string => join(root, 'node_modules', '.bin', name);

let tmp = '';
let app = '';
let tarball = '';
let packed: { path: string }[] = [];

/** Runs a command to completion (asynchronously, so vitest's timers keep running). */
function sh(cmd: string, args: string[], cwd: string, timeoutMs = 120_000): Promise<{ code: number; out: string }> {
  return new Promise((resolve, reject) => {
    const child = spawn(cmd, args, { cwd, env: { ...process.env, FORCE_COLOR: '0', NO_COLOR: '1' } });
    let out = '';
    child.stdout.on('data', (d) => (out += d));
    child.stderr.on('data', (d) => (out += d));
    const timer = setTimeout(() => {
      child.kill('SIGKILL');
      reject(new Error(`${cmd} ${args.join(' ')}: timed out after ${timeoutMs} ms\n${out}`));
    }, timeoutMs);
    child.on('error', (e) => {
      clearTimeout(timer);
      reject(e);
    });
    child.on('close', (code) => {
      clearTimeout(timer);
      resolve({ code: code ?? -1, out });
    });
  });
}

async function ok(cmd: string, args: string[], cwd: string, timeoutMs?: number): Promise<string> {
  const r = await sh(cmd, args, cwd, timeoutMs);
  if (r.code !== 0) throw new Error(`${cmd} ${args.join(' ')} (in ${cwd}) exited with ${r.code}:\n${r.out}`);
  return r.out;
}

function vertices(obj: string): number[] {
  const out: number[] = [];
  for (const line of obj.split('\n')) {
    if (line.startsWith('v ')) out.push(...line.trim().split(/\s+/).slice(1, 4).map(Number));
  }
  return out;
}

beforeAll(async () => {
  for (const f of ['dist/src/index.js', 'dist/src/inline.js', 'dist/pkg/somigliana_core_bg.wasm', 'dist/pkg/somigliana_core_inline.js']) {
    if (!existsSync(join(root, f))) throw new Error(`${f} is missing: run 'npm run build' before this test`);
  }
  tmp = mkdtempSync(join(tmpdir(), 'somigliana-package-'));
  // --ignore-scripts: `prepare` would rebuild dist/ under the other test files' feet.
  const json = await ok('npm', ['pack', '--json', '--ignore-scripts', '--pack-destination', tmp], root);
  const info = JSON.parse(json.slice(json.indexOf('[')))[0];
  tarball = join(tmp, info.filename);
  packed = info.files;

  // The consumer: the vite example's files, depending on the tarball (its own vite is not
  // installed: the repository's vite builds it), plus @types/three for the type test.
  app = join(tmp, 'app');
  cpSync(join(root, 'examples', 'vite-app'), app, { recursive: true, filter: (p) => !/node_modules|dist$/.test(p) });
  cpSync(join(root, 'examples', 'node', 'deform.mjs'), join(app, 'deform.mjs'));
  const pkg = JSON.parse(readFileSync(join(app, 'package.json'), 'utf8'));
  pkg.dependencies.somigliana = `file:${tarball}`;
  pkg.dependencies['@types/three'] = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8')).devDependencies['@types/three'];
  delete pkg.devDependencies;
  writeFileSync(join(app, 'package.json'), JSON.stringify(pkg, null, 2));
  await ok('npm', ['install', '--no-audit', '--no-fund', '--prefer-offline', '--foreground-scripts'], app, 150_000);
}, 200_000);

afterAll(() => {
  if (tmp && !process.env.KEEP_TMP) rmSync(tmp, { recursive: true, force: true });
});

describe('the packed tarball', () => {
  it('holds the ESM library, its types, the .wasm, the inlined core and the CLI, and nothing else', () => {
    const files = packed.map((f) => f.path).sort();
    for (const f of [
      'package.json',
      'README.md',
      'bin/somigliana.js',
      'dist/src/index.js',
      'dist/src/index.d.ts',
      'dist/src/inline.js',
      'dist/src/three.js',
      'dist/src/three.d.ts',
      'dist/src/pool.js',
      'dist/src/pool.d.ts',
      'dist/src/worker.js',
      'dist/pkg/somigliana_core.js',
      'dist/pkg/somigliana_core.d.ts',
      'dist/pkg/somigliana_core_bg.wasm',
      'dist/pkg/somigliana_core_inline.js',
    ]) {
      expect(files, f).toContain(f);
    }
    const stray = files.filter((f) => !/^(package\.json|README\.md|LICENSE.*|bin\/[^/]+\.js|dist\/src\/[^/]+\.(js|js\.map|d\.ts)|dist\/pkg\/[^/]+)$/.test(f));
    expect(stray).toEqual([]);
  });

  it('has no install scripts and the exports map of the four entries', () => {
    const pkg = JSON.parse(readFileSync(join(app, 'node_modules', 'somigliana', 'package.json'), 'utf8'));
    for (const s of ['preinstall', 'install', 'postinstall']) expect(pkg.scripts?.[s], s).toBeUndefined();
    expect(Object.keys(pkg.exports)).toEqual(expect.arrayContaining(['.', './inline', './three', './worker']));
    expect(pkg.peerDependencies.three).toBeDefined();
    expect(pkg.peerDependenciesMeta.three.optional).toBe(true);
    expect(pkg.dependencies ?? {}).toEqual({});
    const lock = JSON.parse(readFileSync(join(app, 'package-lock.json'), 'utf8'));
    expect(lock.packages['node_modules/somigliana'].hasInstallScript).toBeUndefined();
    // `prepare` (the repository's build) did not run: no build output appeared in the install.
    expect(existsSync(join(app, 'node_modules', 'somigliana', 'web'))).toBe(false);
  });
});

describe('in Node', () => {
  it('the Node example deforms the bar like the CLI (f64, within 1e-6)', async () => {
    const inputs = [join(models, 'bar.obj'), join(models, 'bar.cage.obj'), join(models, 'bar.pose-bend.obj')];
    const log = await ok(process.execPath, ['deform.mjs', ...inputs, join(tmp, 'example.obj')], app);
    expect(log).toMatch(/8010 vertices deformed/);
    const cli = join(tmp, 'cli.obj');
    await ok(process.execPath, [join(root, 'bin', 'somigliana.js'), 'deform', '--mesh', inputs[0], '--cage', inputs[1], '--deformed-cage', inputs[2], '--out', cli, '--precision', 'f64'], root);
    const a = vertices(readFileSync(join(tmp, 'example.obj'), 'utf8'));
    const b = vertices(readFileSync(cli, 'utf8'));
    const rest = vertices(readFileSync(inputs[0], 'utf8'));
    expect(a.length).toBe(3 * 8010);
    expect(b.length).toBe(a.length);
    let diff = 0;
    let moved = 0;
    for (let i = 0; i < a.length; i++) {
      diff = Math.max(diff, Math.abs(a[i] - b[i]));
      moved = Math.max(moved, Math.abs(a[i] - rest[i]));
    }
    expect(diff).toBeLessThan(1e-6);
    expect(moved).toBeGreaterThan(0.1);
  });

  it("the installed CLI runs from the consumer's node_modules/.bin", async () => {
    const out = await ok(join(app, 'node_modules', '.bin', 'somigliana'), ['--version'], app);
    expect(out.trim()).toBe(JSON.parse(readFileSync(join(root, 'package.json'), 'utf8')).version);
  });

  it('somigliana/inline deforms without reading or fetching the .wasm', async () => {
    // Every public way to read a .wasm file (and fetch) throws in this process.
    writeFileSync(
      join(app, 'no-wasm.mjs'),
      `import fs from 'node:fs';
import fsp from 'node:fs/promises';
import { syncBuiltinESMExports } from 'node:module';
const refuse = (name, f) => (p, ...rest) => {
  if (String(p instanceof URL ? p.href : p).endsWith('.wasm')) throw new Error(name + ' of a .wasm: ' + p);
  return f(p, ...rest);
};
fs.readFileSync = refuse('readFileSync', fs.readFileSync);
fs.readFile = refuse('readFile', fs.readFile);
fsp.readFile = refuse('fs/promises.readFile', fsp.readFile);
fs.promises.readFile = fsp.readFile;
syncBuiltinESMExports();
globalThis.fetch = () => { throw new Error('fetch is blocked'); };
`,
    );
    writeFileSync(
      join(app, 'inline.mjs'),
      `import { Cage, SomiglianaDeformer2D, init } from 'somigliana/inline';
const cage = Cage.polygon([0, 0, 2, 0, 2, 2, 0, 2]);
const d = SomiglianaDeformer2D.create(cage, [1, 1, 0.5, 1.5]);
const moved = d.deformF64([0, 0, 4, 0, 4, 4, 0, 4]);
await init(); // a no-op: already loaded
let blocked = 'no';
try { (await import('node:fs')).readFileSync(new URL('./node_modules/somigliana/dist/pkg/somigliana_core_bg.wasm', import.meta.url)); } catch { blocked = 'yes'; }
console.log(JSON.stringify({ moved: Array.from(moved), blocked }));
d.free();
cage.free();
`,
    );
    const out = await ok(process.execPath, ['--import', './no-wasm.mjs', 'inline.mjs'], app);
    const r = JSON.parse(out.trim().split('\n').pop()!);
    expect(r.blocked).toBe('yes');
    r.moved.forEach((x: number, i: number) => expect(x).toBeCloseTo([2, 2, 1, 3][i], 5));
  });
});

describe('type-checks as a consumer', () => {
  it('a file importing somigliana, somigliana/three, somigliana/worker and somigliana/inline passes tsc --noEmit', async () => {
    writeFileSync(
      join(app, 'consumer.ts'),
      `import { init, Cage, CageDeformer, CageError, SomiglianaError, SomiglianaDeformer2D, SomiglianaDeformer3D,
  GreenDeformer2D, GreenDeformer3D, MVCDeformer2D, MVCDeformer3D, DeformFrame } from 'somigliana';
import type { DeformParams, Method, PrecomputeOptions } from 'somigliana';
import { CageMeshDeformer, createCageHelper } from 'somigliana/three';
import { DeformerPool } from 'somigliana/worker';
import * as inline from 'somigliana/inline';
import { BufferGeometry } from 'three';

export async function run(geometry: BufferGeometry, signal: AbortSignal): Promise<number> {
  await init();
  const cage: Cage = Cage.mesh([0, 0, 0], [0, 1, 2]);
  const method: Method = 'green';
  const options: PrecomputeOptions = { method, precision: 'f32', onProgress: (done: number, total: number) => void [done, total], signal };
  const target = new CageMeshDeformer(geometry);
  const d: SomiglianaDeformer3D = await SomiglianaDeformer3D.compute(cage, target.restPositions, { signal });
  const params: DeformParams = { nu: 0.3, blend: 0.5, bulging: 'swept-volume', sigma: 1 };
  target.deform(d, cage.positions, params);
  const frame: DeformFrame = d.frame(cage.positions, params);
  const out: Float32Array = d.deform(frame);
  frame.free();
  const helper = createCageHelper({ positions: cage.positions, faces: cage.faces });
  helper.setPositions(cage.positions);
  const pool = await DeformerPool.create(cage, target.restPositions, { workers: 2, onProgress: () => {}, signal });
  const pooled: Float32Array = await pool.deform(cage.positions, params);
  pool.dispose();
  const all: CageDeformer[] = [
    CageDeformer.create(cage, [], options), d,
    SomiglianaDeformer2D.create(cage, []), GreenDeformer2D.create(cage, []), GreenDeformer3D.create(cage, []),
    MVCDeformer2D.create(cage, []), MVCDeformer3D.create(cage, []),
  ];
  all.forEach((x) => x.free());
  d[Symbol.dispose]();
  cage.free();
  const e: unknown = null;
  if (e instanceof CageError) { const code: string = e.code; void code; }
  if (e instanceof SomiglianaError) { const msg: string = e.message; void msg; }
  const c2: inline.Cage = inline.Cage.polygon([0, 0, 1, 0, 0, 1]);
  c2.dispose();
  // @ts-expect-error: the named deformers fix the method
  SomiglianaDeformer3D.create(cage, [], { method: 'mvc' });
  return out.length + pooled.length;
}
`,
    );
    const base = { target: 'ES2022', lib: ['ES2022', 'DOM', 'DOM.Iterable', 'ESNext.Disposable'], strict: true, noEmit: true, types: [] };
    for (const [name, opts] of [
      ['bundler', { module: 'ESNext', moduleResolution: 'Bundler' }],
      ['nodenext', { module: 'NodeNext', moduleResolution: 'NodeNext' }],
    ] as const) {
      writeFileSync(join(app, `tsconfig.${name}.json`), JSON.stringify({ compilerOptions: { ...base, ...opts }, files: ['consumer.ts'] }));
      const r = await sh(bin('tsc'), ['--noEmit', '-p', `tsconfig.${name}.json`], app);
      expect(r.out, `tsc (${name})`).toBe('');
      expect(r.code, `tsc (${name})`).toBe(0);
    }
    // The vite example's own main.ts, with its own tsconfig.json.
    const r = await sh(bin('tsc'), ['--noEmit', '-p', 'tsconfig.json'], app);
    expect(r.out, 'tsc (examples/vite-app)').toBe('');
  });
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
async function openPage(url: string, screenshot: string): Promise<PageRun> {
  const { chromium } = await import('playwright-core');
  const browser = await chromium.launch({ executablePath: ensureBrowser(), args: CHROMIUM_ARGS, headless: true });
  try {
    const page = await browser.newPage();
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
    await browser.close();
  }
}

function expectChecksum(r: Record<string, unknown>, expected: number): void {
  expect(r.error).toBeUndefined();
  expect(r.ok).toBe(true);
  expect(Math.abs((r.checksum2d as number) - expected)).toBeLessThan(1e-6 * Math.max(1, Math.abs(expected)));
}

/** Opens the vite example at `url` in headless Chromium and checks what it published on `window.somigliana`. */
async function checkPage(url: string, screenshot: string): Promise<void> {
  const expected = await expectedChecksum();
  const { result: r, errors } = await openPage(url, screenshot);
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

describe('in a browser', () => {
  it('the vite example, built with the installed package (vite build), loads in headless Chromium and deforms', async () => {
    await ok(bin('vite'), ['build', '--logLevel', 'warn', '--outDir', 'dist', '--emptyOutDir'], app, 120_000);
    const built = readdirSync(join(app, 'dist', 'assets'));
    expect(built.some((f) => f.endsWith('.wasm')), `a .wasm asset among ${built.join(', ')}`).toBe(true);

    await serveStatic(join(app, 'dist'), (origin) => checkPage(`${origin}/`, 'vite-build.png'));
  }, 150_000);

  it("the vite example runs in vite's dev server (dependency pre-bundling) without warnings", async () => {
    const { createServer: createViteServer, createLogger } = await import('vite');
    const logger = createLogger('warn', { allowClearScreen: false });
    const complaints: string[] = [];
    logger.warn = (msg) => void complaints.push(msg);
    logger.error = (msg) => void complaints.push(msg);
    const server = await createViteServer({ root: app, configFile: false, customLogger: logger, server: { host: '127.0.0.1', port: 0, strictPort: false } });
    try {
      await server.listen();
      const { port } = server.httpServer!.address() as AddressInfo;
      await checkPage(`http://127.0.0.1:${port}/`, 'vite-dev.png');
      expect(complaints).toEqual([]);
    } finally {
      await server.close();
    }
  }, 120_000);

  it('the webpack example (webpack 5, no loader or plugin) loads the .wasm after init(), and the inline entry fetches none', async () => {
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
      const main = await openPage(`${origin}/index.html`, 'webpack-main.png');
      expectChecksum(main.result, expected);
      expect(main.result.entry).toBe('somigliana');
      expect(main.errors).toEqual([]);
      expect(main.requests).toContain(`${origin}/dist/${wasm[0]}`);

      const inline = await openPage(`${origin}/inline.html`, 'webpack-inline.png');
      expectChecksum(inline.result, expected);
      expect(inline.result.entry).toBe('somigliana/inline');
      expect(inline.errors).toEqual([]);
      expect(inline.requests.filter((u) => /\.wasm(\?|$)/.test(u))).toEqual([]);
      expect(inline.requests).toContain(`${origin}/dist/inline.js`);
    });
  }, 120_000);
});
