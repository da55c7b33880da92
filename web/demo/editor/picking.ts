// Selecting and dragging cage handles in view A: a press on a handle selects it (Shift/Ctrl/Cmd
// toggles) and drags the selection in the plane facing the camera; a press on a handle wins over
// the gizmo; clicking again at the same spot cycles through the handles under the cursor (front
// to back: hidden ones too); Shift-drag on empty space draws a selection box (Alt-drag: a lasso,
// lasso.ts); a click on empty space clears the selection; anything else orbits.
import { Plane, Raycaster, Vector2, Vector3 } from 'three';
import type { Editor } from './editor.ts';
import { ui } from './page.ts';

/** Pick radius of a handle, CSS pixels. */
const HIT_RADIUS = 10;

interface Point {
  x: number;
  y: number;
}

export class Picking {
  private drag: {
    pointerId: number;
    plane: Plane;
    startHit: Vector3;
    starts: Map<number, Vector3>;
    before: Float64Array;
    moved: boolean;
  } | null = null;
  private box: { pointerId: number; x0: number; y0: number; x1: number; y1: number; add: boolean } | null = null;
  private click: Point | null = null;
  /** The last plain click on handles: where, the handles under it (front first), which one it took. */
  private cycle: { x: number; y: number; list: number[]; k: number } | null = null;
  private raycaster = new Raycaster();

  constructor(private readonly editor: Editor) {
    this.bind();
  }

  /** Handle positions in CSS pixels of view A. */
  handleScreen(): Point[] {
    const ed = this.editor;
    const w = ui.canvasA.clientWidth;
    const h = ui.canvasA.clientHeight;
    ed.frameCamera();
    ed.camera.updateMatrixWorld();
    const out: Point[] = [];
    const v = new Vector3();
    const p = ed.cagePos;
    for (let i = 0; i < p.length / 3; i++) {
      v.set(p[3 * i], p[3 * i + 1], p[3 * i + 2]).project(ed.camera);
      out.push({ x: ((v.x + 1) / 2) * w, y: ((1 - v.y) / 2) * h });
    }
    return out;
  }

  private pointer(ev: PointerEvent): Point {
    const r = ui.canvasA.getBoundingClientRect();
    return { x: ev.clientX - r.left, y: ev.clientY - r.top };
  }

  /** The nearest handle to `p` (CSS pixels) within the pick radius, preferring the nearest to the camera on ties. */
  private pick(p: Point): number {
    const ed = this.editor;
    const eye = ed.camera.position;
    let best = -1;
    let bestD = HIT_RADIUS;
    this.handleScreen().forEach((s, i) => {
      const d = Math.hypot(s.x - p.x, s.y - p.y);
      if (d < bestD - 0.5 || (d <= bestD + 0.5 && best >= 0 && ed.vertex(i).distanceTo(eye) < ed.vertex(best).distanceTo(eye))) {
        if (d <= HIT_RADIUS) {
          best = i;
          bestD = Math.min(bestD, d);
        }
      }
    });
    return best;
  }

  /**
   * The handle a press at `p` takes: the `pick`, or, pressed again at the same spot (plain click,
   * no drag in between), the next of the handles within the pick radius, ordered front to back.
   */
  private pickCycling(p: Point, plain: boolean): number {
    const first = this.pick(p);
    if (first < 0 || !plain) {
      this.cycle = null;
      return first;
    }
    const ed = this.editor;
    const eye = ed.camera.position;
    const under: number[] = [];
    this.handleScreen().forEach((s, i) => {
      if (Math.hypot(s.x - p.x, s.y - p.y) <= HIT_RADIUS) under.push(i);
    });
    under.sort((a, b) => ed.vertex(a).distanceTo(eye) - ed.vertex(b).distanceTo(eye));
    const list = [first, ...under.filter((i) => i !== first)];
    const c = this.cycle;
    const same = c && Math.hypot(c.x - p.x, c.y - p.y) < 4 && c.list.length === list.length && c.list.every((i) => list.includes(i));
    const k = same ? (c.k + 1) % c.list.length : 0;
    this.cycle = { x: p.x, y: p.y, list: same ? c.list : list, k };
    return this.cycle.list[k];
  }

  private ray(p: Point): Raycaster {
    const ndc = new Vector2((p.x / ui.canvasA.clientWidth) * 2 - 1, 1 - (p.y / ui.canvasA.clientHeight) * 2);
    this.raycaster.setFromCamera(ndc, this.editor.camera);
    return this.raycaster;
  }

  private drawBox(): void {
    const b = this.box;
    if (!b) return;
    const r = ui.canvasA.getBoundingClientRect();
    Object.assign(ui.box.style, {
      left: `${r.left + Math.min(b.x0, b.x1)}px`,
      top: `${r.top + Math.min(b.y0, b.y1)}px`,
      width: `${Math.abs(b.x1 - b.x0)}px`,
      height: `${Math.abs(b.y1 - b.y0)}px`,
    });
    ui.box.hidden = false;
  }

  /** A press on a handle selects it and starts a drag of the selection. */
  private pressHandle(ev: PointerEvent, p: Point, hit: number): void {
    const ed = this.editor;
    if (ev.shiftKey || ev.ctrlKey || ev.metaKey) {
      const next = new Set(ed.selection);
      if (next.has(hit)) next.delete(hit);
      else next.add(hit);
      ed.setSelection(next);
    } else if (!ed.selection.has(hit)) {
      ed.setSelection([hit]);
    }
    if (ed.selection.has(hit)) {
      const origin = ed.vertex(hit);
      const normal = ed.camera.getWorldDirection(new Vector3());
      const plane = new Plane().setFromNormalAndCoplanarPoint(normal, origin);
      const startHit = this.ray(p).ray.intersectPlane(plane, new Vector3()) ?? origin;
      const starts = new Map<number, Vector3>();
      for (const i of ed.selection) starts.set(i, ed.vertex(i));
      this.drag = { pointerId: ev.pointerId, plane, startHit, starts, before: Float64Array.from(ed.cagePos), moved: false };
      ui.canvasA.setPointerCapture(ev.pointerId);
      ui.canvasA.classList.add('dragging');
    }
  }

  private bind(): void {
    const ed = this.editor;
    const canvas = ui.canvasA;
    // Capture phase: this runs before TransformControls and OrbitControls, and leaves the event
    // to the gizmo when the gizmo is hovered.
    canvas.addEventListener(
      'pointerdown',
      (ev) => {
        if (ev.button !== 0 || !ed.model) return;
        const p = this.pointer(ev);
        const plain = !(ev.shiftKey || ev.ctrlKey || ev.metaKey || ev.altKey);
        const hit = ed.tools.settings.hideCage ? -1 : this.pickCycling(p, plain);
        // A press that starts on a handle is the handle's, even inside the gizmo.
        if (hit < 0 && ed.gizmo.hovered) return;
        if (hit >= 0) {
          this.pressHandle(ev, p, hit);
          ev.stopImmediatePropagation();
          ev.preventDefault();
        } else if (ev.shiftKey && !ev.altKey) {
          this.box = { pointerId: ev.pointerId, x0: p.x, y0: p.y, x1: p.x, y1: p.y, add: true };
          canvas.setPointerCapture(ev.pointerId);
          this.drawBox();
          ev.stopImmediatePropagation();
          ev.preventDefault();
        } else {
          this.click = p; // orbit, or a click on empty space that clears the selection
        }
      },
      { capture: true },
    );
    canvas.addEventListener('pointermove', (ev) => {
      const p = this.pointer(ev);
      if (this.drag && ev.pointerId === this.drag.pointerId) {
        const at = this.ray(p).ray.intersectPlane(this.drag.plane, new Vector3());
        if (!at) return;
        const delta = at.sub(this.drag.startHit);
        for (const [i, start] of this.drag.starts) ed.setVertex(i, start.clone().add(delta));
        this.drag.moved = true;
        this.cycle = null;
        ed.tools.follow(this.drag.before);
        ed.gizmo.place();
        ed.cageMoved();
      } else if (this.box && ev.pointerId === this.box.pointerId) {
        this.box.x1 = p.x;
        this.box.y1 = p.y;
        this.drawBox();
      } else if (!ev.buttons) {
        canvas.classList.toggle('over-handle', this.pick(p) >= 0);
      }
    });
    const end = (ev: PointerEvent): void => {
      if (this.drag && ev.pointerId === this.drag.pointerId) {
        const before = this.drag.before;
        this.drag = null;
        canvas.classList.remove('dragging');
        ed.commit(before);
      } else if (this.box && ev.pointerId === this.box.pointerId) {
        const b = this.box;
        this.box = null;
        ui.box.hidden = true;
        const [x0, x1] = [Math.min(b.x0, b.x1), Math.max(b.x0, b.x1)];
        const [y0, y1] = [Math.min(b.y0, b.y1), Math.max(b.y0, b.y1)];
        const inBox: number[] = [];
        this.handleScreen().forEach((s, i) => {
          if (s.x >= x0 && s.x <= x1 && s.y >= y0 && s.y <= y1) inBox.push(i);
        });
        ed.setSelection(b.add ? [...ed.selection, ...inBox] : inBox);
      } else if (this.click && ev.type === 'pointerup') {
        const p = this.pointer(ev);
        if (Math.hypot(p.x - this.click.x, p.y - this.click.y) < 4 && !ed.gizmo.dragging) ed.setSelection([]);
      }
      this.click = null;
      if (canvas.hasPointerCapture(ev.pointerId)) canvas.releasePointerCapture(ev.pointerId);
    };
    canvas.addEventListener('pointerup', end);
    canvas.addEventListener('pointercancel', end);
  }
}
