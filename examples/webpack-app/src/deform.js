// The deformation both pages run: a 21 × 21 grid inside the square [-1, 1]² whose corner (1, 1)
// is pulled to (1.6, 1.4), deformed with Somigliana coordinates (ν = 0.3), drawn on the canvas
// and summed into a checksum that the package test compares with the same computation in Node.
// `lib` is the namespace of 'somigliana' or 'somigliana/inline'.

const square = [-1, -1, 1, -1, 1, 1, -1, 1];
const pulled = [-1, -1, 1, -1, 1.6, 1.4, -1, 1];

/** @param {{ Cage: typeof import('somigliana').Cage, SomiglianaDeformer2D: typeof import('somigliana').SomiglianaDeformer2D }} lib */
export function deformGrid(lib) {
  const grid = [];
  for (let i = 0; i <= 20; i++) for (let j = 0; j <= 20; j++) grid.push(-0.9 + 0.09 * i, -0.9 + 0.09 * j);
  const cage = lib.Cage.polygon(square);
  const deformer = lib.SomiglianaDeformer2D.create(cage, grid);
  try {
    const moved = deformer.deform(pulled, { nu: 0.3 });
    draw(moved);
    return { count: deformer.count, checksum2d: moved.reduce((sum, x, k) => sum + x * (1 + (k % 7)), 0) };
  } finally {
    deformer.free();
    cage.free();
  }
}

/** Runs `body` and publishes its result (or its error) on `window.somigliana`. */
export function publish(entry, body) {
  const status = document.getElementById('status');
  body()
    .then((r) => {
      window.somigliana = { ok: true, entry, ...r };
      status.textContent = `${entry}: deformed ${r.count} points`;
    })
    .catch((e) => {
      window.somigliana = { ok: false, entry, error: e instanceof Error ? `${e.name}: ${e.message}` : String(e) };
      status.textContent = `${entry} failed: ${window.somigliana.error}`;
    });
}

function draw(points) {
  const canvas = document.getElementById('view');
  const ctx = canvas.getContext('2d');
  const s = (x) => 120 + 100 * x;
  const t = (y) => 300 - 100 * y;
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  ctx.strokeStyle = '#2f6fdf';
  ctx.beginPath();
  for (let k = 0; k < pulled.length; k += 2) ctx.lineTo(s(pulled[k]), t(pulled[k + 1]));
  ctx.closePath();
  ctx.stroke();
  ctx.fillStyle = '#333';
  for (let k = 0; k < points.length; k += 2) ctx.fillRect(s(points[k]) - 1.5, t(points[k + 1]) - 1.5, 3, 3);
}
