// Cage checks as the editor shows them: the library's `Cage.mesh` validates a cage (rest or
// deformed); the library's `describeCageError` renumbers its message 1-based, as an OBJ file
// numbers its `v` and `f` records, names the file the cage came from, and lists the faces at
// fault, which the editor draws in red.
import { Cage, CageError, describeCageError } from '../../src/index.ts';
import type { CageOrigin, CageProblem } from '../../src/index.ts';
import type { MeshArrays } from './io.ts';

export { faceRecords } from '../../src/index.ts';
export type { CageOrigin, CageProblem } from '../../src/index.ts';

/** Mesh vertices outside a valid cage, as a problem naming the mesh file (null when all are inside). */
export function pointsOutside(cage: Cage, mesh: MeshArrays, meshName: string): CageProblem | null {
  const inside = cage.inside(mesh.positions);
  let outside = 0;
  let first = -1;
  for (let i = 0; i < inside.length; i++) {
    if (!inside[i]) {
      outside++;
      if (first < 0) first = i;
    }
  }
  if (outside === 0) return null;
  const p = Array.from(mesh.positions.subarray(3 * first, 3 * first + 3), (x) => x.toPrecision(4)).join(', ');
  return {
    code: 'points-outside',
    message: `${meshName}: ${outside} of ${inside.length} mesh vertices lie outside the cage (the first is vertex ${first + 1}, at ${p}); the cage must enclose the whole mesh`,
    faces: [],
    vertices: [],
  };
}

/** Validates a cage with `Cage.mesh`: the validated cage (the caller owns it), or the problem. */
export function checkCage(positions: ArrayLike<number>, faces: ArrayLike<number>, origin: CageOrigin): { cage: Cage } | { problem: CageProblem } {
  try {
    return { cage: Cage.mesh(positions, faces) };
  } catch (e) {
    if (e instanceof CageError) return { problem: describeCageError(e, origin, faces) };
    throw e;
  }
}

/** Validates a deformed cage (a pose): null when it is a valid cage, else the problem (shown as a warning). */
export function checkPose(positions: ArrayLike<number>, faces: ArrayLike<number>, origin: CageOrigin): CageProblem | null {
  const r = checkCage(positions, faces, origin);
  if ('cage' in r) {
    r.cage.dispose();
    return null;
  }
  return r.problem;
}
