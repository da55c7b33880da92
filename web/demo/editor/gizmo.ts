// The gizmo: three's TransformControls on a pivot at the selection's centroid (or the 3D cursor: tools.ts). Dragging it
// translates, rotates or scales the selected cage vertices about the pivot, as one undo step.
import { Matrix4, Object3D, Vector3 } from 'three';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';
import type { Editor } from './editor.ts';
import { ui } from './page.ts';

export type GizmoMode = 'translate' | 'rotate' | 'scale';

/** A rotation about a world axis through the pivot (radians), or a scale about the pivot. */
export type GizmoStep = { rotate: ['x' | 'y' | 'z', number] } | { scale: number | [number, number, number] };

export class Gizmo {
  readonly transform: TransformControls;
  readonly pivot = new Object3D();
  /** The drag in progress: the cage before it, and the selection's positions relative to the pivot. */
  private drag: { before: Float64Array; inverse: Matrix4; starts: Map<number, Vector3>; map: (i: number, start: Vector3, m: Matrix4) => Vector3 } | null = null;

  constructor(private readonly editor: Editor) {
    const view = editor.viewA;
    this.transform = new TransformControls(editor.camera, ui.canvasA);
    this.transform.setSize(0.8);
    view.scene.add(this.pivot);
    view.scene.add(this.transform.getHelper());
    this.bind();
  }

  /** True when the pointer is over one of the gizmo's handles (the gizmo takes the press). */
  get hovered(): boolean {
    return this.transform.object !== undefined && this.transform.axis !== null;
  }

  get dragging(): boolean {
    return this.transform.dragging;
  }

  setMode(mode: GizmoMode): void {
    this.transform.setMode(mode);
  }

  /** Puts the gizmo at the selection's centroid (no rotation, unit scale), or hides it. */
  place(): void {
    const ed = this.editor;
    ed.needsRender = true;
    if (ed.selection.size === 0) {
      this.transform.detach();
      return;
    }
    this.pivot.position.copy(ed.tools.pivotPoint());
    this.pivot.quaternion.identity();
    this.pivot.scale.set(1, 1, 1);
    this.pivot.updateMatrixWorld();
    if (this.transform.object !== this.pivot) this.transform.attach(this.pivot);
  }

  /** Where the gizmo is, CSS pixels of view A (null when hidden). */
  screen(): { x: number; y: number } | null {
    if (!this.transform.object) return null;
    const v = this.pivot.getWorldPosition(new Vector3()).project(this.editor.camera);
    return { x: ((v.x + 1) / 2) * ui.canvasA.clientWidth, y: ((1 - v.y) / 2) * ui.canvasA.clientHeight };
  }

  /**
   * A test hook for the rotate and scale gizmo, whose handles are impractical to drag from a
   * test: the events of one TransformControls drag (mouseDown, the pivot rotated or scaled as the
   * gizmo would, objectChange, mouseUp), so the selection moves through the gizmo's own handlers.
   * Throws unless the gizmo shows, in the step's mode.
   */
  apply(step: GizmoStep): void {
    const mode = 'rotate' in step ? 'rotate' : 'scale';
    if (this.transform.object !== this.pivot) throw new Error('applyGizmo: nothing is selected');
    if (this.transform.mode !== mode) throw new Error(`applyGizmo: the gizmo is in ${this.transform.mode} mode, not ${mode}`);
    this.transform.dispatchEvent({ type: 'mouseDown', mode });
    if ('rotate' in step) {
      const [axis, angle] = step.rotate;
      this.pivot.rotateOnWorldAxis(new Vector3(axis === 'x' ? 1 : 0, axis === 'y' ? 1 : 0, axis === 'z' ? 1 : 0), angle);
    } else {
      const s = typeof step.scale === 'number' ? [step.scale, step.scale, step.scale] : step.scale;
      this.pivot.scale.multiply(new Vector3(s[0], s[1], s[2]));
    }
    this.transform.dispatchEvent({ type: 'objectChange' });
    this.transform.dispatchEvent({ type: 'mouseUp', mode });
  }

  private bind(): void {
    const ed = this.editor;
    const t = this.transform;
    t.addEventListener('change', () => (ed.needsRender = true));
    t.addEventListener('dragging-changed', (ev) => {
      ed.viewA.controls.enabled = !ev.value;
      if (ed.viewB) ed.viewB.controls.enabled = !ev.value;
    });
    t.addEventListener('mouseDown', () => {
      this.pivot.updateMatrixWorld();
      const starts = new Map<number, Vector3>();
      for (const i of ed.selection) starts.set(i, ed.vertex(i));
      const map = ed.tools.mapper(this.pivot.position.clone());
      this.drag = { before: Float64Array.from(ed.cagePos), inverse: this.pivot.matrixWorld.clone().invert(), starts, map };
    });
    t.addEventListener('objectChange', () => {
      if (!this.drag) return;
      this.pivot.updateMatrixWorld();
      const m = this.pivot.matrixWorld.clone().multiply(this.drag.inverse);
      for (const [i, start] of this.drag.starts) ed.setVertex(i, this.drag.map(i, start, m));
      ed.tools.follow(this.drag.before);
      ed.cageMoved();
    });
    t.addEventListener('mouseUp', () => {
      const g = this.drag;
      this.drag = null;
      if (g) ed.commit(g.before);
    });
  }
}
