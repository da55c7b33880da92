// The npm package as a consumer gets it, shared by the Node tests (tests/package.test.ts) and the
// browser tests (package.spec.ts): `npm pack` the built repository and install the tarball into a
// temporary project made of examples/vite-app (plus the Node example and @types/three).
import { spawn } from 'node:child_process';
import { cpSync, existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const bin = (name: string): string => join(root, 'node_modules', '.bin', name);

/** Runs a command to completion (asynchronously, so the runner's timers keep running). */
export function sh(cmd: string, args: string[], cwd: string, timeoutMs = 120_000): Promise<{ code: number; out: string }> {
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

/** Runs a command and returns its output; throws with the output when it exits non-zero. */
export async function ok(cmd: string, args: string[], cwd: string, timeoutMs?: number): Promise<string> {
  const r = await sh(cmd, args, cwd, timeoutMs);
  if (r.code !== 0) throw new Error(`${cmd} ${args.join(' ')} (in ${cwd}) exited with ${r.code}:\n${r.out}`);
  return r.out;
}

export interface Consumer {
  /** The temporary folder holding the tarball and the project (remove it when done). */
  tmp: string;
  /** The consumer project, with the tarball installed in node_modules/somigliana. */
  app: string;
  tarball: string;
  /** The files `npm pack` put in the tarball. */
  packed: { path: string }[];
}

/** Packs the repository and installs the tarball into a fresh consumer project. Needs a built dist/. */
export async function makeConsumer(): Promise<Consumer> {
  for (const f of ['dist/src/index.js', 'dist/src/inline.js', 'dist/pkg/somigliana_core_bg.wasm', 'dist/pkg/somigliana_core_inline.js']) {
    if (!existsSync(join(root, f))) throw new Error(`${f} is missing: run 'npm run build' before this test`);
  }
  const tmp = mkdtempSync(join(tmpdir(), 'somigliana-package-'));
  // --ignore-scripts: `prepare` would rebuild dist/ under the other test files' feet.
  const json = await ok('npm', ['pack', '--json', '--ignore-scripts', '--pack-destination', tmp], root);
  const info = JSON.parse(json.slice(json.indexOf('[')))[0];
  const tarball = join(tmp, info.filename);

  // The consumer: the vite example's files, depending on the tarball (its own vite is not
  // installed: the repository's vite builds it), plus @types/three for the type test.
  const app = join(tmp, 'app');
  cpSync(join(root, 'examples', 'vite-app'), app, { recursive: true, filter: (p) => !/node_modules|dist$/.test(p) });
  cpSync(join(root, 'examples', 'node', 'deform.mjs'), join(app, 'deform.mjs'));
  const pkg = JSON.parse(readFileSync(join(app, 'package.json'), 'utf8'));
  pkg.dependencies.somigliana = `file:${tarball}`;
  pkg.dependencies['@types/three'] = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8')).devDependencies['@types/three'];
  delete pkg.devDependencies;
  writeFileSync(join(app, 'package.json'), JSON.stringify(pkg, null, 2));
  await ok('npm', ['install', '--no-audit', '--no-fund', '--prefer-offline', '--foreground-scripts'], app, 150_000);
  return { tmp, app, tarball, packed: info.files };
}
