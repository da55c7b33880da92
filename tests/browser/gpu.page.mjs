// In the page (imported by tests/browser/gpu.spec.mjs and scripts/bench-browser-gpu.mjs through
// vite's /@fs/ route): the GPU deformer against the CPU f64 one on the project's models, with
// seeded random poses, and a count of the device's live buffers.
import { rng } from '../../scripts/rng.mjs';
import { Cage, CageDeformer, init, objTriangles, parseObj } from '../../web/src/index.ts';
import { GPUDeformer, createDeformer, requestGPUDevice } from '../../web/src/gpu.ts';

let shared = null;

/** The library, a shared device whose createBuffer/destroy are counted. */
export async function setup() {
  await init();
  if (shared || !navigator.gpu) return shared ? describe(shared) : null;
  const { device, adapterName } = await requestGPUDevice();
  const counter = { live: 0, created: 0 };
  const create = device.createBuffer.bind(device);
  device.createBuffer = (desc) => {
    const b = create(desc);
    counter.live++;
    counter.created++;
    const destroy = b.destroy.bind(b);
    let gone = false;
    b.destroy = () => {
      if (!gone) counter.live--;
      gone = true;
      destroy();
    };
    return b;
  };
  device.addEventListener('uncapturederror', (e) => (counter.error = e.error.message));
  shared = { device, adapterName, counter };
  return describe(shared);
}

function describe(s) {
  return { adapterName: s.adapterName, live: s.counter.live, created: s.counter.created, error: s.counter.error ?? null };
}

export function liveBuffers() {
  return describe(shared);
}

const models = new Map();

/** A project model: its cage and every `stride`-th mesh vertex (3D), or a 2D wavy polygon with
 * a grid of points inside. */
export async function model(name, stride = 1) {
  const key = `${name}/${stride}`;
  if (models.has(key)) return models.get(key);
  let m;
  if (name === 'wave2d') {
    const cagePos = [];
    const nv = 14;
    for (let i = 0; i < nv; i++) {
      const a = (2 * Math.PI * i) / nv;
      const r = 1 + 0.2 * Math.cos(3 * a);
      cagePos.push(r * Math.cos(a) + 0.3, r * Math.sin(a) - 0.1);
    }
    const cage = Cage.polygon(cagePos);
    const grid = [];
    for (let x = -0.75; x <= 0.75; x += 0.05) for (let y = -0.75; y <= 0.75; y += 0.05) grid.push(x + 0.3, y - 0.1);
    const inside = cage.inside(grid);
    const points = grid.filter((_, k) => inside[k >> 1] === 1);
    m = { name, cage, cagePos: Float64Array.from(cagePos), points: Float64Array.from(points), triangles: null };
  } else {
    const text = async (f) => {
      const r = await fetch(`/models/${f}`);
      if (!r.ok) throw new Error(`/models/${f}: HTTP ${r.status}`);
      return r.text();
    };
    const cageObj = parseObj(await text(`${name}.cage.obj`), `${name}.cage.obj`);
    const meshObj = parseObj(await text(`${name}.obj`), `${name}.obj`);
    const cage = Cage.mesh(cageObj.positions, objTriangles(cageObj));
    const all = meshObj.positions;
    const pts = [];
    for (let i = 0; i < all.length / 3; i += stride) pts.push(all[3 * i], all[3 * i + 1], all[3 * i + 2]);
    m = { name, cage, cagePos: cageObj.positions, points: Float64Array.from(pts), triangles: stride === 1 ? objTriangles(meshObj) : null };
  }
  m.diameter = diameter(m.cagePos, m.cage.dim);
  models.set(key, m);
  return m;
}

function diameter(p, d) {
  let s = 0;
  for (let k = 0; k < d; k++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = k; i < p.length; i += d) {
      lo = Math.min(lo, p[i]);
      hi = Math.max(hi, p[i]);
    }
    s += (hi - lo) ** 2;
  }
  return Math.sqrt(s);
}

/** A random pose: each vertex moved by up to `amount` × diameter, then a random rotation
 * (about z in 2D) and translation of the whole cage. */
export function randomPose(m, random, amount = 0.06) {
  const d = m.cage.dim;
  const p = Float64Array.from(m.cagePos);
  for (let i = 0; i < p.length; i++) p[i] += (2 * random() - 1) * amount * m.diameter;
  const a = (2 * random() - 1) * Math.PI;
  const t = [0, 1, 2].map(() => (2 * random() - 1) * m.diameter);
  if (d === 2) {
    const [c, s] = [Math.cos(a), Math.sin(a)];
    for (let i = 0; i < p.length; i += 2) [p[i], p[i + 1]] = [c * p[i] - s * p[i + 1] + t[0], s * p[i] + c * p[i + 1] + t[1]];
    return p;
  }
  // Rotation by angle a about a random unit axis (Rodrigues).
  let ax = [random() - 0.5, random() - 0.5, random() - 0.5];
  const l = Math.hypot(...ax);
  ax = ax.map((x) => x / l);
  const [c, s] = [Math.cos(a), Math.sin(a)];
  for (let i = 0; i < p.length; i += 3) {
    const v = [p[i], p[i + 1], p[i + 2]];
    const dot = ax[0] * v[0] + ax[1] * v[1] + ax[2] * v[2];
    const cr = [ax[1] * v[2] - ax[2] * v[1], ax[2] * v[0] - ax[0] * v[2], ax[0] * v[1] - ax[1] * v[0]];
    for (let k = 0; k < 3; k++) p[i + k] = v[k] * c + cr[k] * s + ax[k] * dot * (1 - c) + t[k];
  }
  return p;
}

function maxDiff(a, b) {
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
}

/**
 * For each method, every param set in `modes` and `frames` random poses: the largest
 * |GPU − CPU f64| over the points, relative to the cage diameter (and the largest movement of a
 * point, to show the poses move them). `options`: GPUDeformer options (maxBufferBytes).
 */
export async function compare(name, stride, method, modes, frames, seed, options = {}) {
  const m = await model(name, stride);
  const cpu = CageDeformer.create(m.cage, m.points, { method, precision: 'f64' });
  const g = await GPUDeformer.create(cpu, { device: shared.device, adapterName: shared.adapterName, cage: m.cage, ...options });
  const random = rng(seed);
  const out = [];
  try {
    for (const params of modes) {
      for (let f = 0; f < frames; f++) {
        const pose = randomPose(m, random);
        const want = cpu.deformF64(pose, params);
        const got = await g.deform(pose, params);
        let moved = 0;
        for (let i = 0; i < want.length; i++) moved = Math.max(moved, Math.abs(want[i] - m.points[i]));
        out.push({ params, frame: f, deviation: maxDiff(got, want) / m.diameter, moved: moved / m.diameter, finite: got.every(Number.isFinite) });
      }
    }
    return { points: m.points.length / m.cage.dim, rowBuffers: g.rowBuffers, rowLength: g.rowLength, cases: out };
  } finally {
    g.dispose();
    cpu.dispose();
  }
}

/** A pose, then a parameter change with the same pose, then a new pose: each against the CPU. */
export async function paramChange(name, stride, seed) {
  const m = await model(name, stride);
  const cpu = CageDeformer.create(m.cage, m.points, { precision: 'f64' });
  const g = await GPUDeformer.create(cpu, { device: shared.device, adapterName: shared.adapterName });
  const random = rng(seed);
  const steps = [];
  try {
    const a = randomPose(m, random);
    const b = randomPose(m, random);
    const seq = [
      [a, { blend: 0 }],
      [a, { blend: 0.7, bulging: 'solid-angle', sigma: 0.8, nu: 0.2 }],
      [b, { blend: 0.7, bulging: 'solid-angle', sigma: 0.8, nu: 0.2 }],
      [b, { blend: 0 }],
    ];
    let prev = null;
    for (const [pose, params] of seq) {
      const got = await g.deform(pose, params);
      const want = cpu.deformF64(pose, params);
      steps.push({ deviation: maxDiff(got, want) / m.diameter, changed: prev ? maxDiff(got, prev) / m.diameter : null });
      prev = got;
    }
    return steps;
  } finally {
    g.dispose();
    cpu.dispose();
  }
}

/** The rows split over several storage buffers against one buffer (bitwise), and the refusal
 * of a buffer limit below one block. */
export async function split(name, stride, seed) {
  const m = await model(name, stride);
  const cpu = CageDeformer.create(m.cage, m.points, { precision: 'f32' });
  const pose = randomPose(m, rng(seed));
  const params = { blend: 0.5, sigma: 0.5 };
  const one = await GPUDeformer.create(cpu, { device: shared.device });
  const block = 64 * cpu.rowLength * 4;
  const many = await GPUDeformer.create(cpu, { device: shared.device, maxBufferBytes: 2 * block + 100 });
  let refusal = null;
  try {
    await GPUDeformer.create(cpu, { device: shared.device, maxBufferBytes: block - 4 });
  } catch (e) {
    refusal = { name: e.name, code: e.code, message: e.message };
  }
  try {
    const a = await one.deform(pose, params);
    const b = await many.deform(pose, params);
    const want = cpu.deformF64(pose, params);
    return { buffers: [one.rowBuffers, many.rowBuffers], diff: maxDiff(a, b), deviation: maxDiff(a, want) / m.diameter, refusal, block };
  } finally {
    one.dispose();
    many.dispose();
    cpu.dispose();
  }
}

/** Normals of the deformed mesh from the GPU against area-weighted normals computed here from
 * the GPU's positions: the largest angle between them (radians). */
export async function normals(name, seed) {
  const m = await model(name, 1);
  const cpu = CageDeformer.create(m.cage, m.points, { precision: 'f32' });
  const g = await GPUDeformer.create(cpu, { device: shared.device, indices: m.triangles });
  try {
    const pose = randomPose(m, rng(seed));
    const pos = await g.deform(pose, { blend: 0.5 });
    const nrm = await g.readNormals();
    const n = m.points.length / 3;
    const acc = new Float64Array(3 * n);
    const t = m.triangles;
    for (let f = 0; f < t.length; f += 3) {
      const [a, b, c] = [t[f], t[f + 1], t[f + 2]];
      const u = [0, 1, 2].map((k) => pos[3 * b + k] - pos[3 * a + k]);
      const v = [0, 1, 2].map((k) => pos[3 * c + k] - pos[3 * a + k]);
      const cr = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
      for (const i of [a, b, c]) for (let k = 0; k < 3; k++) acc[3 * i + k] += cr[k];
    }
    let worst = 0;
    let unit = 0;
    for (let i = 0; i < n; i++) {
      const w = [acc[3 * i], acc[3 * i + 1], acc[3 * i + 2]];
      const l = Math.hypot(...w);
      const gN = [nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]];
      const dot = (w[0] * gN[0] + w[1] * gN[1] + w[2] * gN[2]) / l;
      worst = Math.max(worst, Math.acos(Math.min(1, dot)));
      unit = Math.max(unit, Math.abs(Math.hypot(...gN) - 1));
    }
    return { vertices: n, worst, unit };
  } finally {
    g.dispose();
    cpu.dispose();
  }
}

/** `cycles` create/dispose cycles on the shared device: its live buffers before and after. */
export async function cycles(name, stride, count) {
  const m = await model(name, stride);
  const cpu = CageDeformer.create(m.cage, m.points, { precision: 'f32' });
  const pose = randomPose(m, rng(7));
  const before = shared.counter.live;
  const own = [];
  try {
    for (let i = 0; i < count; i++) {
      const g = await GPUDeformer.create(cpu, { device: shared.device });
      await g.deform(pose, { blend: i % 2 ? 0.5 : 0 });
      if (i % 10 === 0) await g.timeFrame(pose, {});
      own.push(g.liveBuffers);
      g.dispose();
      own.push(g.liveBuffers);
    }
    return { before, after: shared.counter.live, created: shared.counter.created, own };
  } finally {
    cpu.dispose();
  }
}

/** A disposed deformer refuses to deform, with the `disposed` code. */
export async function useAfterDispose(name, stride) {
  const m = await model(name, stride);
  const cpu = CageDeformer.create(m.cage, m.points);
  const g = await GPUDeformer.create(cpu, { device: shared.device });
  g.dispose();
  cpu.dispose();
  try {
    await g.deform(m.cagePos, {});
    return null;
  } catch (e) {
    return { code: e.code, message: e.message };
  }
}

/** `createDeformer` on this page: its backend and reason, and its points against the CPU f32 deformer's. */
export async function auto(name, stride, seed) {
  const m = await model(name, stride);
  const d = await createDeformer(m.cage, m.points, { workers: 2 });
  try {
    const pose = randomPose(m, rng(seed));
    const params = { blend: 0.5, sigma: 0.3 };
    const got = await d.deform(pose, params);
    const cpu = CageDeformer.create(m.cage, m.points, { precision: 'f64' });
    const want = cpu.deformF64(pose, params);
    cpu.dispose();
    return { backend: d.backend, reason: d.reason, count: d.count, deviation: maxDiff(got, want) / m.diameter };
  } finally {
    d.dispose();
  }
}

async function objAt(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
  return parseObj(await r.text(), url);
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

/**
 * The benchmark of one case (scripts/bench-browser-gpu.mjs): the mesh's vertices strictly
 * inside the cage (the first `limit` of them when given), stored in f64 (the CPU f64 reference;
 * the GPU gets them as f32). For each blend: the GPU pass (median of `rounds`, timestamp queries
 * where the device has them), a whole GPU frame with read-back, the CPU pool with 1 and with
 * `workers` workers (f32), and the largest |GPU − CPU f64| relative to the cage diameter.
 */
export async function bench({ meshUrl, cageUrl, poseUrl, blends, rounds, limit, workers }) {
  const s = await setup();
  const [mesh, cageObj, poseObj] = await Promise.all([objAt(meshUrl), objAt(cageUrl), objAt(poseUrl)]);
  const cage = Cage.mesh(cageObj.positions, objTriangles(cageObj));
  const inside = cage.inside(mesh.positions);
  const keep = [];
  for (let i = 0; i < inside.length && keep.length < 3 * (limit ?? Infinity); i++) if (inside[i]) keep.push(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]);
  const points = Float64Array.from(keep);
  const pose = poseObj.positions;
  const dia = diameter(cageObj.positions, 3);
  const cpu = CageDeformer.create(cage, points, { precision: 'f64' });
  const { DeformerPool } = await import('../../web/src/pool.ts');
  const pools = [await DeformerPool.create(cage, points, { workers: 1 }), await DeformerPool.create(cage, points, { workers })];
  const g = await GPUDeformer.create(cpu, { device: shared.device, adapterName: s.adapterName, cage });
  const out = { adapter: s.adapterName, points: points.length / 3, cageVertices: cage.vertexCount, cageFaces: cage.faceCount, rowLength: g.rowLength, gpuBytes: g.bytes, rowBuffers: g.rowBuffers, uploadMs: g.uploadMs, workers: pools[1].workers, blends: [] };
  try {
    for (const blend of blends) {
      const params = { blend };
      const want = cpu.deformF64(pose, params);
      const got = await g.deform(pose, params);
      await g.timeFrame(pose, params);
      const pass = [];
      let timer = '';
      for (let r = 0; r < rounds; r++) {
        const t = await g.timeFrame(pose, params);
        pass.push(t.gpuMs);
        timer = t.timer;
      }
      const frame = [];
      const buf = new Float32Array(got.length);
      for (let r = 0; r < rounds; r++) {
        const t0 = performance.now();
        await g.deform(pose, params, buf);
        frame.push(performance.now() - t0);
      }
      const cpuMs = [];
      for (const pool of pools) {
        await pool.deform(pose, params);
        const ts = [];
        for (let r = 0; r < rounds; r++) {
          const t0 = performance.now();
          await pool.deform(pose, params, buf);
          ts.push(performance.now() - t0);
        }
        cpuMs.push(median(ts));
      }
      out.blends.push({ blend, gpuMs: median(pass), timer, frameMs: median(frame), cpu1Ms: cpuMs[0], cpuAllMs: cpuMs[1], maxDeviation: maxDiff(got, want) / dia });
    }
    return out;
  } finally {
    g.dispose();
    for (const p of pools) p.dispose();
    cpu.dispose();
    cage.dispose();
  }
}

/** The three.js adapter on the GPU: a whole model's geometry deformed by `deformGPU` (positions
 * and normals read back) against the CPU f64 points and three's own vertex normals of them;
 * two calls in a row: the first is replaced by the second. */
export async function threeAdapter(name, seed) {
  const THREE = await import('three');
  const { CageMeshDeformer } = await import('../../web/src/three.ts');
  const m = await model(name, 1);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(Float32Array.from(m.points), 3));
  geometry.setIndex(new THREE.BufferAttribute(Uint32Array.from(m.triangles), 1));
  const target = new CageMeshDeformer(geometry);
  const cpu = CageDeformer.create(m.cage, target.restPositions, { precision: 'f64' });
  const g = await GPUDeformer.create(cpu, { device: shared.device, indices: geometry.index.array });
  const random = rng(seed);
  try {
    const [first, skipped, second] = [randomPose(m, random), randomPose(m, random), randomPose(m, random)];
    const drawn = await Promise.all([first, skipped, second].map((p) => target.deformGPU(g, p, { blend: 0.5 })));
    const pos = target.geometry.getAttribute('position').array;
    const want = cpu.deformF64(second, { blend: 0.5 });
    const ref = new THREE.BufferGeometry();
    ref.setAttribute('position', new THREE.Float32BufferAttribute(Float32Array.from(want), 3));
    ref.setIndex(new THREE.BufferAttribute(Uint32Array.from(m.triangles), 1));
    ref.computeVertexNormals();
    const a = target.geometry.getAttribute('normal').array;
    const b = ref.getAttribute('normal').array;
    let angle = 0;
    for (let i = 0; i < a.length; i += 3) angle = Math.max(angle, Math.acos(Math.min(1, a[i] * b[i] + a[i + 1] * b[i + 1] + a[i + 2] * b[i + 2])));
    ref.dispose();
    return { drawn, deviation: maxDiff(pos, want) / m.diameter, angle, version: target.geometry.getAttribute('position').version };
  } finally {
    g.dispose();
    cpu.dispose();
    target.dispose();
  }
}

/** The GPU deformer of shards: three CageDeformers over ranges that do not end on blocks of 64,
 * and a DeformerPool's shards read back (`fromPool`), each against the CPU f64 result. */
export async function shards(name, stride, seed) {
  const m = await model(name, stride);
  const n = m.points.length / 3;
  const cuts = [0, 37, Math.floor(n / 2) + 5, n];
  const parts = cuts.slice(1).map((end, k) => CageDeformer.create(m.cage, m.points, { range: [cuts[k], end] }));
  const cpu = CageDeformer.create(m.cage, m.points, { precision: 'f64' });
  const { DeformerPool } = await import('../../web/src/pool.ts');
  const pool = await DeformerPool.create(m.cage, m.points, { workers: 2 });
  const a = await GPUDeformer.create(parts, { device: shared.device, cage: m.cage });
  const b = await GPUDeformer.fromPool(pool, m.cage, { device: shared.device });
  let refusal = null;
  try {
    await GPUDeformer.create([parts[0], parts[2]], { device: shared.device });
  } catch (e) {
    refusal = { code: e.code, message: e.message };
  }
  try {
    const pose = randomPose(m, rng(seed));
    const params = { blend: 0.5, bulging: 'solid-angle', sigma: 0.5 };
    const want = cpu.deformF64(pose, params);
    const ga = await a.deform(pose, params);
    const gb = await b.deform(pose, params);
    return { count: [a.count, b.count, n], buffers: [a.rowBuffers, b.rowBuffers], deviation: [maxDiff(ga, want) / m.diameter, maxDiff(gb, want) / m.diameter], refusal };
  } finally {
    a.dispose();
    b.dispose();
    pool.dispose();
    cpu.dispose();
    for (const p of parts) p.dispose();
  }
}

/** `deformOnGPU` with three's WebGPURenderer on the shared device: the geometry's vertex
 * buffer, read back from the GPU after a draw, holds the GPU's deformed points (against the CPU
 * f64 ones), while its JavaScript array stays at rest; a renderer without the geometry's
 * buffers is refused. */
export async function webgpuRenderer(name, seed) {
  const THREE = await import('three/webgpu');
  const { CageMeshDeformer } = await import('../../web/src/three.ts');
  const m = await model(name, 1);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(Float32Array.from(m.points), 3));
  geometry.setIndex(new THREE.BufferAttribute(Uint32Array.from(m.triangles), 1));
  const target = new CageMeshDeformer(geometry);
  const cpu = CageDeformer.create(m.cage, target.restPositions, { precision: 'f64' });
  const g = await GPUDeformer.create(cpu, { device: shared.device, indices: target.geometry.index.array });
  const canvas = document.createElement('canvas');
  canvas.width = 96;
  canvas.height = 64;
  document.body.append(canvas);
  const renderer = new THREE.WebGPURenderer({ canvas, device: shared.device, antialias: false });
  await renderer.init();
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(40, 1.5, 0.1, 100);
  camera.position.set(0, 0, 3 * m.diameter);
  const mesh = new THREE.Mesh(target.geometry, new THREE.MeshNormalMaterial());
  scene.add(mesh);
  // Into a render target: presenting to a canvas loses the device in this headless Chromium
  // (SwiftShader), whoever draws.
  const rt = new THREE.RenderTarget(96, 64);
  renderer.setRenderTarget(rt);
  try {
    const refusedBefore = !target.deformOnGPU(g, { backend: { device: shared.device, get: () => ({}) } }, m.cagePos, {});
    renderer.render(scene, camera);
    const pose = randomPose(m, rng(seed), 0.03);
    const params = { blend: 0.5 };
    const ok = target.deformOnGPU(g, renderer, pose, params);
    renderer.render(scene, camera);
    const attr = target.geometry.getAttribute('position');
    const vbuf = renderer.backend.get(attr).buffer;
    const stage = shared.device.createBuffer({ size: attr.count * 12, usage: 0x1 | 0x8 });
    const enc = shared.device.createCommandEncoder();
    enc.copyBufferToBuffer(vbuf, 0, stage, 0, attr.count * 12);
    shared.device.queue.submit([enc.finish()]);
    await stage.mapAsync(1);
    const drawn = new Float32Array(stage.getMappedRange().slice(0));
    stage.unmap();
    stage.destroy();
    const want = cpu.deformF64(pose, params);
    let rest = 0;
    for (let i = 0; i < attr.array.length; i++) rest = Math.max(rest, Math.abs(attr.array[i] - Math.fround(m.points[i])));
    const sphere = target.geometry.boundingSphere;
    let outside = 0;
    for (let i = 0; i < want.length; i += 3) outside = Math.max(outside, Math.hypot(want[i] - sphere.center.x, want[i + 1] - sphere.center.y, want[i + 2] - sphere.center.z) - sphere.radius);
    return { ok, refusedBefore, deviation: maxDiff(drawn, want) / m.diameter, rest, outside };
  } finally {
    rt.dispose();
    renderer.dispose();
    canvas.remove();
    g.dispose();
    cpu.dispose();
    target.dispose();
  }
}

/** A triangle index beyond the points is refused naming the triangle, and the shared device
 * keeps working (no error scope left open, no buffer left behind). */
export async function badIndices(name, stride) {
  const m = await model(name, stride);
  const cpu = CageDeformer.create(m.cage, m.points);
  const before = shared.counter.live;
  let refusal = null;
  try {
    await GPUDeformer.create(cpu, { device: shared.device, indices: [0, 1, 2, 0, 2, m.points.length / 3] });
  } catch (e) {
    refusal = { code: e.code, message: e.message };
  }
  const after = shared.counter.live;
  const g = await GPUDeformer.create(cpu, { device: shared.device });
  const got = await g.deform(m.cagePos, {});
  g.dispose();
  cpu.dispose();
  let rest = 0;
  for (let i = 0; i < got.length; i++) rest = Math.max(rest, Math.abs(got[i] - m.points[i]));
  return { refusal, before, after, rest: rest / m.diameter };
}

/**
 * A deformer on a device of its own whose device is destroyed (which resolves `device.lost`):
 * one frame before, one in flight when the device goes, and one after; `lost` and
 * `lostReason`; `dispose()` after the loss; and `createDeformer` (its device destroyed the same
 * way) moving to the CPU, its points after the loss against the CPU f64 deformer's, and
 * without `cpuFallback` rejecting. Unhandled rejections on the page are counted.
 */
export async function deviceLoss(name, stride, seed) {
  const m = await model(name, stride);
  const unhandled = [];
  const onUnhandled = (e) => unhandled.push(String(e.reason?.message ?? e.reason));
  window.addEventListener('unhandledrejection', onUnhandled);
  const cpu = CageDeformer.create(m.cage, m.points, { precision: 'f64' });
  const random = rng(seed);
  const params = { blend: 0.5, sigma: 0.3 };
  const caught = async (p) => {
    try {
      await p;
      return null;
    } catch (e) {
      return { name: e.name, code: e.code, message: e.message };
    }
  };
  try {
    const g = await GPUDeformer.create(cpu, { cage: m.cage });
    const pose = randomPose(m, random);
    const before = maxDiff(await g.deform(pose, params), cpu.deformF64(pose, params)) / m.diameter;
    const reasonBefore = g.lostReason;
    const inFlight = caught(g.deform(randomPose(m, random), params));
    g.device.destroy();
    const lost = await g.lost;
    const flight = await inFlight;
    const after = await caught(g.deform(pose, params));
    const update = await caught((async () => g.update(pose, params))());
    const timed = await caught(g.timeFrame(pose, params));
    const live = g.liveBuffers;
    const lostReason = g.lostReason;
    g.dispose();
    const disposed = { live: g.liveBuffers, again: await caught(g.deform(pose, params)) };

    const d = await createDeformer(m.cage, m.points, { workers: 2 });
    const backendBefore = d.backend;
    const device = d.gpu.device;
    const p1 = randomPose(m, random);
    const first = maxDiff(await d.deform(p1, params), cpu.deformF64(p1, params)) / m.diameter;
    const p2 = randomPose(m, random);
    const pending = d.deform(p2, params);
    device.destroy();
    const during = maxDiff(await pending, cpu.deformF64(p2, params)) / m.diameter;
    await new Promise((r) => setTimeout(r, 0));
    const p3 = randomPose(m, random);
    const fallback = maxDiff(await d.deform(p3, params), cpu.deformF64(p3, params)) / m.diameter;
    const auto = { backendBefore, backend: d.backend, reason: d.reason, gpu: d.gpu, first, during, fallback };
    d.dispose();
    // Without the CPU fallback: the GPU's loss reaches the caller as gpu-lost.
    const bare = await createDeformer(m.cage, m.points, { workers: 2, cpuFallback: false });
    bare.gpu.device.destroy();
    await bare.gpu.lost;
    const noFallback = { backend: bare.backend, error: await caught(bare.deform(p3, params)) };
    bare.dispose();
    await new Promise((r) => setTimeout(r, 0));
    return { before, reasonBefore, lost, lostReason, flight, after, update, timed, live, disposed, auto: { ...auto, gpu: auto.gpu === null }, noFallback, unhandled };
  } finally {
    window.removeEventListener('unhandledrejection', onUnhandled);
    cpu.dispose();
  }
}
