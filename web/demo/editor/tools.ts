// The cage tools that users of Blender's and Maya's cage editing expect: proportional (soft)
// selection with a radius, X-mirror editing, the pivot of rotations and scales (selection centre,
// individual groups, the 3D cursor), numeric entry of a transform, arrow-key nudges, and hiding
// the cage or the mesh, or seeing through the mesh (x-ray). Every move of the selection (a handle
// drag, the gizmo, a key, the numeric entry) ends in `follow`, which moves the mirrored and the
// softly selected vertices with it, as part of the same undo step.
import { AxesHelper, Euler, Matrix4, MeshStandardMaterial, Raycaster, Vector2, Vector3 } from 'three';
import type GUI from 'lil-gui';
import type { Editor } from './editor.ts';
import { Influence } from './influence.ts';
import { bindLasso } from './lasso.ts';
import { notice } from './page.ts';

export type Pivot = 'centre' | 'individual' | 'cursor';

/** The smooth falloff of soft selection (Blender's "smooth"): 1 at distance 0, 0 at the radius. */
export function falloff(d: number, radius: number): number {
  if (radius <= 0 || d >= radius) return 0;
  const t = 1 - d / radius;
  return t * t * (3 - 2 * t);
}

export class Tools {
  /** Soft selection radius as a share of the rest cage's diagonal (0: off). */
  readonly settings = { soft: 0, mirror: false, pivot: 'centre' as Pivot, hideCage: false, hideMesh: false, xray: false };
  /** The numeric transform: a move, a rotation (degrees, xyz order) and a uniform scale about the pivot. */
  readonly numeric = { x: 0, y: 0, z: 0, rx: 0, ry: 0, rz: 0, scale: 1 };
  readonly cursor = new Vector3();
  readonly influence: Influence;
  private cursorMark: AxesHelper | null = null;
  /** Soft weights for one move: the `before` pose they were computed from. */
  private weights: { before: Float64Array; key: string; list: { k: number; from: number; w: number }[] } | null = null;
  private partners: Int32Array | null = null;
  private partnersOf: Float64Array | null = null;
  /** The handles show soft weights (cleared when the radius or the selection goes). */
  private tinted = false;

  constructor(private readonly ed: Editor) {
    this.influence = new Influence(ed);
    bindLasso(ed);
    this.bindKeys();
    // Shift+right-click on the mesh puts the 3D cursor there (as Blender's).
    ed.viewA.canvas.addEventListener('contextmenu', (ev) => {
      if (!ev.shiftKey || !ed.viewA.mesh) return;
      ev.preventDefault();
      const r = ed.viewA.canvas.getBoundingClientRect();
      const ndc = new Vector2(((ev.clientX - r.left) / r.width) * 2 - 1, 1 - ((ev.clientY - r.top) / r.height) * 2);
      ed.frameCamera();
      const hit = new Raycaster();
      hit.setFromCamera(ndc, ed.camera);
      const at = hit.intersectObject(ed.viewA.mesh, false)[0];
      if (at) this.setCursor(at.point);
      else notice('Shift+right-click on the mesh to put the 3D cursor there.', 3000);
    });
  }

  private faces(): ArrayLike<number> {
    return this.ed.edit.active ? this.ed.edit.faces : (this.ed.model?.cage.faces ?? []);
  }

  /** The rest cage's diagonal (the scale of soft radii and nudges). */
  size(): number {
    const p = this.ed.model?.rest ?? this.ed.cagePos;
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < p.length; i++) {
      lo[i % 3] = Math.min(lo[i % 3], p[i]);
      hi[i % 3] = Math.max(hi[i % 3], p[i]);
    }
    return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
  }

  /**
   * For each vertex, its mirror image across the x = centre plane of the rest cage (-1: none);
   * in the cage edit mode, of `edited` (the edited cage before the move).
   */
  mirrorPartners(edited?: Float64Array): Int32Array {
    const rest = this.ed.edit.active ? (edited ?? this.ed.cagePos) : (this.ed.model?.rest ?? this.ed.cagePos);
    if (this.partners && this.partnersOf === rest && this.partners.length === rest.length / 3) return this.partners;
    const n = rest.length / 3;
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 0; i < n; i++) {
      lo = Math.min(lo, rest[3 * i]);
      hi = Math.max(hi, rest[3 * i]);
    }
    const cx = (lo + hi) / 2;
    const tol = 1e-4 * this.size();
    const out = new Int32Array(n).fill(-1);
    for (let i = 0; i < n; i++) {
      const mx = 2 * cx - rest[3 * i];
      for (let j = 0; j < n; j++) {
        if (Math.abs(rest[3 * j] - mx) < tol && Math.abs(rest[3 * j + 1] - rest[3 * i + 1]) < tol && Math.abs(rest[3 * j + 2] - rest[3 * i + 2]) < tol) {
          out[i] = j;
          break;
        }
      }
    }
    this.partners = out;
    this.partnersOf = rest;
    return out;
  }

  /**
   * The selection moved from `before` to the current pose: the X-mirror partners of the moved
   * vertices move mirrored, then the unselected vertices within the soft radius of a moved one
   * move with it, weighted by `falloff` of their rest distance.
   */
  follow(before: Float64Array): void {
    const ed = this.ed;
    const p = ed.cagePos;
    const moved = new Set(ed.selection);
    if (this.settings.mirror) {
      const partner = this.mirrorPartners(before);
      for (const i of ed.selection) {
        const j = partner[i];
        if (j < 0 || j === i || ed.selection.has(j)) continue;
        p[3 * j] = before[3 * j] - (p[3 * i] - before[3 * i]);
        p[3 * j + 1] = before[3 * j + 1] + (p[3 * i + 1] - before[3 * i + 1]);
        p[3 * j + 2] = before[3 * j + 2] + (p[3 * i + 2] - before[3 * i + 2]);
        moved.add(j);
      }
    }
    const radius = this.settings.soft * this.size();
    if (radius <= 0) return;
    const key = `${radius}:${[...moved].sort((a, b) => a - b).join(',')}`;
    if (!this.weights || this.weights.before !== before || this.weights.key !== key) {
      const list: { k: number; from: number; w: number }[] = [];
      for (let k = 0; k < p.length / 3; k++) {
        if (moved.has(k)) continue;
        let best = Infinity;
        let from = -1;
        for (const i of moved) {
          const d = Math.hypot(before[3 * k] - before[3 * i], before[3 * k + 1] - before[3 * i + 1], before[3 * k + 2] - before[3 * i + 2]);
          if (d < best) [best, from] = [d, i];
        }
        const w = falloff(best, radius);
        if (w > 0) list.push({ k, from, w });
      }
      this.weights = { before, key, list };
    }
    for (const { k, from, w } of this.weights.list) {
      for (let c = 0; c < 3; c++) p[3 * k + c] = before[3 * k + c] + w * (p[3 * from + c] - before[3 * from + c]);
    }
  }

  /** Where the gizmo sits and what it turns about: the 3D cursor, or the selection's centre. */
  pivotPoint(): Vector3 {
    if (this.settings.pivot === 'cursor') return this.cursor.clone();
    const c = new Vector3();
    for (const i of this.ed.selection) c.add(this.ed.vertex(i));
    return c.divideScalar(Math.max(1, this.ed.selection.size));
  }

  /** The selected vertices in groups connected by cage edges, each with its centre (for 'individual'). */
  private groupCentres(): Map<number, Vector3> {
    const sel = this.ed.selection;
    const parent = new Map<number, number>();
    for (const i of sel) parent.set(i, i);
    const find = (i: number): number => {
      while (parent.get(i) !== i) i = parent.get(i)!;
      return i;
    };
    const f = this.faces();
    for (let t = 0; t + 2 < f.length; t += 3) {
      for (const [a, b] of [[f[t], f[t + 1]], [f[t + 1], f[t + 2]], [f[t + 2], f[t]]]) {
        if (sel.has(a) && sel.has(b)) parent.set(find(a), find(b));
      }
    }
    const sums = new Map<number, { c: Vector3; n: number }>();
    for (const i of sel) {
      const r = find(i);
      const s = sums.get(r) ?? { c: new Vector3(), n: 0 };
      s.c.add(this.ed.vertex(i));
      s.n++;
      sums.set(r, s);
    }
    const out = new Map<number, Vector3>();
    for (const i of sel) {
      const s = sums.get(find(i))!;
      out.set(i, s.c.clone().divideScalar(s.n));
    }
    return out;
  }

  /**
   * Returns where the selection's points go under `m` (a transform made about `origin`, the
   * pivot at its start): `m` itself, or with 'individual' the same rotation and scale about each
   * connected group's centre (and the pivot's move).
   */
  mapper(origin: Vector3): (i: number, start: Vector3, m: Matrix4) => Vector3 {
    if (this.settings.pivot !== 'individual') return (_i, start, m) => start.clone().applyMatrix4(m);
    const centres = this.groupCentres();
    return (i, start, m) => {
      const c = centres.get(i) ?? origin;
      // m(start) − m(c) + c + (m(origin) − origin): the linear part about c, then the pivot's move.
      const out = start.clone().applyMatrix4(m).sub(c.clone().applyMatrix4(m)).add(c);
      return out.add(origin.clone().applyMatrix4(m).sub(origin));
    };
  }

  /** Applies `m` (made about the pivot) to the selection: one undo step with mirror and soft selection. */
  transformSelection(m: Matrix4): void {
    const ed = this.ed;
    if (ed.selection.size === 0) return notice('Select cage vertices first (click, Shift-click, Shift-drag or Alt-drag).', 3000);
    const before = Float64Array.from(ed.cagePos);
    const map = this.mapper(this.pivotPoint());
    for (const i of ed.selection) ed.setVertex(i, map(i, ed.vertex(i), m));
    this.follow(before);
    ed.cageMoved();
    ed.commit(before);
  }

  /** The numeric entry's transform about the pivot: scale, then rotate, then move. */
  applyNumeric(): void {
    const n = this.numeric;
    const p = this.pivotPoint();
    const deg = Math.PI / 180;
    const linear = new Matrix4().makeRotationFromEuler(new Euler(n.rx * deg, n.ry * deg, n.rz * deg, 'XYZ')).multiply(new Matrix4().makeScale(n.scale, n.scale, n.scale));
    const m = new Matrix4().makeTranslation(p.x + n.x, p.y + n.y, p.z + n.z).multiply(linear).multiply(new Matrix4().makeTranslation(-p.x, -p.y, -p.z));
    this.transformSelection(m);
  }

  /** Moves the selection in the view's plane by (dx, dy) hundredths of the cage's size. */
  nudge(dx: number, dy: number): void {
    const cam = this.ed.camera;
    cam.updateMatrixWorld();
    const right = new Vector3().setFromMatrixColumn(cam.matrixWorld, 0);
    const up = new Vector3().setFromMatrixColumn(cam.matrixWorld, 1);
    const d = right.multiplyScalar(dx).add(up.multiplyScalar(dy)).multiplyScalar(0.01 * this.size());
    this.transformSelection(new Matrix4().makeTranslation(d.x, d.y, d.z));
  }

  /** Arrow keys nudge the selection (Shift: ten times as far), from the view or with nothing focused. */
  private bindKeys(): void {
    window.addEventListener('keydown', (ev) => {
      const dir: Record<string, [number, number]> = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
      const d = dir[ev.key];
      const t = ev.target;
      if (!d || ev.ctrlKey || ev.metaKey || ev.altKey || (t !== document.body && t !== this.ed.viewA.canvas)) return;
      if (this.ed.selection.size === 0) return;
      ev.preventDefault();
      const step = ev.shiftKey ? 10 : 1;
      this.nudge(d[0] * step, d[1] * step);
    });
  }

  setCursor(at: Vector3): void {
    this.cursor.copy(at);
    this.showCursor();
  }

  private showCursor(): void {
    const view = this.ed.viewA;
    if (!this.cursorMark) {
      this.cursorMark = new AxesHelper(1);
      this.cursorMark.name = 'cursor';
      (this.cursorMark.material as { depthTest: boolean }).depthTest = false;
      this.cursorMark.renderOrder = 10;
    }
    if (this.cursorMark.parent !== view.scene) view.scene.add(this.cursorMark);
    this.cursorMark.position.copy(this.cursor);
    this.cursorMark.scale.setScalar(0.08 * this.size());
    this.cursorMark.visible = this.settings.pivot === 'cursor';
    this.ed.gizmo.place();
    this.ed.needsRender = true;
  }

  /** Before each frame: what is hidden, the x-ray, the influence colours. */
  beforeRender(): void {
    const s = this.settings;
    for (const v of [this.ed.viewA, this.ed.viewB]) {
      if (!v) continue;
      if (v.cage) v.cage.visible = !s.hideCage;
      if (v.mesh) {
        v.mesh.visible = !s.hideMesh;
        const m = v.mesh.material as MeshStandardMaterial;
        if (m.transparent !== s.xray) {
          m.transparent = s.xray;
          m.opacity = s.xray ? 0.3 : 1;
          m.depthWrite = !s.xray;
          m.needsUpdate = true;
        }
      }
    }
    if (this.cursorMark) this.cursorMark.visible = s.pivot === 'cursor';
    this.tintSoft();
    this.influence.beforeRender();
  }

  /** Blends the handles within the soft radius toward the selection's colour by their weight (as Maya shows it). */
  private tintSoft(): void {
    const ed = this.ed;
    const radius = this.settings.soft * this.size();
    const on = radius > 0 && ed.selection.size > 0;
    if (!on && !this.tinted) return;
    this.tinted = on;
    for (const v of [ed.viewA, ed.viewB]) {
      const helper = v?.cage;
      if (!helper) continue;
      helper.setSelected(ed.selection);
      if (!on) continue;
      const attr = helper.handles.geometry.getAttribute('color');
      // As the helper writes its colours: the hex bytes over 255.
      const rgb = (hex: number): number[] => [((hex >> 16) & 255) / 255, ((hex >> 8) & 255) / 255, (hex & 255) / 255];
      const base = rgb(helper.colours.handle);
      const sel = rgb(helper.colours.selected);
      const p = ed.cagePos;
      for (let k = 0; k < p.length / 3; k++) {
        if (ed.selection.has(k)) continue;
        let d = Infinity;
        for (const i of ed.selection) d = Math.min(d, Math.hypot(p[3 * k] - p[3 * i], p[3 * k + 1] - p[3 * i + 1], p[3 * k + 2] - p[3 * i + 2]));
        const w = falloff(d, radius);
        if (w > 0) attr.setXYZ(k, base[0] + w * (sel[0] - base[0]), base[1] + w * (sel[1] - base[1]), base[2] + w * (sel[2] - base[2]));
      }
      attr.needsUpdate = true;
    }
  }

  /** The Tools folder of the panel. */
  addPanel(gui: GUI): void {
    const ed = this.ed;
    const redraw = (): void => {
      ed.gizmo.place();
      ed.needsRender = true;
    };
    const f = gui.addFolder('Tools');
    // Shown after the Selection folder, where the selection's tools are looked for.
    gui.folders.find((g) => g._title === 'Selection')?.domElement.after(f.domElement);
    f.add(this.settings, 'soft', 0, 1, 0.01).name('soft selection radius').onChange(redraw);
    f.add(this.settings, 'mirror').name('X-mirror');
    f.add(this.settings, 'pivot', { 'selection centre': 'centre', 'individual groups': 'individual', '3D cursor': 'cursor' }).name('pivot').onChange(() => this.showCursor());
    const cursor = {
      toSelection: () => this.setCursor(ed.selection.size ? this.pivotCentre() : this.cursor),
      toCentre: () => this.setCursor(this.cageCentre()),
    };
    f.add(cursor, 'toSelection').name('cursor to selection');
    f.add(cursor, 'toCentre').name('cursor to cage centre');
    const t = f.addFolder('Transform (numeric)');
    for (const k of ['x', 'y', 'z'] as const) t.add(this.numeric, k).name(`move ${k}`);
    for (const k of ['rx', 'ry', 'rz'] as const) t.add(this.numeric, k).name(`rotate ${k.slice(1)} (°)`);
    t.add(this.numeric, 'scale').name('scale');
    const act = {
      apply: () => this.applyNumeric(),
      clear: () => {
        Object.assign(this.numeric, { x: 0, y: 0, z: 0, rx: 0, ry: 0, rz: 0, scale: 1 });
        for (const c of t.controllers) c.updateDisplay();
      },
    };
    t.add(act, 'apply').name('apply to selection');
    t.add(act, 'clear').name('clear the fields');
    t.close();
    const v = f.addFolder('Show');
    v.add(this.settings, 'hideCage').name('hide cage').onChange(redraw);
    v.add(this.settings, 'hideMesh').name('hide mesh').onChange(redraw);
    v.add(this.settings, 'xray').name('x-ray').onChange(redraw);
    v.add(this.influence, 'on').name('influence of the selected vertex').onChange(() => this.influence.changed());
    f.close();
    this.setCursor(this.cageCentre());
  }

  private pivotCentre(): Vector3 {
    const c = new Vector3();
    for (const i of this.ed.selection) c.add(this.ed.vertex(i));
    return c.divideScalar(Math.max(1, this.ed.selection.size));
  }

  private cageCentre(): Vector3 {
    const p = this.ed.cagePos;
    const c = new Vector3();
    for (let i = 0; i < p.length; i += 3) c.add(new Vector3(p[i], p[i + 1], p[i + 2]));
    return c.divideScalar(Math.max(1, p.length / 3));
  }
}
