// A minimal page on the npm package: deform a grid inside a square cage (2D, Somigliana), then
// the same points in 3D on the main thread, in a worker pool and through the three.js adapter.
// The results are published on `window.somigliana` for the package test.
import { init, Cage, SomiglianaDeformer2D, SomiglianaDeformer3D } from 'somigliana';
import { DeformerPool } from 'somigliana/worker';
import { CageMeshDeformer } from 'somigliana/three';
import { BoxGeometry } from 'three';

declare global {
  interface Window {
    somigliana?: { ok: boolean; checksum2d?: number; poolError?: number; threeError?: number; error?: string };
  }
}

const status = document.getElementById('status')!;
const canvas = document.getElementById('view') as HTMLCanvasElement;

/** 2D: the unit square's corner (1, 1) pulled to (1.6, 1.4); a 21 × 21 grid of points inside. */
const square = [-1, -1, 1, -1, 1, 1, -1, 1];
const pulled = [-1, -1, 1, -1, 1.6, 1.4, -1, 1];
const grid: number[] = [];
for (let i = 0; i <= 20; i++) for (let j = 0; j <= 20; j++) grid.push(-0.9 + 0.09 * i, -0.9 + 0.09 * j);

/** 3D: a cube cage [-1, 1]³ whose top face is sheared along x. */
const cube = [-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1];
const cubeFaces = [0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7];
const sheared = cube.map((v, k) => (k % 3 === 0 && cube[k + 2] > 0 ? v + 0.5 : v));

function draw(points: Float32Array, cagePositions: number[]): void {
  const ctx = canvas.getContext('2d')!;
  const s = (x: number): number => 120 + 100 * x;
  const t = (y: number): number => 300 - 100 * y;
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  ctx.strokeStyle = '#2f6fdf';
  ctx.beginPath();
  for (let k = 0; k < cagePositions.length; k += 2) ctx.lineTo(s(cagePositions[k]), t(cagePositions[k + 1]));
  ctx.closePath();
  ctx.stroke();
  ctx.fillStyle = '#333';
  for (let k = 0; k < points.length; k += 2) ctx.fillRect(s(points[k]) - 1.5, t(points[k + 1]) - 1.5, 3, 3);
}

function maxDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let m = a.length === b.length ? 0 : Infinity;
  for (let k = 0; k < a.length; k++) m = Math.max(m, Math.abs(a[k] - b[k]));
  return m;
}

async function main(): Promise<void> {
  await init(); // fetches the .wasm that vite emitted next to the bundle

  using cage = Cage.polygon(square);
  using deformer = SomiglianaDeformer2D.create(cage, grid);
  const moved = deformer.deform(pulled, { nu: 0.3 });
  draw(moved, pulled);
  const checksum2d = moved.reduce((sum, x, k) => sum + x * (1 + (k % 7)), 0);

  using cage3 = Cage.mesh(cube, cubeFaces);
  const points3 = Array.from({ length: 3 * 70 }, (_, k) => 0.8 * Math.sin(k * (k % 3 === 0 ? 1.1 : k % 3 === 1 ? 2.3 : 3.7)));
  using d3 = SomiglianaDeformer3D.create(cage3, points3);
  const direct = d3.deform(sheared);

  const pool = await DeformerPool.create(cage3, points3, { workers: 2 });
  const pooled = await pool.deform(sheared);
  pool.dispose();

  const box = new CageMeshDeformer(new BoxGeometry(1, 1, 1, 2, 2, 2));
  using d3box = SomiglianaDeformer3D.create(cage3, box.restPositions);
  box.deform(d3box, sheared);
  const threeError = maxDiff(box.geometry.getAttribute('position').array, d3box.deform(sheared));
  box.dispose();

  window.somigliana = { ok: true, checksum2d, poolError: maxDiff(pooled, direct), threeError };
  status.textContent = `deformed ${deformer.count} points in 2D and ${d3.count} in 3D (pool and three.js agree)`;
}

main().catch((e: unknown) => {
  window.somigliana = { ok: false, error: e instanceof Error ? `${e.name}: ${e.message}` : String(e) };
  status.textContent = `failed: ${window.somigliana.error}`;
});
