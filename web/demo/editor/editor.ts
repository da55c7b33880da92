// The editor's state and its flow: the model, the cage pose and its undo history, the selection,
// the deformers in use. The concerns around it live in their own modules: frameloop.ts (the
// frame loop that deforms at most once per frame and redraws), picking.ts (handles), gizmo.ts,
// panel.ts, files.ts (import/export), precompute.ts (the worker pools), display.ts (camera,
// labels, HUD), keys.ts (shortcuts), undo.ts (the undo steps), tools.ts (soft selection, mirror,
// pivots, numeric entry, hide and x-ray, influence.ts, lasso.ts), layout.ts (the views beside
// the panel, the dock).
import { PerspectiveCamera, Vector3 } from 'three';
import { DEFAULT_PARAMS, SomiglianaError } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import { View } from './view.ts';
import { fitCamera, frameCamera, keepInView, updateLabels } from './display.ts';
import { FrameLoop } from './frameloop.ts';
import { bindImport } from './files.ts';
import { bindKeys } from './keys.ts';
import { Gizmo } from './gizmo.ts';
import type { GizmoMode } from './gizmo.ts';
import { saveHistory, Undo } from './undo.ts';
import { meshGeometry } from './io.ts';
import { CageEdit } from './cageedit.ts';
import type { Model, ModelInfo } from './models.ts';
import type { Panel } from './panel.ts';
import { notice, showError, ui } from './page.ts';
import { Picking } from './picking.ts';
import { Tools } from './tools.ts';
import { Precompute } from './precompute.ts';
import { startEditor } from './startup.ts';
import { applyDelta, cageDelta, saveLocal, storeModel, urlFor } from './state.ts';
import type { EditorParams, EditorState } from './state.ts';
import type { Animation } from './timeline.ts';

const DEFAULT_STATE: EditorState = {
  model: 'bar',
  method: 'somigliana',
  compare: null,
  params: { ...DEFAULT_PARAMS },
  cage: [],
  camera: null,
};

export class Editor {
  readonly camera = new PerspectiveCamera(40, 1, 0.01, 1000);
  readonly viewA: View;
  viewB: View | null = null;
  readonly gizmo: Gizmo;
  readonly picking: Picking;
  readonly tools: Tools;
  readonly precompute: Precompute;
  readonly edit: CageEdit;
  panel: Panel | null = null;
  /** The pose library and timeline (timeline.ts), made with the panel. */
  anim: Animation | null = null;

  models: ModelInfo[] = [];
  model: Model | null = null;
  /** The current cage pose (flat xyz, rest vertex order). */
  cagePos: Float64Array = new Float64Array(0);
  selection = new Set<number>();
  /** Undo steps: the pose with the parameters and deformers (undo.ts). */
  readonly history = new Undo(this);
  readonly params: EditorParams = { ...DEFAULT_PARAMS };
  method: Method = 'somigliana';
  compare: Method | null = null;

  needsRender = true;
  /** The deformation and redraw of each frame, with their times (frameloop.ts). */
  readonly frames = new FrameLoop(this);
  /** The file task in progress (see `track`). */
  private task: Promise<unknown> = Promise.resolve();
  private saveTimer = 0;

  constructor() {
    // Listener order on the canvas: the picking's pointerdown runs in the capture phase, before
    // TransformControls and OrbitControls; it leaves the event to the gizmo when the gizmo is hovered.
    this.viewA = new View(ui.canvasA, this.camera, 0);
    this.gizmo = new Gizmo(this);
    this.picking = new Picking(this);
    this.tools = new Tools(this); // after the picking: its lasso listener runs after the picking's
    this.edit = new CageEdit(this);
    this.precompute = new Precompute(() => (this.needsRender = true));
    this.viewA.controls.addEventListener('change', () => (this.needsRender = true));
    this.viewA.controls.addEventListener('end', () => this.scheduleSave());
    bindKeys(this);
    bindImport(this);
    this.frames.start();
  }

  // --- state ---------------------------------------------------------------------------------

  state(): EditorState {
    const t = this.viewA.controls.target;
    const c = this.camera.position;
    return {
      model: this.model?.id ?? 'bar',
      method: this.method,
      compare: this.compare,
      params: { ...this.params },
      cage: this.model && !this.edit.active ? cageDelta(this.model.rest, this.cagePos) : [],
      camera: [c.x, c.y, c.z, t.x, t.y, t.z],
      anim: this.anim?.state() ?? null,
    };
  }

  /** Writes the state to the URL and to localStorage, a moment after the last change. */
  scheduleSave(): void {
    clearTimeout(this.saveTimer);
    this.saveTimer = window.setTimeout(() => this.saveNow(), 250);
  }

  /** Keeps an imported or edited model for the next visit (IndexedDB). */
  persist(model: Model): void {
    void storeModel({
      id: model.id,
      title: model.title,
      meshPositions: model.mesh.positions,
      meshFaces: model.mesh.faces,
      meshObj: model.mesh.obj?.text.join('\n'),
      cagePositions: model.rest,
      cageFaces: model.cage.faces,
      up: model.up,
      cageName: model.origin.name,
      cageFaceRecord: model.origin.faceRecord,
      cageSource: model.source,
    });
  }

  saveNow(): void {
    if (!this.model) return;
    const s = this.state();
    history.replaceState(null, '', urlFor(s));
    saveLocal(s);
    saveHistory(this);
  }

  // --- models and deformers ------------------------------------------------------------------

  /** Opens the state of the link or of the last visit (or the sample bar), then builds the panel. */
  start(): Promise<void> {
    return startEditor(this, DEFAULT_STATE);
  }

  /** Replaces the model (its cage already validated), then computes what the views need. */
  async setModel(model: Model, state?: EditorState): Promise<void> {
    this.edit.reset();
    this.precompute.reset();
    this.model?.cage.dispose();
    this.model = model;
    this.frames.resetTimes();
    this.cagePos = state ? applyDelta(model.rest, state.cage) : Float64Array.from(model.rest);
    this.history.reset();
    this.setSelection([]);
    const cageArrays = { positions: model.rest, faces: model.cage.faces };
    this.viewA.setModel(meshGeometry(model.mesh), cageArrays);
    this.viewB?.setModel(meshGeometry(model.mesh), cageArrays);
    this.updateCageHelpers();
    this.edit.checkPose();
    this.anim?.modelChanged(model, state?.anim);
    fitCamera(this, state?.camera ?? null);
    this.panel?.showModel();
    updateLabels(this);
    this.needsRender = true;

    const wanted: Method[] = [this.method];
    if (this.compare && this.compare !== this.method) wanted.push(this.compare);
    try {
      for (const m of wanted) await this.precompute.pool(model, m);
    } catch (e) {
      if (!(e instanceof SomiglianaError && e.code === 'cancelled')) throw e;
      notice('Precompute cancelled: pick a deformer to compute it again.');
      return;
    }
    this.requestDeform();
    await this.calm();
    this.scheduleSave();
  }

  /** Switches the main deformer; keeps the previous one if the precompute fails or is cancelled. */
  async setMethod(method: Method): Promise<void> {
    if (!this.model) return;
    try {
      await this.precompute.pool(this.model, method);
    } catch (e) {
      this.panel?.sync();
      if (e instanceof SomiglianaError && e.code === 'cancelled') notice('Precompute cancelled; the deformer is unchanged.');
      else showError(e);
      return;
    }
    this.method = method;
    this.history.settingsDone();
    this.panel?.sync();
    updateLabels(this);
    this.requestDeform();
    this.scheduleSave();
    await this.calm();
  }

  /** Shows a second view with `method` beside the first (null: one view). */
  async setCompare(method: Method | null): Promise<void> {
    if (method && this.edit.active) {
      this.panel?.sync();
      return notice('Side by side shows the bound cage: bind the edited cage first (Tab).', 4000);
    }
    if (method && this.model) {
      try {
        await this.precompute.pool(this.model, method);
      } catch (e) {
        this.compare = null;
        this.panel?.sync();
        if (!(e instanceof SomiglianaError && e.code === 'cancelled')) showError(e);
        return this.setCompare(null);
      }
    }
    this.compare = method;
    this.history.settingsDone();
    this.panel?.sync();
    ui.canvasB.hidden = method === null;
    ui.labelB.hidden = method === null;
    ui.views.classList.toggle('split', method !== null);
    if (method && !this.viewB && this.model) {
      this.viewB = new View(ui.canvasB, this.camera, 1);
      this.viewB.controls.target = this.viewA.controls.target;
      this.viewB.controls.addEventListener('change', () => (this.needsRender = true));
      this.viewB.controls.addEventListener('end', () => this.scheduleSave());
      this.viewB.setModel(meshGeometry(this.model.mesh), { positions: this.model.rest, faces: this.model.cage.faces });
      this.updateCageHelpers();
    }
    updateLabels(this);
    keepInView(this); // each view is half as wide now (or twice)
    this.requestDeform();
    this.scheduleSave();
    await this.calm();
  }

  // --- deformation and the frame loop (frameloop.ts) ----------------------------------------

  requestDeform(): void {
    this.frames.request();
  }

  frameCamera(): void {
    frameCamera(this);
  }

  /** Resolves once the file task (import, pose, binding) has ended and the result is on screen. */
  async settled(): Promise<void> {
    await this.task;
    await this.calm();
  }

  /** Runs a file task (import, pose, binding), shows its error, and lets `settled` wait for it. */
  track(p: Promise<unknown>): void {
    this.task = p.catch(showError);
  }

  /** Resolves once no precompute or deformation is pending and the result is on screen. */
  calm(): Promise<void> {
    return this.frames.calm();
  }

  // --- cage editing, undo and selection ------------------------------------------------------

  private updateCageHelpers(): void {
    for (const v of [this.viewA, this.viewB]) {
      v?.cage?.setPositions(this.cagePos);
      v?.moveMarks(this.cagePos);
    }
    this.needsRender = true;
  }

  /** The cage moved (during an edit): redraw the cage now, the mesh at the next frame. */
  cageMoved(): void {
    this.updateCageHelpers();
    if (this.edit.active) this.edit.moved();
    else this.requestDeform();
  }

  /** Ends an edit that started from `before`: one undo step, autosave. */
  commit(before: Float64Array): void {
    if (this.edit.active) return this.edit.commit(before);
    this.edit.checkPose();
    if (!this.history.poseDone(before)) return;
    this.gizmo.place();
    this.scheduleSave();
  }

  /** Sets the pose (a named pose, reset to rest); not while the rest cage is edited. */
  setCage(positions: Float64Array, undoable = true): void {
    if (this.edit.active) return notice('Poses move the bound cage: bind the edited cage first (Tab).', 4000);
    const before = Float64Array.from(this.cagePos);
    this.cagePos = Float64Array.from(positions);
    this.cageMoved();
    if (undoable) this.commit(before);
    else this.scheduleSave();
  }

  undo(): void {
    if (this.edit.active) return this.edit.undo();
    this.history.undo();
  }

  redo(): void {
    if (this.edit.active) return this.edit.redo();
    this.history.redo();
  }

  /** Shows a pose without an undo step (undo and redo put poses back with it). */
  setPose(cage: Float64Array): void {
    this.cagePos = Float64Array.from(cage);
    this.cageMoved();
    this.edit.checkPose();
    this.gizmo.place();
    this.scheduleSave();
  }

  setSelection(indices: Iterable<number>): void {
    this.selection = new Set(indices);
    this.viewA.cage?.setSelected(this.selection);
    this.viewB?.cage?.setSelected(this.selection);
    this.gizmo.place();
    this.needsRender = true;
  }

  selectAll(): void {
    this.setSelection(Array.from({ length: this.cagePos.length / 3 }, (_, i) => i));
  }

  setGizmoMode(mode: GizmoMode): void {
    this.gizmo.setMode(mode);
    this.panel?.showGizmoMode(mode);
    this.needsRender = true;
  }

  vertex(i: number): Vector3 {
    return new Vector3(this.cagePos[3 * i], this.cagePos[3 * i + 1], this.cagePos[3 * i + 2]);
  }

  setVertex(i: number, v: Vector3): void {
    this.cagePos[3 * i] = v.x;
    this.cagePos[3 * i + 1] = v.y;
    this.cagePos[3 * i + 2] = v.z;
  }
}
