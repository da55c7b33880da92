// The npm package as a consumer gets it: `npm pack` the built repository, install the tarball
// into a temporary project (tests/browser/consumer.ts), then (1) check the tarball's contents,
// (2) run examples/node/deform.mjs there and compare its OBJ with the CLI's, (3) type-check a
// consumer file importing every entry with `tsc --noEmit`, and (4) use the inlined entry in Node
// with every way of reading the .wasm blocked. The examples in a browser (vite, webpack) are
// tests/browser/package.spec.ts (playwright).
//
// Needs a built dist/ (`npm run build`; `npm test` builds first). Installs only the tarball, three
// and @types/three (from the npm cache when it has them).
import { existsSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { bin, makeConsumer, ok, root, sh } from './browser/consumer.ts';

const models = join(root, 'public', 'models');

let tmp = '';
let app = '';
let packed: { path: string }[] = [];

function vertices(obj: string): number[] {
  const out: number[] = [];
  for (const line of obj.split('\n')) {
    if (line.startsWith('v ')) out.push(...line.trim().split(/\s+/).slice(1, 4).map(Number));
  }
  return out;
}

beforeAll(async () => {
  ({ tmp, app, packed } = await makeConsumer());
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
  it('a file importing somigliana, somigliana/three, somigliana/worker, somigliana/gpu and somigliana/inline passes tsc --noEmit', async () => {
    writeFileSync(
      join(app, 'consumer.ts'),
      `import { init, Cage, CageDeformer, CageError, SomiglianaError, SomiglianaDeformer2D, SomiglianaDeformer3D,
  GreenDeformer2D, GreenDeformer3D, MVCDeformer2D, MVCDeformer3D, DeformFrame } from 'somigliana';
import type { DeformParams, Method, PrecomputeOptions } from 'somigliana';
import { CageMeshDeformer, createCageHelper } from 'somigliana/three';
import { DeformerPool } from 'somigliana/worker';
import { GPUDeformer, createDeformer, type AutoDeformer } from 'somigliana/gpu';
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
  const auto: AutoDeformer = await createDeformer(cage, target.restPositions, { workers: 2 });
  const gpu: GPUDeformer | null = auto.gpu ?? (await GPUDeformer.fromPool(pool, cage, { indices: target.geometry.index?.array }));
  const onGpu: Float32Array = await gpu.deform(cage.positions, params);
  await target.deformGPU(gpu, cage.positions, params);
  void [auto.reason, onGpu, gpu.positions];
  gpu.dispose();
  auto.dispose();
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
