// The API reference: typedoc (installed into tools/typedoc on first use) generates
// docs/api without warnings, with a page for every public class of every entry.
import { spawnSync } from 'node:child_process';
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

const root = join(import.meta.dirname, '..');

describe('API reference (typedoc)', () => {
  it('generates docs/api with no warnings and documents every entry point', () => {
    const r = spawnSync(process.execPath, [join(root, 'scripts', 'docs.mjs'), '--treatWarningsAsErrors'], { cwd: root, encoding: 'utf8' });
    expect(r.status, `${r.stdout}\n${r.stderr}`).toBe(0);
    const classes = readdirSync(join(root, 'docs', 'api', 'classes')).join(' ');
    for (const name of ['Cage', 'CageDeformer', 'SomiglianaDeformer3D', 'GreenDeformer2D', 'MVCDeformer3D', 'CageError', 'DeformerPool', 'CageMeshDeformer']) {
      expect(classes, `no page for ${name}`).toMatch(new RegExp(`\\b${name}\\.html`));
    }
    const page = readFileSync(join(root, 'docs', 'api', 'classes', readdirSync(join(root, 'docs', 'api', 'classes')).find((f) => /\.CageDeformer\.html$|^CageDeformer\.html$/.test(f))!), 'utf8');
    expect(page).toMatch(/partitionOfUnityError/);
    expect(existsSync(join(root, 'docs', 'api', 'index.html'))).toBe(true);
  }, 180_000);
});
