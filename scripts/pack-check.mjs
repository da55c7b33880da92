#!/usr/bin/env node
// `npm run pack:check`: what `npm pack` would publish, checked without writing the tarball.
// Every target of the exports map and the bin is in the package, nothing outside
// dist/src, dist/pkg and bin is (bar package.json, README, licence), and the package has no
// install scripts (`prepare` builds from source in a clone; npm does not run it for a tarball
// or registry install). Prints the file list with sizes. Run after `npm run build`.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const pkg = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8'));
const json = execFileSync('npm', ['pack', '--dry-run', '--json', '--ignore-scripts'], { cwd: root, encoding: 'utf8' });
const [info] = JSON.parse(json.slice(json.indexOf('[')));
const files = new Map(info.files.map((f) => [f.path, f.size]));
const problems = [];

const targets = [];
const walk = (v) => (typeof v === 'string' ? targets.push(v) : Object.values(v).forEach(walk));
walk(pkg.exports);
targets.push(pkg.main, pkg.types, ...Object.values(pkg.bin ?? {}));
for (const t of targets) {
  const path = t.replace(/^\.\//, '');
  if (!files.has(path)) problems.push(`${t} (in package.json) is not in the package; run 'npm run build'`);
}
for (const f of ['dist/src/worker.js', 'dist/pkg/somigliana_core_bg.wasm', 'dist/pkg/somigliana_core_inline.js']) {
  if (!files.has(f)) problems.push(`${f} is not in the package`);
}
for (const f of files.keys()) {
  if (!/^(package\.json|README\.md|LICEN[CS]E.*|bin\/[^/]+\.js|dist\/src\/[^/]+\.(js|js\.map|d\.ts)|dist\/pkg\/[^/]+)$/.test(f)) {
    problems.push(`${f} should not be published`);
  }
}
for (const s of ['preinstall', 'install', 'postinstall']) {
  if (pkg.scripts?.[s]) problems.push(`package.json has an install script '${s}'`);
}
for (const d of ['dependencies', 'optionalDependencies', 'bundleDependencies']) {
  if (pkg[d] && Object.keys(pkg[d]).length) problems.push(`package.json has ${d}: the package is meant to have none`);
}
if (pkg.peerDependenciesMeta?.three?.optional !== true) problems.push('three must be an optional peer dependency');

for (const [f, size] of [...files].sort()) process.stdout.write(`${String(size).padStart(9)}  ${f}\n`);
process.stdout.write(`${info.filename}: ${files.size} files, ${(info.size / 1024).toFixed(0)} kB packed, ${(info.unpackedSize / 1024).toFixed(0)} kB unpacked\n`);
if (problems.length) {
  for (const p of problems) process.stderr.write(`pack:check: ${p}\n`);
  process.exit(1);
}
process.stdout.write('pack:check: ok\n');
