#!/usr/bin/env node
// `npm run bench:quality [-- --json]`: how well each method and rotation mode keeps a bent or
// twisted bar in shape (docs/math.md#point-rotations). Cases with a known ideal map (the 2D bar
// bent along an arc, the 2D and 3D bar twisted) report the mean and largest distance of the
// deformed interior sample points from the ideal, relative to the bar's length; every case
// reports the fraction of sample points outside the deformed cage and the relative change of
// the area (volume) the samples cover. The project's 3D bar and its bend pose (public/models)
// have no ideal map. Somigliana runs with both rotation modes at β = 0, 0.5 and 1 (ν 0.3, no
// bulging), beside Green and MVC. `--json` prints one JSON object with a `cases` list.
//
// The 2D twist turns each cross-section in the plane, which shears the bar and shrinks its
// area by 17 %, far from a conformal map. Its ideal images all lie inside the deformed
// polygon (the margin is printed), so the points that leave it are the method's: the global
// variant (β = 0) leaves 19 % outside and Green 25 % (MVC, which reproduces this map almost
// exactly, none). The target "outside ≤ β=0" beside "no point outside" therefore asks what
// local rotations must not do: add points outside to those of the global variant. On the 2D
// cases the benchmark also evaluates the point formula itself (scripts/quality-oracle.mjs)
// with the ideal map's own rotation field and the magnitudes fitted to the ideal map, the
// best any point rotations can do that follow the ideal's rotations; where that leaves
// samples outside, the target is printed as unreachable with those figures.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as Q from './quality-cases.mjs';
import * as O from './quality-oracle.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const json = process.argv.includes('--json');
const say = (s) => !json && process.stdout.write(`${s}\n`);
const lib = await import(join(root, 'dist', 'src', 'index.js'));
await lib.init();

const BETAS = [0, 0.5, 1];
const RUNS = [
  ...['vertex', 'point'].flatMap((mode) => BETAS.map((blend) => ({ method: 'somigliana', mode, blend }))),
  { method: 'green', mode: null, blend: null },
  { method: 'mvc', mode: null, blend: null },
];

/**
 * One case: `cage` (rest positions flat), `faces` (3D), the deformed cage, the sample points
 * (flat), `ideal` (flat, or null), `measure(points)` the area/volume the samples cover.
 */
function runCase(c) {
  const dim = c.dim;
  const cage = dim === 2 ? lib.Cage.polygon(c.cage) : lib.Cage.mesh(c.cage, c.faces);
  const deformed = dim === 2 ? lib.Cage.polygon(c.deformed) : lib.Cage.mesh(c.deformed, c.faces);
  const n = c.points.length / dim;
  const inside = cage.inside(c.points);
  if (inside.some((x) => !x)) throw new Error(`${c.name}: a sample point is outside the rest cage`);
  const rest = c.measure(c.points);
  const rows = [];
  const row = (name, mode, blend, out) => {
    let mean = null;
    let max = null;
    if (c.ideal) {
      let s = 0;
      let m = 0;
      for (let i = 0; i < n; i++) {
        let d2 = 0;
        for (let k = 0; k < dim; k++) d2 += (out[dim * i + k] - c.ideal[dim * i + k]) ** 2;
        const d = Math.sqrt(d2) / c.length;
        s += d;
        m = Math.max(m, d);
      }
      mean = s / n;
      max = m;
    }
    const ins = deformed.inside(out);
    const outside = ins.reduce((a, x) => a + (x ? 0 : 1), 0) / n;
    rows.push({ case: c.name, method: name, mode, beta: blend, meanDist: mean, maxDist: max, outsideFraction: outside, volumeChange: c.measure(out) / rest - 1 });
  };
  if (c.ideal) row('ideal', null, null, c.ideal);
  // The ideal images' distance from the deformed cage's boundary (2D): were it near zero, the
  // chords of the deformed cage could cut off ideal images and the outside fraction would
  // measure the case rather than the method.
  if (c.ideal && dim === 2) c.idealMargin = Math.min(...Array.from({ length: n }, (_, i) => boundaryDistance2(c.deformed, c.ideal[2 * i], c.ideal[2 * i + 1]))) / c.length;
  const deformers = {};
  for (const r of RUNS) {
    deformers[r.method] ??= lib.CageDeformer.create(cage, c.points, { method: r.method, precision: 'f64' });
    const params = r.method === 'somigliana' ? { blend: r.blend, rotations: r.mode, bulging: 'none' } : {};
    row(r.method, r.mode, r.blend, deformers[r.method].deformF64(c.deformed, params));
  }
  // What no rotation field can do (2D cases with an ideal map): the point formula with the
  // ideal map's own rotation field, or with the global rotation, and the magnitudes fitted to
  // the ideal map by least squares; the samples these leave outside are the base method's.
  if (c.ideal && dim === 2) {
    const formula = O.pointFormula2(Array.from({ length: n }, (_, i) => deformers.somigliana.row(i)), c.cage, c.deformed, 0.3);
    const pts = Array.from({ length: n }, (_, i) => [c.points[2 * i], c.points[2 * i + 1]]);
    const meanOf = (points) => pts.reduce((a, _, i) => a + Math.hypot(points[2 * i] - c.ideal[2 * i], points[2 * i + 1] - c.ideal[2 * i + 1]), 0) / n / c.length;
    const fit = (angles) => {
      const { points } = O.bestMagnitudes(formula, angles, c.ideal);
      return { outside: deformed.inside(points).filter((x) => !x).length, mean: meanOf(points) };
    };
    const exact = pts.map((p) => O.polarAngle(c.map, p));
    const phi = rotationOf2(c.cage, c.deformed);
    const stretched = O.withMagnitudes(formula, exact, O.idealStretchMagnitudes(c.map, c.cage, 0.3, phi));
    c.oracle = { samples: n, exactField: fit(exact), globalRotation: fit(new Array(n).fill(phi)), exactFieldIdealStretches: { outside: deformed.inside(stretched).filter((x) => !x).length, mean: meanOf(stretched) } };
  }
  for (const d of Object.values(deformers)) d.dispose();
  cage.dispose();
  deformed.dispose();
  return rows;
}

/** The angle of the least-squares similarity from `a` to `b` (flat polygons; docs/math.md#step-1-similarity-fit). */
function rotationOf2(a, b) {
  const m = a.length / 2;
  const mean = (p, k) => p.filter((_, i) => i % 2 === k).reduce((s, x) => s + x, 0) / m;
  const [ax, ay, bx, by] = [mean(a, 0), mean(a, 1), mean(b, 0), mean(b, 1)];
  let dot = 0;
  let cross = 0;
  for (let i = 0; i < m; i++) {
    const [px, py, qx, qy] = [a[2 * i] - ax, a[2 * i + 1] - ay, b[2 * i] - bx, b[2 * i + 1] - by];
    dot += px * qx + py * qy;
    cross += px * qy - py * qx;
  }
  return Math.atan2(cross, dot);
}

/** Distance of (x, y) from the closed polygon `p` (flat). */
function boundaryDistance2(p, x, y) {
  let best = Infinity;
  const m = p.length / 2;
  for (let k = 0; k < m; k++) {
    const [ax, ay, bx, by] = [p[2 * k], p[2 * k + 1], p[2 * ((k + 1) % m)], p[2 * ((k + 1) % m) + 1]];
    const t = Math.max(0, Math.min(1, ((x - ax) * (bx - ax) + (y - ay) * (by - ay)) / ((bx - ax) ** 2 + (by - ay) ** 2)));
    best = Math.min(best, Math.hypot(x - ax - t * (bx - ax), y - ay - t * (by - ay)));
  }
  return best;
}

const flat = (pts) => Float64Array.from(pts.flat());
const cases = [];

// 2D bar (4:1, 16 × 4 boundary segments), 40 × 10 cell-centre samples.
{
  const poly = Q.barPolygon();
  const lat = Q.lattice2(40, 10);
  const measure = (p) => Q.latticeArea(p, lat.nx, lat.ny);
  for (const [name, map] of [['2D bar, 90° arc bend', Q.arcBend(Math.PI / 2)], ['2D bar, 60° twist', Q.twist2(Math.PI / 3)]]) {
    cases.push({ name, dim: 2, length: Q.BAR2.length, cage: flat(poly), deformed: flat(poly.map(map)), points: flat(lat.pts), ideal: flat(lat.pts.map(map)), map, measure });
  }
}

// 3D box bar (4 × 1 × 1, cage cells 8 × 2 × 2), 24 × 6 × 6 cell-centre samples, twisted by 90°.
{
  const box = Q.boxCage();
  const lat = Q.lattice3(24, 6, 6);
  const map = Q.twist3(Math.PI / 2);
  const measure = (p) => Q.latticeVolume(p, lat.nx, lat.ny, lat.nz);
  cases.push({ name: '3D bar, 90° twist', dim: 3, length: Q.BAR3.length, cage: flat(box.verts), faces: Uint32Array.from(box.faces.flat()), deformed: flat(box.verts.map(map)), points: flat(lat.pts), ideal: flat(lat.pts.map(map)), measure });
}

// The project's bar model and its bend pose: the mesh's vertices, no ideal map.
{
  const read = (f) => lib.parseObj(readFileSync(join(root, 'public', 'models', f), 'utf8'), f);
  const mesh = read('bar.obj');
  const cageObj = read('bar.cage.obj');
  const pose = read('bar.pose-bend.obj');
  const faces = lib.objTriangles(mesh);
  const xs = mesh.positions.filter((_, i) => i % 3 === 0);
  const length = Math.max(...xs) - Math.min(...xs);
  cases.push({ name: '3D bar model, bend pose', dim: 3, length, cage: Float64Array.from(cageObj.positions), faces: lib.objTriangles(cageObj), deformed: Float64Array.from(pose.positions), points: Float64Array.from(mesh.positions), ideal: null, measure: (p) => Q.meshVolume(p, faces) });
}

const rows = cases.flatMap(runCase);

// Targets (issue #19): with point rotations at β = 1 no sample point leaves the cage, the mean
// distance from the ideal is no larger than at β = 0, and the volume change is no larger in
// magnitude than the paper's scheme's at the same β.
const pick = (c, mode, beta) => rows.find((r) => r.case === c && r.method === 'somigliana' && r.mode === mode && r.beta === beta);
const targets = [];
for (const c of cases) {
  const p1 = pick(c.name, 'point', 1);
  const p0 = pick(c.name, 'point', 0);
  const v1 = pick(c.name, 'vertex', 1);
  // Unreachable where even the ideal rotation field, with the magnitudes that best fit the
  // ideal map, leaves samples outside (and so does the global rotation): then no rotation
  // field that follows the ideal map's rotations keeps them in.
  const o = c.oracle;
  const unreachable = p1.outsideFraction > 0 && o && o.exactField.outside > 0 && o.globalRotation.outside > 0
    ? `the ideal map's rotation field with the magnitudes fitted to the ideal map by least squares leaves ${o.exactField.outside}/${o.samples} samples outside (mean distance ${o.exactField.mean.toFixed(4)}), the global rotation with such magnitudes ${o.globalRotation.outside}/${o.samples}; every ideal image lies inside the deformed cage (margin ${c.idealMargin.toFixed(4)}), so these are the base method's`
    : null;
  targets.push({ case: c.name, target: 'point β=1: no point outside the cage', value: p1.outsideFraction, met: p1.outsideFraction === 0, unreachable });
  // What local rotations must not add: points outside beyond those of the global variant.
  targets.push({ case: c.name, target: 'point β=1: outside ≤ β=0 (no drift added)', value: [p1.outsideFraction, p0.outsideFraction], met: p1.outsideFraction <= p0.outsideFraction });
  if (c.ideal) {
    // Where missed: what the ideal map's own rotations and stretches give in its place.
    const e = o?.exactFieldIdealStretches;
    const note = p1.meanDist > p0.meanDist && e
      ? `the ideal map's rotation field with the ideal map's own stretches in steps 5–6 gives ${e.mean.toFixed(5)}${e.mean > p0.meanDist ? ', also above β=0: rotations and stretches closer to the ideal do not bring this case closer' : ''}`
      : null;
    targets.push({ case: c.name, target: 'point β=1: mean distance ≤ β=0', value: [p1.meanDist, p0.meanDist], met: p1.meanDist <= p0.meanDist, digits: 4, note });
  }
  targets.push({ case: c.name, target: 'point β=1: |volume change| ≤ vertex β=1', value: [p1.volumeChange, v1.volumeChange], met: Math.abs(p1.volumeChange) <= Math.abs(v1.volumeChange) });
}

if (json) {
  const idealMargins = Object.fromEntries(cases.filter((c) => c.idealMargin !== undefined).map((c) => [c.name, c.idealMargin]));
  const oracles = Object.fromEntries(cases.filter((c) => c.oracle).map((c) => [c.name, c.oracle]));
  process.stdout.write(`${JSON.stringify({ cases: rows.map((r) => ({ name: r.case, method: r.method, mode: r.mode, beta: r.beta, meanDist: r.meanDist, maxDist: r.maxDist, outsideFraction: r.outsideFraction, volumeChange: r.volumeChange })), targets, idealMargins, oracles })}\n`);
} else {
  const f = (x, d = 4) => (x === null ? '—' : x.toFixed(d));
  for (const c of cases) {
    say(`\n${c.name} (${c.points.length / c.dim} samples)`);
    say('method      mode     β      mean dist   max dist   outside   volume change');
    for (const r of rows.filter((r) => r.case === c.name)) {
      say(`${r.method.padEnd(11)} ${(r.mode ?? '').padEnd(7)} ${(r.beta === null ? '' : String(r.beta)).padEnd(5)} ${f(r.meanDist).padStart(10)} ${f(r.maxDist).padStart(10)} ${(100 * r.outsideFraction).toFixed(1).padStart(8)}% ${(100 * r.volumeChange).toFixed(2).padStart(12)}%`);
    }
    if (c.idealMargin !== undefined) say(`every ideal image lies inside the deformed cage, the closest ${c.idealMargin.toFixed(4)} (of the length) from its boundary`);
  }
  say('\ntargets');
  for (const t of targets) {
    say(`  ${t.met ? 'met   ' : 'missed'} ${t.case}: ${t.target} (${[t.value].flat().map((x) => x.toPrecision(t.digits ?? 3)).join(' vs ')})`);
    if (t.unreachable) say(`         unreachable: ${t.unreachable}`);
    if (t.note) say(`         note: ${t.note}`);
  }
}
