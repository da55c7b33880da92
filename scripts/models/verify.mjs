// Verification of one model, in memory or read back from the files: the rest cage and every
// pose are valid cages for the library (`Cage.mesh`), the mesh a closed surface, all of the model's genus;
// every mesh vertex is inside the rest cage for the library (`Cage.inside`) and farther than
// MIN_DIST_FACTOR x the cage's diameter from it; and the summary table printed after a run.
import { insideCage, withCage } from './lib.mjs';
import { containment, diameter, signedVolume } from './mesh.mjs';
import { fail, MIN_DIST_FACTOR } from './util.mjs';

function checkClosed(label, pos, tri) {
  const nV = pos.length / 3;
  const directed = new Set();
  for (let f = 0; f < tri.length; f += 3) {
    for (let k = 0; k < 3; k++) {
      const a = tri[f + k], b = tri[f + ((k + 1) % 3)];
      if (!(a >= 0 && a < nV)) fail(`${label}: face ${f / 3 + 1} has vertex index ${a + 1} out of range`);
      if (a === b) fail(`${label}: face ${f / 3 + 1} repeats a vertex`);
      const key = a * nV + b;
      if (directed.has(key)) fail(`${label}: directed edge ${a + 1}->${b + 1} used by two faces (non-manifold or inconsistently oriented)`);
      directed.add(key);
    }
  }
  for (const key of directed) {
    const a = Math.floor(key / nV), b = key % nV;
    if (!directed.has(b * nV + a)) fail(`${label}: edge ${a + 1}-${b + 1} is a boundary edge or its neighbour is flipped`);
  }
  if (!(signedVolume(pos, tri) > 0)) fail(`${label}: the faces point inward (negative volume)`);
}

/** Euler characteristic, components and genus of a closed triangle surface. */
function topology(pos, tri) {
  const nV = pos.length / 3, nF = tri.length / 3;
  const edges = (3 * nF) / 2; // closed and edge-manifold: every edge in two faces
  const euler = nV - edges + nF;
  const parent = Int32Array.from({ length: nV }, (_, i) => i);
  const find = (x) => {
    while (parent[x] !== x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (let f = 0; f < nF; f++) {
    const a = find(tri[3 * f]);
    parent[find(tri[3 * f + 1])] = a;
    parent[find(tri[3 * f + 2])] = a;
  }
  let components = 0;
  for (let i = 0; i < nV; i++) if (find(i) === i) components++;
  return { vertices: nV, faces: nF, euler, components, genus: (2 * components - euler) / 2 };
}

/**
 * A closed surface of one component of genus `genus`. A cage must be valid for the library as it
 * is (`Cage.mesh`); a mesh, which the library only deforms, need only be closed and
 * consistently oriented (every directed edge once, its reverse once), as touching faces
 * between the starfish's arms are allowed in a mesh but not in a cage.
 */
function checkSurface(label, pos, tri, genus, { cage = true } = {}) {
  if (cage) withCage(label, pos, tri, () => undefined);
  else checkClosed(label, pos, tri);
  const topo = topology(pos, tri);
  if (topo.components !== 1 || topo.genus !== genus) {
    fail(`${label}: expected one component of genus ${genus}, got ${topo.components} component(s), genus ${topo.genus}`);
  }
  return { ...topo, volume: signedVolume(pos, tri) };
}

function checkInside(label, meshPos, cagePos, cageTri, diam) {
  const inside = insideCage(`${label}.cage`, cagePos, cageTri, meshPos);
  const q = containment(meshPos, cagePos, cageTri);
  const limit = MIN_DIST_FACTOR * diam;
  let minD = Infinity, outside = 0, close = 0, worst = -1, firstOut = -1;
  for (let i = 0; i < q.dist.length; i++) {
    const d = q.dist[i];
    if (d < minD) {
      minD = d;
      worst = i;
    }
    if (!inside[i]) {
      outside++;
      if (firstOut < 0) firstOut = i;
    } else if (!(d > limit)) close++;
  }
  if (outside || close) {
    const at = (i) => `vertex ${i + 1} (${[meshPos[3 * i], meshPos[3 * i + 1], meshPos[3 * i + 2]].map((x) => x.toFixed(4)).join(', ')})`;
    fail(`${label}: ${outside} mesh vertices outside the cage${outside ? ` (first ${at(firstOut)})` : ''} and ${close} inside but closer than ${limit.toExponential(3)} to it ` +
      `(min distance ${minD.toExponential(3)} at ${at(worst)})`);
  }
  return { minDist: minD, limit };
}

/** Verifies a model `{ name, genus, mesh, cage, posePos }`; fails naming the file and element at fault. */
export function verifyModel(m) {
  const cage = { ...checkSurface(`${m.name}.cage`, m.cage.pos, m.cage.tri, m.genus), diam: diameter(m.cage.pos) };
  const meshTopo = checkSurface(`${m.name} mesh`, m.mesh.pos, m.mesh.tri, m.genus, { cage: false });
  const inside = checkInside(`${m.name}`, m.mesh.pos, m.cage.pos, m.cage.tri, cage.diam);
  const poses = {};
  for (const [pname, ppos] of Object.entries(m.posePos)) {
    const label = `${m.name}.pose-${pname}`;
    if (ppos.length !== m.cage.pos.length) fail(`${label}: ${ppos.length / 3} vertices, the cage has ${m.cage.pos.length / 3}`);
    checkSurface(label, ppos, m.cage.tri, m.genus);
    let maxMove = 0;
    for (let i = 0; i < ppos.length; i += 3) {
      maxMove = Math.max(maxMove, Math.hypot(ppos[i] - m.cage.pos[i], ppos[i + 1] - m.cage.pos[i + 1], ppos[i + 2] - m.cage.pos[i + 2]));
    }
    if (!(maxMove > 1e-3 * cage.diam)) fail(`${label}: does not move the cage`);
    poses[pname] = { maxMove };
  }
  return { cage, meshTopo, inside, poses };
}

// Nearest mesh vertex of each cage vertex (a tightness measure for the summary).
function cageOffsets(cagePos, meshPos) {
  let max = 0, sum = 0;
  const n = cagePos.length / 3;
  for (let c = 0; c < cagePos.length; c += 3) {
    let best = Infinity;
    for (let i = 0; i < meshPos.length; i += 3) {
      const dx = cagePos[c] - meshPos[i], dy = cagePos[c + 1] - meshPos[i + 1], dz = cagePos[c + 2] - meshPos[i + 2];
      const d = dx * dx + dy * dy + dz * dz;
      if (d < best) best = d;
    }
    best = Math.sqrt(best);
    max = Math.max(max, best);
    sum += best;
  }
  return { mean: sum / n, max };
}

export function printSummary(rows) {
  const head = ['model', 'mesh V', 'mesh F', 'cage V', 'cage F', 'genus', 'min dist', 'limit', 'cage offset mean/max', 'poses (max move)'];
  const table = [head, ...rows];
  const widths = head.map((_, c) => Math.max(...table.map((r) => String(r[c]).length)));
  for (const r of table) console.log(r.map((x, c) => String(x).padEnd(widths[c])).join('  '));
}

export function summaryRow(m, v) {
  const off = cageOffsets(m.cage.pos, m.mesh.pos);
  return [
    m.name,
    m.mesh.pos.length / 3,
    m.mesh.tri.length / 3,
    m.cage.pos.length / 3,
    m.cage.tri.length / 3,
    v.cage.genus,
    v.inside.minDist.toFixed(4),
    v.inside.limit.toFixed(4),
    `${off.mean.toFixed(3)}/${off.max.toFixed(3)}`,
    Object.entries(v.poses).map(([k, p]) => `${k} ${p.maxMove.toFixed(2)}`).join(', '),
  ];
}
