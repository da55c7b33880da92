// One chunk of a streamed deformation: the coordinates of a block of points, every requested
// pose applied to them, the results formatted as OBJ `v` records, and the coordinates freed.
// The same code runs in the main thread and in each worker thread.
import { vertexBytes } from './cli-obj.js';

/**
 * `spec`: { dim, cage: { positions, faces }, method, precision, params, poses, unity (whether
 * to compute the partition-of-unity error) }.
 * `cage`: an existing library cage for these positions (else one is built).
 */
export function chunkEngine(lib, spec, cage = null) {
  const own = cage === null;
  const c = cage ?? (spec.dim === 2 ? lib.Cage.polygon(spec.cage.positions) : lib.Cage.mesh(spec.cage.positions, spec.cage.faces));
  // A pose's coefficients depend on the cage, the method, the storage precision and the
  // parameters only, so the frames built with the first chunk serve every chunk.
  let frames = null;
  return {
    /**
     * Points flat (`dim` per point) → per pose the `v` lines as bytes, and the chunk's figures;
     * `startedAt` / `endedAt`: on one clock for every thread (ms since the epoch).
     */
    run(points, memoryLimit) {
      const t0 = performance.now();
      const startedAt = performance.timeOrigin + t0;
      const d = lib.CageDeformer.create(c, points, { method: spec.method, precision: spec.precision, memoryLimit });
      try {
        const t1 = performance.now();
        frames ??= spec.poses.map((p) => d.frame(p, spec.params));
        const out = new Float64Array(d.count * spec.dim);
        let deformMs = 0;
        const blocks = frames.map((f) => {
          const t = performance.now();
          d.deformF64(f, spec.params, out);
          deformMs += performance.now() - t;
          return vertexBytes(out, spec.dim);
        });
        const formatMs = performance.now() - t1 - deformMs;
        // A figure of --json only, and as dear as applying a pose: computed when asked for.
        const pou = spec.unity ? d.partitionOfUnityError(spec.params.nu) : 0;
        return { blocks, pou, precomputeMs: t1 - t0, deformMs, formatMs, startedAt, endedAt: performance.timeOrigin + performance.now() };
      } finally {
        d.dispose();
      }
    },
    dispose() {
      for (const f of frames ?? []) f.dispose();
      frames = null;
      if (own) c.dispose();
    },
  };
}
