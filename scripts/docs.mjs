#!/usr/bin/env node
// `npm run docs`: the API reference (typedoc) into docs/api/. typedoc needs the TypeScript
// compiler API, which TypeScript 7 (the native compiler the repository builds with) does not
// have, so typedoc and TypeScript 6.0 live in tools/typedoc, installed there on first use.
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const tools = join(root, 'tools', 'typedoc');
const typedoc = join(tools, 'node_modules', '.bin', 'typedoc');

function run(cmd, args, cwd) {
  const r = spawnSync(cmd, args, { cwd, stdio: 'inherit' });
  if (r.error) throw r.error;
  if (r.status !== 0) process.exit(r.status ?? 1);
}

if (!existsSync(join(root, 'web', 'pkg', 'somigliana_core_inline.d.ts'))) run(process.execPath, [join(root, 'scripts', 'build.mjs')], root);
if (!existsSync(typedoc)) {
  process.stdout.write('[docs] installing typedoc and TypeScript 6.0 into tools/typedoc (once)\n');
  run('npm', [existsSync(join(tools, 'package-lock.json')) ? 'ci' : 'install', '--no-audit', '--no-fund'], tools);
}
run(typedoc, ['--options', join(root, 'typedoc.json'), ...process.argv.slice(2)], root);
