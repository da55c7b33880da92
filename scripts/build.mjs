#!/usr/bin/env node
// Builds everything a fresh clone needs: makes sure the Rust wasm target and the pinned
// wasm-bindgen CLI are installed (installing only what is missing), compiles the wasm core,
// generates the JavaScript bindings into web/pkg, and compiles the TypeScript library to dist/.
import { execFileSync, spawnSync } from 'node:child_process';
import { cpSync, existsSync, mkdirSync, readFileSync, rmSync, statSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const crate = join(root, 'wasm-core');
const log = (msg) => process.stdout.write(`[build] ${msg}\n`);

function run(cmd, args, opts = {}) {
  const r = spawnSync(cmd, args, { stdio: 'inherit', cwd: root, ...opts });
  if (r.error) throw new Error(`${cmd}: ${r.error.message}`);
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')} exited with ${r.status}`);
}

function output(cmd, args) {
  try {
    return execFileSync(cmd, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim();
  } catch {
    return null;
  }
}

const pinned = readFileSync(join(crate, 'Cargo.toml'), 'utf8').match(/wasm-bindgen\s*=\s*"=([0-9.]+)"/)?.[1];
if (!pinned) throw new Error('wasm-core/Cargo.toml must pin wasm-bindgen exactly ("=x.y.z")');

export function ensureToolchain() {
  if (!output('cargo', ['--version'])) {
    throw new Error('cargo not found: install Rust (rustup) first, then run this again');
  }
  const targets = output('rustup', ['target', 'list', '--installed']) ?? '';
  if (!targets.split('\n').includes('wasm32-unknown-unknown')) {
    log('installing the wasm32-unknown-unknown target');
    run('rustup', ['target', 'add', 'wasm32-unknown-unknown']);
  }
  const have = output('wasm-bindgen', ['--version'])?.split(' ')[1];
  if (have !== pinned) {
    log(`installing wasm-bindgen-cli ${pinned} (found ${have ?? 'none'}; takes a few minutes, once)`);
    run('cargo', ['install', 'wasm-bindgen-cli', '--version', pinned, '--force']);
  }
}

function newest(dir) {
  let t = 0;
  for (const f of [dir]) {
    const s = statSync(f);
    if (s.isDirectory()) {
      for (const e of execFileSync('find', [f, '-type', 'f'], { encoding: 'utf8' }).split('\n').filter(Boolean)) {
        t = Math.max(t, statSync(e).mtimeMs);
      }
    } else t = Math.max(t, s.mtimeMs);
  }
  return t;
}

export function buildWasm() {
  const pkg = join(root, 'web', 'pkg');
  const wasmOut = join(pkg, 'somigliana_core_bg.wasm');
  const srcTime = Math.max(newest(join(crate, 'src')), newest(join(crate, 'Cargo.toml')));
  if (existsSync(wasmOut) && statSync(wasmOut).mtimeMs > srcTime && !process.argv.includes('--force')) {
    log('wasm core up to date');
    return;
  }
  log('compiling the wasm core (release, simd128)');
  run('cargo', ['build', '--release', '--target', 'wasm32-unknown-unknown', '--lib'], {
    cwd: crate,
    env: { ...process.env, RUSTFLAGS: '-C target-feature=+simd128' },
  });
  const wasm = join(crate, 'target', 'wasm32-unknown-unknown', 'release', 'somigliana_core.wasm');
  rmSync(pkg, { recursive: true, force: true });
  mkdirSync(pkg, { recursive: true });
  run('wasm-bindgen', ['--target', 'web', '--out-dir', pkg, '--out-name', 'somigliana_core', wasm]);
}

export function buildTs() {
  log('compiling the TypeScript library to dist/');
  rmSync(join(root, 'dist'), { recursive: true, force: true });
  run(join(root, 'node_modules', '.bin', 'tsc'), ['-p', 'tsconfig.build.json']);
  cpSync(join(root, 'web', 'pkg'), join(root, 'dist', 'pkg'), { recursive: true });
}

if (import.meta.url === `file://${process.argv[1]}`) {
  try {
    ensureToolchain();
    buildWasm();
    buildTs();
    log('done');
  } catch (e) {
    process.stderr.write(`[build] failed: ${e.message}\n`);
    process.exit(1);
  }
}
