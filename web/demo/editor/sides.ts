// The timeline's comparison: the two interpolations other than the edited one, drawn left and
// right of the model in view A (a mesh and a cage each, deformed by the editor's worker pool for
// the playhead's time), with the camera framing the three.
import { Box3, BufferGeometry, Float32BufferAttribute, Mesh, MeshStandardMaterial, Vector3 } from 'three';
import { INTERPOLATIONS } from '../../src/index.ts';
import type { Interpolation } from '../../src/index.ts';
import { createCageHelper } from '../../src/three.ts';
import type { CageHelper } from '../../src/three.ts';
import { frameBox } from './display.ts';
import type { Editor } from './editor.ts';
import type { Model } from './models.ts';
import { showError } from './page.ts';
import type { PoseLibrary } from './poselib.ts';

const MODE_NAMES: Record<Interpolation, string> = { linear: 'linear', smooth: 'smooth', similarity: 'similarity' };
const SIDE_COLOURS: Record<Interpolation, number> = { linear: 0x6b8fd6, smooth: 0xb07cc6, similarity: 0xe9804b };

/** One of the other interpolations beside the main view's mesh. */
interface Side {
  mode: Interpolation;
  offset: number;
  mesh: Mesh;
  cage: CageHelper;
}

export class SideBySide {
  private sides: Side[] = [];
  private job = 0;
  /** Resolves when the side meshes show the last requested time. */
  pending: Promise<void> = Promise.resolve();

  constructor(private readonly ed: Editor) {}

  /** Each side's interpolation and its mesh positions without the offset (for the tests). */
  snapshot(): { mode: Interpolation; positions: number[] }[] {
    return this.sides.map((s) => ({
      mode: s.mode,
      positions: Array.from(s.mesh.geometry.getAttribute('position').array as Float32Array, (x, i) => (i % 3 === 0 ? x - s.offset : x)),
    }));
  }

  /** Removes the side meshes and frees them. */
  clear(): void {
    for (const s of this.sides) {
      this.ed.viewA.scene.remove(s.mesh, s.cage);
      s.mesh.geometry.dispose();
      (s.mesh.material as MeshStandardMaterial).dispose();
      s.cage.dispose();
    }
    this.sides = [];
  }

  /** Adds the two interpolations other than `main` beside model `m`, frames the three; returns the legend. */
  show(m: Model, main: Interpolation): string {
    this.clear();
    const box = new Box3().setFromArray(Array.from(m.rest));
    const width = 1.3 * (box.max.x - box.min.x);
    const others = INTERPOLATIONS.filter((x) => x !== main);
    const base = this.ed.viewA.mesh!;
    others.forEach((mode, j) => {
      const g = new BufferGeometry();
      g.setAttribute('position', new Float32BufferAttribute(new Float32Array(m.mesh.positions.length), 3));
      g.setIndex(base.geometry.getIndex());
      const mesh = new Mesh(g, new MeshStandardMaterial({ color: SIDE_COLOURS[mode], roughness: 0.55, metalness: 0.05 }));
      const cage = createCageHelper({ positions: m.rest, faces: m.cage.faces }, { line: SIDE_COLOURS[mode] });
      cage.handles.visible = false;
      this.ed.viewA.scene.add(mesh, cage);
      this.sides.push({ mode, offset: j === 0 ? -width : width, mesh, cage });
    });
    const all = box.clone();
    all.min.x -= width;
    all.max.x += width;
    frameBox(this.ed, all, new Vector3(0, 0.25, 1));
    return `left: ${MODE_NAMES[others[0]]} · centre: ${MODE_NAMES[main]} (edited) · right: ${MODE_NAMES[others[1]]}`;
  }

  /** Deforms the side meshes for time `t` of `library`'s animations (the latest request wins). */
  update(library: PoseLibrary, t: number): void {
    if (!this.sides.length) return;
    const pool = this.ed.precompute.get(this.ed.method);
    if (!pool) return;
    const job = ++this.job;
    const jobs: Promise<void>[] = [];
    for (const s of this.sides) {
      const anim = library.animation(s.mode);
      if (!anim) continue;
      const cage = anim.at(t);
      const shifted = cage.map((x, i) => (i % 3 === 0 ? x + s.offset : x));
      s.cage.setPositions(shifted);
      const p = pool.deform(cage, this.ed.params).then((pos) => {
        if (job !== this.job || !this.sides.includes(s)) return;
        const a = s.mesh.geometry.getAttribute('position') as Float32BufferAttribute;
        const arr = a.array as Float32Array;
        for (let i = 0; i < pos.length; i++) arr[i] = i % 3 === 0 ? pos[i] + s.offset : pos[i];
        a.needsUpdate = true;
        s.mesh.geometry.computeVertexNormals();
        s.mesh.geometry.computeBoundingSphere();
        this.ed.needsRender = true;
      }, showError);
      jobs.push(p);
    }
    this.pending = Promise.all(jobs).then(() => undefined);
  }
}
