#!/usr/bin/env node
// `npm test`: builds what is stale, then runs every suite — the native Rust tests
// (cargo test) after the lints (clippy -D warnings, tsc --noEmit), the TypeScript API and CLI
// through the real wasm in Node (vitest), and the page tests in headless Chromium (playwright) —
// and prints one closing line with the totals, `total: N passed, M failed`, always the last.
import { spawn } from 'node:child_process';
import { readFileSync, rmSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { ensureBrowser } from '../tests/browser/find-browser.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const strip = (s) => s.replace(/\x1b\[[0-9;]*m/g, '');

// The browser first, so that a machine without one fails at once (one line) rather than after
// the build and the Rust tests; the suites get its path as CHROMIUM.
try {
  process.env.CHROMIUM = ensureBrowser();
} catch (e) {
  process.stderr.write(`npm test: ${e.message}\n`);
  process.exit(1);
}

function run(name, cmd, args, count) {
  return new Promise((resolve) => {
    process.stdout.write(`\n=== ${name}: ${cmd} ${args.join(' ')}\n`);
    const child = spawn(cmd, args, { cwd: root, stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, FORCE_COLOR: '0' } });
    let text = '';
    child.stdout.on('data', (d) => {
      text += d;
      process.stdout.write(d);
    });
    child.stderr.on('data', (d) => {
      text += d;
      process.stderr.write(d);
    });
    const t0 = Date.now();
    child.on('close', (code) => resolve({ name, code, seconds: (Date.now() - t0) / 1000, ...count(strip(text)) }));
  });
}

const cargoCount = (t) => {
  let passed = 0;
  let failed = 0;
  for (const m of t.matchAll(/test result: \w+\. (\d+) passed; (\d+) failed/g)) {
    passed += +m[1];
    failed += +m[2];
  }
  return { passed, failed };
};
const vitestCount = (t) => {
  const m = /Tests\s+(?:(\d+) failed\s*\|\s*)?(\d+) passed/.exec(t);
  return m ? { passed: +m[2], failed: +(m[1] ?? 0) } : { passed: 0, failed: 0 };
};
// Playwright's json reporter writes its totals to this file (playwright.config.ts). A test that
// did not run counts as failed: the page suites are serial stories, and after a failure the
// rest of the story is skipped, not passed.
const playwrightJson = join(root, 'test-results', 'playwright.json');
const playwrightCount = () => {
  try {
    const { stats } = JSON.parse(readFileSync(playwrightJson, 'utf8'));
    return { passed: stats.expected, failed: stats.unexpected + stats.flaky + stats.skipped };
  } catch {
    return { passed: 0, failed: 0 };
  }
};

const steps = [
  ['build', process.execPath, [join(root, 'scripts', 'build.mjs')], () => ({ passed: 0, failed: 0 })],
  ['lint', 'sh', ['-c', 'cargo clippy --quiet --manifest-path wasm-core/Cargo.toml --all-targets -- -D warnings && cargo clippy --quiet --manifest-path wasm-core/Cargo.toml --lib --features wasm -- -D warnings && node_modules/.bin/tsc --noEmit -p tsconfig.json'], () => ({ passed: 0, failed: 0 })],
  ['rust', 'cargo', ['test', '--manifest-path', join(root, 'wasm-core', 'Cargo.toml')], cargoCount],
  ['vitest', join(root, 'node_modules', '.bin', 'vitest'), ['run'], vitestCount],
  ['browser', join(root, 'node_modules', '.bin', 'playwright'), ['test'], playwrightCount],
];

const results = [];
rmSync(playwrightJson, { force: true });
for (const [name, cmd, args, count] of steps) {
  const r = await run(name, cmd, args, count);
  results.push(r);
  if (name === 'build' && r.code !== 0) break;
}
let passed = 0;
let failed = 0;
process.stdout.write('\n=== summary\n');
for (const r of results) {
  const bad = r.code !== 0 && r.failed === 0 ? 1 : r.failed;
  passed += r.passed;
  failed += bad;
  process.stdout.write(`${r.name.padEnd(8)} exit ${r.code}  ${r.passed} passed, ${bad} failed  (${r.seconds.toFixed(0)} s)\n`);
}
process.stdout.write(`total: ${passed} passed, ${failed} failed\n`);
process.exit(failed === 0 && results.every((r) => r.code === 0) ? 0 : 1);
