import { RawCage } from '../pkg/somigliana_core.js';
import { CageError, SomiglianaError, guard } from './errors.js';
import { assertReady } from './wasm.js';

/**
 * A validated cage: a 2D polygon (`Cage.polygon`) or a closed 3D triangle mesh (`Cage.mesh`).
 * Owns wasm memory: call `dispose()` (or use `using`) when done.
 */
export class Cage {
  /** 2 or 3. */
  readonly dim: 2 | 3;
  /** Rest positions (flat, `dim` per vertex), as given. */
  readonly positions: Float64Array;
  /** 3D: triangle indices (3 per face), oriented outward. 2D: edge indices (2 per edge), counter-clockwise. */
  readonly faces: Uint32Array;
  /** `true` when the input had the opposite orientation and was reversed. */
  readonly reoriented: boolean;
  /** Human-readable warnings (e.g. the orientation fix). */
  readonly warnings: string[];
  /** @internal */
  raw: RawCage | null;

  private constructor(raw: RawCage, positions: Float64Array) {
    this.raw = raw;
    this.dim = raw.dim as 2 | 3;
    this.positions = positions;
    this.faces = Uint32Array.from(raw.orientedFaces());
    this.reoriented = raw.reoriented;
    this.warnings = [];
    if (this.reoriented) {
      this.warnings.push(
        this.dim === 2
          ? 'the cage polygon was clockwise; it is used counter-clockwise (its loop read backwards)'
          : 'the cage faces pointed inward; every face was flipped to point outward',
      );
    }
  }

  /** A 2D cage from `[x0, y0, x1, y1, …]` in boundary order (clockwise input is reversed, with a warning). */
  static polygon(positions: ArrayLike<number>): Cage {
    assertReady('Cage.polygon');
    const p = Float64Array.from(positions);
    return new Cage(guard('Cage.polygon', () => RawCage.new2(p)), p);
  }

  /** A 3D cage from flat xyz positions and triangle indices (3 per face, 0-based). */
  static mesh(positions: ArrayLike<number>, faces: ArrayLike<number>): Cage {
    assertReady('Cage.mesh');
    const p = Float64Array.from(positions);
    // Uint32Array.from would silently turn NaN, fractions or out-of-range values into other
    // indices: refuse them here, naming the face.
    for (let i = 0; i < faces.length; i++) {
      const v = faces[i];
      if (!Number.isInteger(v) || v < 0 || v > 0xffffffff) {
        throw new CageError(
          'index-out-of-range',
          `Cage.mesh: cage face ${Math.floor(i / 3)} has index ${v}, which is not a vertex index (a whole number from 0)`,
        );
      }
    }
    const f = Uint32Array.from(faces as ArrayLike<number>);
    return new Cage(guard('Cage.mesh', () => RawCage.new3(p, f)), p);
  }

  /** Vertex count. */
  get vertexCount(): number {
    return this.positions.length / this.dim;
  }

  /** Face count (2D: the polygon's edges, 2 indices each; 3D: triangles, 3 indices each). */
  get faceCount(): number {
    const indicesPerFace = this.dim === 2 ? 2 : 3;
    return this.faces.length / indicesPerFace;
  }

  /** 1 for each point (flat, `dim` per point) strictly inside the cage, else 0. */
  inside(points: ArrayLike<number>): Uint8Array {
    const raw = this.live('Cage.inside');
    return guard('Cage.inside', () => raw.inside(Float64Array.from(points)));
  }

  /** @internal */
  live(component: string): RawCage {
    if (!this.raw) throw new SomiglianaError('disposed', `${component}: this Cage was disposed`);
    return this.raw;
  }

  /** Frees the wasm memory. Safe to call twice. */
  dispose(): void {
    this.raw?.free();
    this.raw = null;
  }

  /** Same as `dispose()`. */
  free(): void {
    this.dispose();
  }

  [Symbol.dispose](): void {
    this.dispose();
  }
}
