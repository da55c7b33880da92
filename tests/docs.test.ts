// The documentation: typedoc (installed into tools/typedoc on first use) generates docs/api
// without warnings, with a page for every public class of every entry; every anchor of
// docs/math.md cited in the repository names a section of it, no file
// refers to documents outside the repository, and the tests that docs/math.md#guarantees
// names exist.
import { spawnSync } from 'node:child_process';
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

const root = join(import.meta.dirname, '..');

describe('API reference (typedoc)', () => {
  it('generates docs/api with no warnings and documents every entry point', () => {
    const r = spawnSync(process.execPath, [join(root, 'scripts', 'docs.mjs'), '--treatWarningsAsErrors'], { cwd: root, encoding: 'utf8' });
    expect(r.status, `${r.stdout}\n${r.stderr}`).toBe(0);
    const classes = readdirSync(join(root, 'docs', 'api', 'classes')).join(' ');
    for (const name of ['Cage', 'CageDeformer', 'SomiglianaDeformer3D', 'GreenDeformer2D', 'MVCDeformer3D', 'CageError', 'DeformerPool', 'CageMeshDeformer', 'GPUDeformer']) {
      expect(classes, `no page for ${name}`).toMatch(new RegExp(`\\b${name}\\.html`));
    }
    const page = readFileSync(join(root, 'docs', 'api', 'classes', readdirSync(join(root, 'docs', 'api', 'classes')).find((f) => /\.CageDeformer\.html$|^CageDeformer\.html$/.test(f))!), 'utf8');
    expect(page).toMatch(/partitionOfUnityError/);
    expect(existsSync(join(root, 'docs', 'api', 'index.html'))).toBe(true);
  }, 180_000);
});

/** GitHub's anchor of a Markdown heading: lower case, punctuation other than `-` and `_`
 * dropped, each space a hyphen. */
function slug(heading: string): string {
  return heading.trim().toLowerCase().replace(/[^\p{L}\p{M}\p{N}\s_-]/gu, '').replace(/\s/g, '-');
}

/** The anchors of every heading of a Markdown text (outside code fences), with GitHub's
 * `-1`, `-2`, … suffixes for repeated headings. */
function anchors(markdown: string): Set<string> {
  const out = new Set<string>();
  const seen = new Map<string, number>();
  let fence = false;
  for (const line of markdown.split('\n')) {
    if (/^\s*(```|~~~)/.test(line)) fence = !fence;
    const m = !fence && /^#{1,6}\s+(.+?)\s*#*\s*$/.exec(line);
    if (!m) continue;
    const base = slug(m[1]);
    const n = seen.get(base) ?? 0;
    seen.set(base, n + 1);
    out.add(n === 0 ? base : `${base}-${n}`);
  }
  return out;
}

/** Tracked files (and new ones git does not ignore), as text; lock files and binary files
 * (a NUL byte in the first 8 KB) are skipped. */
function repositoryTexts(): { file: string; text: string }[] {
  const r = spawnSync('git', ['ls-files', '-z', '--cached', '--others', '--exclude-standard'], { cwd: root, encoding: 'utf8' });
  expect(r.status, `git ls-files failed: ${r.stderr}`).toBe(0);
  const out: { file: string; text: string }[] = [];
  for (const file of new Set(r.stdout.split('\0').filter(Boolean))) {
    if (/(^|\/)node_modules\//.test(file) || /(^|\/)(package-lock\.json|Cargo\.lock)$/.test(file)) continue;
    const path = join(root, file);
    if (!existsSync(path) || !statSync(path).isFile()) continue;
    const bytes = readFileSync(path);
    if (bytes.subarray(0, 8192).includes(0)) continue;
    out.push({ file, text: bytes.toString('utf8') });
  }
  return out;
}

/** Where `pattern` (global) matches in the texts: `file:line: match`. */
function occurrences(texts: { file: string; text: string }[], pattern: RegExp): { where: string; match: RegExpExecArray }[] {
  const out: { where: string; match: RegExpExecArray }[] = [];
  for (const { file, text } of texts) {
    for (const m of text.matchAll(pattern)) {
      out.push({ where: `${file}:${text.slice(0, m.index).split('\n').length}`, match: m });
    }
  }
  return out;
}

describe('docs/math.md', () => {
  const math = readFileSync(join(root, 'docs', 'math.md'), 'utf8');
  const known = anchors(math);

  it('computes anchors as GitHub does', () => {
    expect(slug('Step 4: stretches')).toBe('step-4-stretches');
    expect(slug('Closed form in 3D')).toBe('closed-form-in-3d');
    expect(slug('Nu-free storage')).toBe('nu-free-storage');
    expect([...anchors('# A\n## B c\n```\n## not a heading\n```\n## B c\n')]).toEqual(['a', 'b-c', 'b-c-1']);
  });

  it('has the stable sections that code comments cite', () => {
    const stable = [
      'conventions', 'kelvin-kernels', 'coordinates', 'nu-free-storage', 'closed-form-in-2d',
      'closed-form-in-3d', 'edge-integrals', 'green-coordinates', 'mean-value-coordinates',
      'deformation-pipeline', 'step-1-similarity-fit', 'step-2-face-rotations',
      'step-3-vertex-rotations', 'step-4-stretches', 'bulging', 'step-5-traction-magnitudes',
      'step-6-equilibrium', 'step-7-per-point', 'half-turn-guard', 'storage-order', 'precision',
      'guarantees', 'cost', 'references',
    ];
    expect(stable.filter((a) => !known.has(a)), 'sections missing from docs/math.md').toEqual([]);
  });

  it('every cited anchor of docs/math.md, and every #link inside it, names a section', () => {
    const texts = repositoryTexts();
    expect(texts.length, 'no files listed').toBeGreaterThan(20);
    const cited = occurrences(texts, /docs\/math\.md#([\p{L}\p{N}_-]+)/gu);
    expect(cited.length, 'no citations of docs/math.md found').toBeGreaterThan(5);
    const internal = occurrences([{ file: 'docs/math.md', text: math }], /\]\(#([^)\s]*)\)/g);
    const broken = [...cited, ...internal].filter(({ match }) => !known.has(match[1])).map(({ where, match }) => `${where}: ${match[0]}`);
    expect(broken, `anchors that are not headings of docs/math.md (known: ${[...known].join(', ')})`).toEqual([]);
  });

  it('no file refers to documents outside the repository', () => {
    // Built from pieces, so that this file does not match itself.
    const forbidden = [['shared', 'docs'].join('/'), ['somigliana', 'spec'].join('-'), 'spec' + ' §', 'spec' + ' Appendix', "project's " + 'specification'];
    const escaped = forbidden.map((s) => s.replace(/[.*+?^${}()|[\]\\/]/g, '\\$&'));
    const pattern = new RegExp([...escaped, '\\bthe ' + 'spec\\b'].join('|'), 'gi');
    const hits = occurrences(repositoryTexts(), pattern).map(({ where, match }) => `${where}: ${match[0]}`);
    expect(hits, 'references to documents outside the repository (cite docs/math.md#<section> instead)').toEqual([]);
  });

  it('names tests in docs/math.md#guarantees that exist', () => {
    const section = math.split(/^## /m).find((s) => s.startsWith('Guarantees\n'));
    expect(section, 'no Guarantees section').toBeDefined();
    const refs = [...section!.matchAll(/`([\w./-]+\.(rs|ts))::([^`]+)`/g)];
    expect(refs.length, 'no `file::test` references in Guarantees').toBeGreaterThan(20);
    const missing = refs
      .filter(([, file, ext, name]) => {
        const path = join(root, file);
        if (!existsSync(path)) return true;
        const text = readFileSync(path, 'utf8');
        return ext === 'rs' ? !new RegExp(`\\bfn ${name}\\s*\\(`).test(text) : !text.includes(name);
      })
      .map(([ref]) => ref);
    expect(missing, 'tests named in docs/math.md#guarantees that do not exist').toEqual([]);
  });
});
