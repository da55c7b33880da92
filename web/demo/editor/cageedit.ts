// The cage edit mode: the rest cage is edited before binding (the mesh stays at rest). Handles
// and the gizmo move rest vertices; selected faces are subdivided, a selected edge collapsed,
// the whole cage replaced by a box (or an automatic cage). Every edit is validated at the next
// frame with the library's `Cage.mesh` and the inside test; the faces at fault are drawn in red
// and the message (1-based numbers) shows in #cage-status. Binding (the precompute) starts only
// from a valid cage. Outside the mode, a pose whose cage is no valid cage (it self-intersects,
// say) is allowed and shown as a warning, its faces in amber.
import { CageError, SomiglianaError } from '../../src/index.ts';
import { checkCage, checkPose, pointsOutside } from './cagecheck.ts';
import type { CageOrigin, CageProblem } from './cagecheck.ts';
import type { Editor } from './editor.ts';
import { History } from './history.ts';
import { boxCage } from './io.ts';
import type { MeshArrays } from './io.ts';
import { customModel } from './models.ts';
import type { Model } from './models.ts';
import { notice, showError, ui } from './page.ts';

interface Snapshot {
  positions: Float64Array;
  faces: Uint32Array;
}

const AMBER = 0xf0a020;

/** The key of the undirected edge a–b. */
const edgeKey = (a: number, b: number): string => (a < b ? `${a},${b}` : `${b},${a}`);

/**
 * The selected faces (all three vertices selected) split in four at their edge midpoints; a
 * neighbour sharing a split edge is split in two so that the cage stays closed.
 * Returns the new cage and the selection with the new vertices, or null when no face is selected.
 */
export function subdivide(positions: Float64Array, faces: Uint32Array, selected: Set<number>): (Snapshot & { selection: number[] }) | null {
  const split = new Set<string>();
  let any = false;
  for (let f = 0; f < faces.length; f += 3) {
    const [a, b, c] = [faces[f], faces[f + 1], faces[f + 2]];
    if (!(selected.has(a) && selected.has(b) && selected.has(c))) continue;
    any = true;
    split.add(edgeKey(a, b)).add(edgeKey(b, c)).add(edgeKey(c, a));
  }
  if (!any) return null;
  const pos = Array.from(positions);
  const mid = new Map<string, number>();
  const at = (a: number, b: number): number => {
    const key = edgeKey(a, b);
    if (!split.has(key)) return -1;
    let m = mid.get(key);
    if (m === undefined) {
      m = pos.length / 3;
      mid.set(key, m);
      for (let k = 0; k < 3; k++) pos.push((positions[3 * a + k] + positions[3 * b + k]) / 2);
    }
    return m;
  };
  const out: number[] = [];
  for (let f = 0; f < faces.length; f += 3) {
    const v = [faces[f], faces[f + 1], faces[f + 2]];
    const m = [at(v[0], v[1]), at(v[1], v[2]), at(v[2], v[0])];
    const n = m.filter((x) => x >= 0).length;
    if (n === 0) out.push(...v);
    else if (n === 3) out.push(v[0], m[0], m[2], m[0], v[1], m[1], m[2], m[1], v[2], m[0], m[1], m[2]);
    else {
      // One split edge (two would put all three vertices in the selection, and the face with
      // them): rotate it to v0–v1 and cut the face in two.
      let r = 0;
      while (m[r] < 0) r++;
      const [p, q, s] = [v[r], v[(r + 1) % 3], v[(r + 2) % 3]];
      out.push(p, m[r], s, m[r], q, s);
    }
  }
  return { positions: Float64Array.from(pos), faces: Uint32Array.from(out), selection: [...selected, ...mid.values()] };
}

/** The edge `a`–`b` collapsed to its midpoint (`b` removed, later vertices renumbered); null when it is no edge. */
export function collapse(positions: Float64Array, faces: Uint32Array, a: number, b: number): (Snapshot & { vertex: number }) | null {
  let shared = 0;
  for (let f = 0; f < faces.length; f += 3) {
    const t = [faces[f], faces[f + 1], faces[f + 2]];
    if (t.includes(a) && t.includes(b)) shared++;
  }
  if (shared === 0) return null;
  const renumber = (v: number): number => {
    const w = v === b ? a : v;
    return w > b ? w - 1 : w;
  };
  const out: number[] = [];
  for (let f = 0; f < faces.length; f += 3) {
    const t = [faces[f], faces[f + 1], faces[f + 2]];
    if (t.includes(a) && t.includes(b)) continue;
    out.push(...t.map(renumber));
  }
  const pos: number[] = [];
  for (let v = 0; v < positions.length / 3; v++) {
    if (v === b) continue;
    const p = Array.from(positions.subarray(3 * v, 3 * v + 3));
    if (v === a) for (let k = 0; k < 3; k++) p[k] = (positions[3 * a + k] + positions[3 * b + k]) / 2;
    pos.push(...p);
  }
  return { positions: Float64Array.from(pos), faces: Uint32Array.from(out), vertex: renumber(a) };
}

export class CageEdit {
  active = false;
  /** The edited cage's faces (its positions are the editor's `cagePos`). */
  faces: Uint32Array = new Uint32Array(0);
  /** The rest cage was edited since the mode began. */
  changed = false;
  /** The faces changed (numbers no longer those of the cage's file). */
  private retopo = false;
  problem: CageProblem | null = null;
  readonly history = new History<Snapshot>((s) => ({ positions: s.positions.slice(), faces: s.faces.slice() }));
  private due = false;

  constructor(private readonly ed: Editor) {}

  /** How messages name the edited cage. */
  get origin(): CageOrigin {
    const m = this.ed.model!;
    if (this.retopo) return { name: 'the edited cage (numbered as in its OBJ export)' };
    return m.source.kind === 'edited' ? m.origin : { name: `the edited cage (from ${m.origin.name})`, faceRecord: m.origin.faceRecord };
  }

  /** Starts editing the rest cage: the pose is set aside, the mesh shown at rest. */
  enter(): void {
    const ed = this.ed;
    const m = ed.model;
    if (!m || this.active) return;
    if (ed.compare) void ed.setCompare(null);
    this.active = true;
    this.changed = this.retopo = false;
    this.history.clear();
    this.faces = m.cage.faces.slice();
    ed.cagePos = m.rest.slice();
    ed.viewA.target?.reset();
    this.showCage();
    ed.setSelection([]);
    this.validate();
    ed.panel?.showEditMode(true);
    notice('Cage edit: drag handles to move rest vertices; subdivide faces, collapse an edge, or make a new cage; then bind.', 6000);
  }

  /** Leaves without binding (a new model was opened). */
  reset(): void {
    this.active = false;
    this.problem = null;
    this.showStatus();
    this.ed.panel?.showEditMode(false);
  }

  /**
   * Binds the mesh to the edited cage (the precompute); refuses with the problem, staying in the
   * mode, while the cage is invalid. Without changes the old binding is kept.
   */
  async bind(): Promise<boolean> {
    const ed = this.ed;
    const m = ed.model;
    if (!m || !this.active) return true;
    this.validate();
    if (this.problem) {
      const { code, message } = this.problem;
      showError(code === 'points-outside' ? new SomiglianaError(code, `Binding needs a valid cage. ${message}`) : new CageError(code, `Binding needs a valid cage. ${message}`));
      return false;
    }
    if (!this.changed) {
      this.reset();
      ed.cagePos = m.rest.slice();
      this.showCage();
      ed.setSelection([]);
      ed.requestDeform();
      return true;
    }
    const origin = this.origin;
    const model: Model = customModel(m.title, m.mesh, { positions: ed.cagePos, faces: this.faces }, { up: m.up, origin, source: { kind: 'edited' } });
    model.id = m.id.startsWith('custom:') ? m.id : `custom:${m.title}`;
    for (const [name, p] of Object.entries(m.poses)) if (p.length === model.rest.length) model.poses[name] = p;
    await ed.setModel(model);
    ed.persist(model);
    return true;
  }

  /** A finished move of rest vertices (`before`: the positions before it): one undo step. */
  commit(before: Float64Array): void {
    if (before.length === this.ed.cagePos.length && before.every((x, i) => x === this.ed.cagePos[i])) return;
    this.history.push({ positions: before, faces: this.faces });
    this.changed = true;
  }

  /** Rest vertices moved: validate at the next frame (once per frame while dragging). */
  moved(): void {
    if (this.due) return;
    this.due = true;
    requestAnimationFrame(() => {
      this.due = false;
      if (this.active) this.validate();
    });
  }

  /** `Cage.mesh` and the inside test on the edited cage; draws the faces at fault in red. */
  validate(): void {
    const ed = this.ed;
    const m = ed.model!;
    const r = checkCage(ed.cagePos, this.faces, this.origin);
    if ('cage' in r) {
      this.problem = pointsOutside(r.cage, m.mesh, m.title);
      r.cage.dispose();
    } else this.problem = r.problem;
    for (const v of [ed.viewA, ed.viewB]) v?.setMarks(ed.cagePos, this.faces, this.problem?.faces ?? []);
    this.showStatus();
    ed.needsRender = true;
  }

  /** A pose that is no valid cage (self-intersecting, say): a warning, its faces in amber. */
  checkPose(): void {
    const ed = this.ed;
    const m = ed.model;
    if (!m || this.active) return;
    const p = checkPose(ed.cagePos, m.cage.faces, { name: 'the deformed cage', faceRecord: m.origin.faceRecord });
    this.problem = p;
    for (const v of [ed.viewA, ed.viewB]) v?.setMarks(ed.cagePos, m.cage.faces, p?.faces ?? [], AMBER);
    this.showStatus();
    ed.needsRender = true;
  }

  private showStatus(): void {
    const p = this.problem;
    const el = ui.cageStatus;
    el.classList.toggle('invalid', this.active && p !== null);
    el.classList.toggle('warning', !this.active && p !== null);
    if (this.active) {
      const n = this.ed.cagePos.length / 3;
      el.textContent = p
        ? `Invalid cage, binding blocked [${p.code}]: ${p.message}`
        : `Cage edit: valid cage, ${n} vertices, ${this.faces.length / 3} faces. Bind to deform with it.`;
    } else if (p) {
      el.textContent = `Warning [${p.code}]: ${p.message}. The deformation is still defined.`;
    }
    el.hidden = !this.active && p === null;
  }

  private showCage(): void {
    const ed = this.ed;
    const faces = this.active ? this.faces : ed.model!.cage.faces;
    for (const v of [ed.viewA, ed.viewB]) v?.setCage({ positions: ed.cagePos, faces });
    ed.cageMoved();
  }

  /** Replaces the edited cage (one undo step) and selects `selection`. */
  private replace(next: Snapshot, selection: number[] = []): void {
    const ed = this.ed;
    this.history.push({ positions: ed.cagePos, faces: this.faces });
    this.changed = this.retopo = true;
    ed.cagePos = next.positions;
    this.faces = next.faces;
    this.showCage();
    ed.setSelection(selection);
    this.validate();
  }

  subdivideSelection(): void {
    const r = subdivide(this.ed.cagePos, this.faces, this.ed.selection);
    if (!r) return notice('Select the three vertices of a face (or more faces) to subdivide them.', 4000);
    this.replace(r, r.selection);
  }

  collapseSelection(): void {
    const sel = [...this.ed.selection];
    const r = sel.length === 2 ? collapse(this.ed.cagePos, this.faces, Math.min(...sel), Math.max(...sel)) : null;
    if (!r) return notice('Select the two vertices of one cage edge to collapse it.', 4000);
    this.replace(r, [r.vertex]);
  }

  /** Deletes the cage and makes a new one: a box, or given arrays (the automatic cage). */
  remake(cage?: MeshArrays): void {
    const c = cage ?? boxCage(this.ed.model!.mesh.positions);
    this.replace({ positions: c.positions, faces: c.faces });
  }

  undo(): void {
    this.restore(this.history.undo({ positions: this.ed.cagePos, faces: this.faces }));
  }

  redo(): void {
    this.restore(this.history.redo({ positions: this.ed.cagePos, faces: this.faces }));
  }

  private restore(s: Snapshot | null): void {
    if (!s) return notice('Nothing to undo or redo in the cage edit.', 1500);
    this.ed.cagePos = s.positions;
    this.faces = s.faces;
    this.changed = true;
    this.retopo ||= s.faces.length !== this.ed.model!.cage.faces.length;
    this.showCage();
    this.ed.setSelection([]);
    this.validate();
  }
}
