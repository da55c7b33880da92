// Somigliana — the 3D cage editor. A sample model and its cage open at once; drag the cage's
// handles (or move a selection with the gizmo) and the mesh follows, deformed by Somigliana,
// Green or mean value coordinates computed off the main thread by a pool of Web Workers.
// The page uses the library as a user would: its public entry, the worker pool and the three.js adapter.
import GUI from 'lil-gui';
import type { Controller } from 'lil-gui';
import { Matrix4, Object3D, PerspectiveCamera, Plane, Raycaster, Vector2, Vector3 } from 'three';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';
import { init, wasmUrl, Cage, parseObj, writeObj, objPositions, DEFAULT_PARAMS, SomiglianaError } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import { DeformerPool } from '../../src/pool.ts';
import { View } from './view.ts';
import { boxCage, download, ImportError, meshGeometry, objToArrays, readMeshFile, writeGlb, writeMeshObj } from './io.ts';
import type { MeshArrays } from './io.ts';
import {
  applyDelta,
  cageDelta,
  decodeState,
  History,
  loadLocal,
  loadStoredModel,
  saveLocal,
  storeModel,
  stateFromUrl,
  urlFor,
} from './state.ts';
import type { EditorParams, EditorState, StoredModel } from './state.ts';

// ---------------------------------------------------------------------------------------------
// Page elements and the error panel

function element<T extends HTMLElement>(id: string, type: new () => T): T {
  const el = document.getElementById(id);
  if (!(el instanceof type)) throw new Error(`editor: element #${id} is missing from the page`);
  return el;
}

const ui = {
  views: element('views', HTMLDivElement),
  canvasA: element('view', HTMLCanvasElement),
  canvasB: element('view2', HTMLCanvasElement),
  labelA: element('label-a', HTMLDivElement),
  labelB: element('label-b', HTMLDivElement),
  hud: element('hud', HTMLDivElement),
  progress: element('progress', HTMLDivElement),
  progressText: element('progress-text', HTMLSpanElement),
  progressBar: element('progress-bar', HTMLProgressElement),
  progressCancel: element('progress-cancel', HTMLButtonElement),
  error: element('error', HTMLDivElement),
  errorTitle: element('error-title', HTMLElement),
  errorMessage: element('error-message', HTMLSpanElement),
  errorClose: element('error-close', HTMLButtonElement),
  notice: element('notice', HTMLDivElement),
  drop: element('drop', HTMLDivElement),
  box: element('box', HTMLDivElement),
  file: element('file', HTMLInputElement),
};

/** Errors the user caused (bad file, bad cage): shown, not logged as console errors. */
function expected(e: unknown): boolean {
  return e instanceof SomiglianaError || (e instanceof Error && typeof (e as { code?: unknown }).code === 'string');
}

/** Shows an error in the page's error panel, with the typed error's code. */
function showError(e: unknown): void {
  const err = e instanceof Error ? e : new Error(String(e));
  const code = (err as { code?: unknown }).code;
  ui.errorTitle.textContent = typeof code === 'string' ? `${err.name} [${code}]` : err.name || 'Error';
  ui.errorMessage.textContent = err.message;
  ui.error.hidden = false;
  if (!expected(err)) console.error(err);
}

function clearError(): void {
  ui.error.hidden = true;
}

let noticeTimer = 0;
function notice(text: string, ms = 5000): void {
  ui.notice.textContent = text;
  ui.notice.hidden = false;
  clearTimeout(noticeTimer);
  noticeTimer = window.setTimeout(() => (ui.notice.hidden = true), ms);
}

ui.errorClose.addEventListener('click', clearError);
window.addEventListener('error', (ev) => showError(ev.error ?? ev.message));
window.addEventListener('unhandledrejection', (ev) => showError(ev.reason));

// ---------------------------------------------------------------------------------------------
// Models

interface ModelInfo {
  name: string;
  mesh: string;
  cage: string;
  poses: Record<string, string>;
}

interface Model {
  /** `bar`, … or `custom:<file>`. */
  id: string;
  title: string;
  mesh: MeshArrays;
  /** The validated rest cage (owns wasm memory; disposed when the model is replaced). */
  cage: Cage;
  rest: Float64Array;
  poses: Record<string, Float64Array>;
}

const METHOD_NAMES: Record<Method, string> = { somigliana: 'Somigliana', green: 'Green', mvc: 'mean value' };
const DEFAULT_STATE: EditorState = {
  model: 'bar',
  method: 'somigliana',
  compare: null,
  params: { ...DEFAULT_PARAMS },
  cage: [],
  camera: null,
};
/** Pick radius of a handle, CSS pixels. */
const HIT_RADIUS = 10;

async function fetchText(url: string): Promise<string> {
  const res = await fetch(url);
  if (!res.ok) throw new ImportError('fetch-failed', `could not load ${url} (HTTP ${res.status})`);
  return res.text();
}

async function loadBuiltin(info: ModelInfo): Promise<Model> {
  const base = '/models/';
  const [meshText, cageText, ...poseTexts] = await Promise.all([
    fetchText(base + info.mesh),
    fetchText(base + info.cage),
    ...Object.values(info.poses).map((p) => fetchText(base + p)),
  ]);
  const mesh = objToArrays(parseObj(meshText, info.mesh), info.mesh);
  const cageObj = objToArrays(parseObj(cageText, info.cage), info.cage);
  const cage = Cage.mesh(cageObj.positions, cageObj.faces);
  const poses: Record<string, Float64Array> = {};
  Object.keys(info.poses).forEach((name, k) => {
    const p = objPositions(parseObj(poseTexts[k], info.poses[name]), 3);
    if (p.length === cage.positions.length) poses[name] = p;
  });
  return { id: info.name, title: info.name, mesh, cage, rest: Float64Array.from(cage.positions), poses };
}

/** Validates a user's mesh and cage; throws a typed error naming what is wrong. */
function customModel(title: string, mesh: MeshArrays, cageArrays: MeshArrays): Model {
  const cage = Cage.mesh(cageArrays.positions, cageArrays.faces);
  try {
    const inside = cage.inside(mesh.positions);
    let outside = 0;
    let first = -1;
    for (let i = 0; i < inside.length; i++) {
      if (!inside[i]) {
        outside++;
        if (first < 0) first = i;
      }
    }
    if (outside > 0) {
      const p = Array.from(mesh.positions.subarray(3 * first, 3 * first + 3), (x) => x.toPrecision(4)).join(', ');
      throw new SomiglianaError(
        'points-outside',
        `${title}: ${outside} of ${inside.length} mesh vertices lie outside the cage (the first is vertex ${first}, at ${p}); the cage must enclose the whole mesh`,
      );
    }
  } catch (e) {
    cage.dispose();
    throw e;
  }
  return { id: `custom:${title}`, title, mesh, cage, rest: Float64Array.from(cage.positions), poses: {} };
}

/** An imported model kept by the autosave (validated again: the cage may come from an older version). */
function restoreModel(m: StoredModel): Model {
  const mesh: MeshArrays = { positions: m.meshPositions, faces: m.meshFaces };
  if (m.meshObj !== undefined) mesh.obj = parseObj(m.meshObj, m.title);
  const model = customModel(m.title, mesh, { positions: m.cagePositions, faces: m.cageFaces });
  model.id = m.id;
  return model;
}

// ---------------------------------------------------------------------------------------------
// Test hooks

interface EditorHooks {
  ready: boolean;
  readonly method: Method;
  readonly compare: Method | null;
  readonly model: string;
  readonly faceCount: number;
  handleScreen(): { x: number; y: number }[];
  checksum(): number;
  exportObj(): string;
  stateUrl(): string;
  settled(): Promise<void>;
  timeDeform(n: number): Promise<number>;
  pivotScreen(): { x: number; y: number } | null;
  setMethod(m: Method): Promise<void>;
  select(indices: number[]): void;
  selection(): number[];
  cage(): number[];
  /** One gizmo drag of the current selection in one step (rotate or scale mode; see `Editor.applyGizmo`). */
  applyToSelection(step: GizmoStep): void;
}

/** A rotation about a world axis through the pivot (radians), or a scale about the pivot. */
type GizmoStep = { rotate: ['x' | 'y' | 'z', number] } | { scale: number | [number, number, number] };

declare global {
  interface Window {
    __editor?: EditorHooks;
  }
}

// ---------------------------------------------------------------------------------------------

class Editor {
  readonly camera = new PerspectiveCamera(40, 1, 0.01, 1000);
  readonly viewA: View;
  viewB: View | null = null;
  readonly transform: TransformControls;
  readonly pivot = new Object3D();
  gui!: GUI;

  models: ModelInfo[] = [];
  model: Model | null = null;
  /** The current cage pose (flat xyz, rest vertex order). */
  cagePos: Float64Array = new Float64Array(0);
  selection = new Set<number>();
  readonly history = new History();
  readonly params: EditorParams = { ...DEFAULT_PARAMS };
  method: Method = 'somigliana';
  compare: Method | null = null;

  private pools = new Map<Method, DeformerPool>();
  private poolJobs = new Map<Method, Promise<DeformerPool>>();
  private precomputeQueue: Promise<unknown> = Promise.resolve();
  private abort: AbortController | null = null;
  private precomputing = 0;
  private generation = 0;
  private precomputeMs = 0;

  private dirty = false;
  private inFlight = false;
  private needsRender = true;
  private deformMs = 0;
  private frameTimes: number[] = [];
  private saveTimer = 0;
  ready = false;

  private drag: {
    pointerId: number;
    plane: Plane;
    startHit: Vector3;
    starts: Map<number, Vector3>;
    before: Float64Array;
    moved: boolean;
  } | null = null;
  private boxSel: { pointerId: number; x0: number; y0: number; x1: number; y1: number; add: boolean } | null = null;
  private click: { x: number; y: number } | null = null;
  private gizmo: { before: Float64Array; inverse: Matrix4; starts: Map<number, Vector3> } | null = null;
  private raycaster = new Raycaster();
  private controllers: Record<string, Controller> = {};
  private poseFolder: GUI | null = null;
  /** What the panel's deformer controls show; synced with `method` and `compare` by `syncGui`. */
  private guiState = { method: 'somigliana' as Method, compare: 'off' as Method | 'off' };
  private modelChoice = { model: 'bar', mode: 'translate' as 'translate' | 'rotate' | 'scale' };

  constructor() {
    // Listener order on the canvas: the editor's pointerdown runs in the capture phase, before
    // TransformControls and OrbitControls; it leaves the event to the gizmo when the gizmo is hovered.
    this.viewA = new View(ui.canvasA, this.camera, 0);
    this.transform = new TransformControls(this.camera, ui.canvasA);
    this.transform.setSize(0.8);
    this.viewA.scene.add(this.pivot);
    this.viewA.scene.add(this.transform.getHelper());
    this.bindEvents();
    this.loop();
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
      cage: this.model ? cageDelta(this.model.rest, this.cagePos) : [],
      camera: [c.x, c.y, c.z, t.x, t.y, t.z],
    };
  }

  /** Writes the state to the URL and to localStorage, a moment after the last change. */
  private scheduleSave(): void {
    clearTimeout(this.saveTimer);
    this.saveTimer = window.setTimeout(() => this.saveNow(), 250);
  }

  saveNow(): void {
    if (!this.model) return;
    const s = this.state();
    history.replaceState(null, '', urlFor(s));
    saveLocal(s);
  }

  // --- models and precompute -------------------------------------------------------------------

  async start(): Promise<void> {
    const res = await fetch('/models/index.json');
    if (!res.ok) throw new ImportError('fetch-failed', `could not load /models/index.json (HTTP ${res.status})`);
    this.models = (await res.json()) as ModelInfo[];

    let state = DEFAULT_STATE;
    const fromUrl = stateFromUrl();
    const saved = fromUrl ?? loadLocal();
    if (saved) {
      try {
        state = decodeState(saved, DEFAULT_STATE);
      } catch (e) {
        notice(`The saved state was ignored: ${(e as Error).message}`);
      }
    }
    let custom: Model | null = null;
    if (state.model.startsWith('custom:')) {
      const stored = await loadStoredModel(state.model);
      if (stored) {
        try {
          custom = restoreModel(stored);
        } catch (e) {
          showError(e);
        }
      }
    }
    if (!custom && !this.models.some((m) => m.name === state.model)) {
      if (state.model.startsWith('custom:')) {
        notice(`The imported model '${state.model.slice(7)}' is kept only in the browser that imported it; showing the sample bar.`, 8000);
      }
      state = { ...state, model: 'bar', cage: [], camera: null };
    }
    Object.assign(this.params, state.params);
    this.method = state.method;
    this.compare = state.compare;
    this.buildGui();
    if (custom) {
      await this.setModel(custom, state);
    } else {
      const info = this.models.find((m) => m.name === state.model)!;
      await this.setModel(await loadBuiltin(info), state);
    }
    this.ready = true;
  }

  /** Replaces the model (its cage already validated), then computes what the views need. */
  async setModel(model: Model, state?: EditorState): Promise<void> {
    this.generation++;
    this.abort?.abort();
    for (const p of this.pools.values()) p.dispose();
    this.pools.clear();
    this.poolJobs.clear();
    this.model?.cage.dispose();
    this.model = model;
    this.cagePos = state ? applyDelta(model.rest, state.cage) : Float64Array.from(model.rest);
    this.history.clear();
    this.setSelection([]);
    const cageArrays = { positions: model.rest, faces: model.cage.faces };
    this.viewA.setModel(meshGeometry(model.mesh), cageArrays);
    this.viewB?.setModel(meshGeometry(model.mesh), cageArrays);
    this.updateCageHelpers();
    this.fitCamera(state?.camera ?? null);
    this.modelChoice.model = model.id;
    this.refreshModelGui();
    this.updateLabels();
    this.needsRender = true;

    const wanted: Method[] = [this.method];
    if (this.compare && this.compare !== this.method) wanted.push(this.compare);
    try {
      for (const m of wanted) await this.pool(m);
    } catch (e) {
      if (!(e instanceof SomiglianaError && e.code === 'cancelled')) throw e;
      notice('Precompute cancelled: pick a deformer to compute it again.');
      return;
    }
    this.requestDeform();
    await this.settled();
    this.scheduleSave();
  }

  /** The pool of `method` for the current model, computing it (one precompute at a time) if needed. */
  pool(method: Method): Promise<DeformerPool> {
    const have = this.pools.get(method);
    if (have) return Promise.resolve(have);
    const job = this.poolJobs.get(method);
    if (job) return job;
    const model = this.model!;
    const gen = this.generation;
    const run = async (): Promise<DeformerPool> => {
      if (gen !== this.generation) throw new SomiglianaError('cancelled', 'the model was replaced');
      const abort = new AbortController();
      this.abort = abort;
      this.precomputing++;
      const t0 = performance.now();
      const n = model.mesh.positions.length / 3;
      const show = (done: number): void => {
        ui.progressBar.value = done / n;
        ui.progressText.textContent = `${METHOD_NAMES[method]} coordinates: ${done.toLocaleString('en')} / ${n.toLocaleString('en')} points`;
      };
      show(0);
      ui.progress.hidden = false;
      try {
        const pool = await DeformerPool.create({ positions: model.rest, faces: model.cage.faces }, model.mesh.positions, {
          method,
          wasm: await wasmModule,
          signal: abort.signal,
          onProgress: (done) => show(done),
        });
        if (gen !== this.generation) {
          pool.dispose();
          throw new SomiglianaError('cancelled', 'the model was replaced');
        }
        this.precomputeMs = performance.now() - t0;
        this.pools.set(method, pool);
        return pool;
      } finally {
        this.precomputing--;
        if (this.abort === abort) this.abort = null;
        if (this.precomputing === 0) ui.progress.hidden = true;
        this.poolJobs.delete(method);
        this.needsRender = true;
      }
    };
    const p = this.precomputeQueue.then(run, run);
    this.poolJobs.set(method, p);
    this.precomputeQueue = p.catch(() => undefined);
    return p;
  }

  /** Switches the main deformer; keeps the previous one if the precompute fails or is cancelled. */
  async setMethod(method: Method): Promise<void> {
    if (!this.model) return;
    try {
      await this.pool(method);
    } catch (e) {
      this.syncGui();
      if (e instanceof SomiglianaError && e.code === 'cancelled') notice('Precompute cancelled; the deformer is unchanged.');
      else showError(e);
      return;
    }
    this.method = method;
    this.syncGui();
    this.updateLabels();
    this.requestDeform();
    this.scheduleSave();
    await this.settled();
  }

  async setCompare(method: Method | null): Promise<void> {
    if (method && this.model) {
      try {
        await this.pool(method);
      } catch (e) {
        this.compare = null;
        this.syncGui();
        if (!(e instanceof SomiglianaError && e.code === 'cancelled')) showError(e);
        return this.setCompare(null);
      }
    }
    this.compare = method;
    this.syncGui();
    ui.canvasB.hidden = method === null;
    ui.labelB.hidden = method === null;
    ui.views.classList.toggle('split', method !== null);
    if (method && !this.viewB && this.model) {
      this.viewB = new View(ui.canvasB, this.camera, 1);
      this.viewB.controls.target = this.viewA.controls.target;
      this.viewB.controls.addEventListener('change', () => this.onCamera());
      this.viewB.controls.addEventListener('end', () => this.scheduleSave());
      this.viewB.setModel(meshGeometry(this.model.mesh), { positions: this.model.rest, faces: this.model.cage.faces });
      this.updateCageHelpers();
    }
    this.updateLabels();
    this.requestDeform();
    this.scheduleSave();
    await this.settled();
  }

  private syncGui(): void {
    this.guiState.method = this.method;
    this.guiState.compare = this.compare ?? 'off';
    this.controllers.method?.updateDisplay();
    this.controllers.compare?.updateDisplay();
  }

  private updateLabels(): void {
    ui.labelA.textContent = METHOD_NAMES[this.method];
    ui.labelB.textContent = this.compare ? METHOD_NAMES[this.compare] : '';
    ui.labelA.hidden = this.compare === null;
  }

  private fitCamera(camera: EditorState['camera']): void {
    const p = this.model!.rest;
    const lo = new Vector3(Infinity, Infinity, Infinity);
    const hi = new Vector3(-Infinity, -Infinity, -Infinity);
    for (let i = 0; i < p.length; i += 3) {
      lo.min(new Vector3(p[i], p[i + 1], p[i + 2]));
      hi.max(new Vector3(p[i], p[i + 1], p[i + 2]));
    }
    const centre = lo.clone().add(hi).multiplyScalar(0.5);
    const radius = hi.distanceTo(lo) / 2;
    this.camera.near = radius / 100;
    this.camera.far = radius * 100;
    if (camera) {
      this.camera.position.set(camera[0], camera[1], camera[2]);
      this.viewA.controls.target.set(camera[3], camera[4], camera[5]);
    } else {
      this.camera.position.copy(centre).add(new Vector3(0.55, 0.6, 1).normalize().multiplyScalar(radius * 3.2));
      this.viewA.controls.target.copy(centre);
    }
    this.viewA.controls.update();
    this.transform.setSize(0.8);
  }

  // --- deformation ---------------------------------------------------------------------------

  requestDeform(): void {
    this.dirty = true;
  }

  /** At most one deformation in flight, started from the animation frame loop. */
  private runDeform(): void {
    const a = this.pools.get(this.method);
    if (!a || !this.viewA.target) return;
    const b = this.compare ? this.pools.get(this.compare) : undefined;
    this.dirty = false;
    this.inFlight = true;
    const gen = this.generation;
    const cage = Float64Array.from(this.cagePos);
    const params = { ...this.params };
    const t0 = performance.now();
    Promise.all([a.deform(cage, params), b && this.viewB ? b.deform(cage, params) : Promise.resolve(null)])
      .then(([pa, pb]) => {
        if (gen !== this.generation) return;
        this.viewA.target?.apply(pa);
        if (pb && this.viewB?.target) this.viewB.target.apply(pb);
        this.deformMs = performance.now() - t0;
        this.needsRender = true;
      })
      .catch((e) => {
        if (gen === this.generation) showError(e);
      })
      .finally(() => {
        this.inFlight = false;
      });
  }

  private loop(): void {
    const tick = (now: number): void => {
      requestAnimationFrame(tick);
      if (this.dirty && !this.inFlight) this.runDeform();
      const resized = this.viewA.resize() || (this.viewB?.resize() ?? false);
      if (this.needsRender || resized) {
        this.needsRender = false;
        this.frameCamera();
        this.viewA.render();
        if (this.compare && this.viewB) this.viewB.render();
        this.frameTimes.push(now);
        this.updateHud(now);
      }
    };
    requestAnimationFrame(tick);
  }

  /** Median wall time (ms) of `n` deformations of the current cage by the main pool, nothing drawn. */
  async timeDeform(n: number): Promise<number> {
    const pool = this.pools.get(this.method);
    if (!pool) return NaN;
    const times: number[] = [];
    const out = new Float32Array(3 * pool.count);
    for (let i = 0; i < n; i++) {
      const t0 = performance.now();
      await pool.deform(this.cagePos, this.params, out);
      times.push(performance.now() - t0);
    }
    times.sort((a, b) => a - b);
    return times[Math.floor(times.length / 2)];
  }

  /**
   * A test hook for the rotate and scale gizmo, whose handles are impractical to drag from a
   * test: the events of one TransformControls drag (mouseDown, the pivot rotated or scaled as the
   * gizmo would, objectChange, mouseUp), so the selection moves through the editor's own handlers.
   * Throws unless the gizmo shows, in the step's mode.
   */
  applyGizmo(step: GizmoStep): void {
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

  /** Where the gizmo is, CSS pixels of view A (null when hidden). */
  pivotScreen(): { x: number; y: number } | null {
    if (!this.transform.object) return null;
    const v = this.pivot.getWorldPosition(new Vector3()).project(this.camera);
    return { x: ((v.x + 1) / 2) * ui.canvasA.clientWidth, y: ((1 - v.y) / 2) * ui.canvasA.clientHeight };
  }

  /** Resolves once no precompute or deformation is pending and the result is on screen. */
  settled(): Promise<void> {
    return new Promise((resolve) => {
      let calm = 0;
      const check = (): void => {
        const busy = this.precomputing > 0 || this.dirty || this.inFlight || this.needsRender;
        calm = busy ? 0 : calm + 1;
        if (calm >= 2) resolve();
        else requestAnimationFrame(check);
      };
      requestAnimationFrame(check);
    });
  }

  private updateHud(now: number): void {
    while (this.frameTimes.length && this.frameTimes[0] < now - 1000) this.frameTimes.shift();
    const fps = this.frameTimes.length;
    const m = this.model;
    if (!m) return;
    const pool = this.pools.get(this.method);
    ui.hud.textContent =
      `${METHOD_NAMES[this.method]}${this.compare ? ` | ${METHOD_NAMES[this.compare]}` : ''} · deform ${this.deformMs.toFixed(1)} ms · ${fps} fps\n` +
      `${m.title}: ${(m.mesh.positions.length / 3).toLocaleString('en')} vertices, ${(m.mesh.faces.length / 3).toLocaleString('en')} faces · ` +
      `cage ${m.rest.length / 3} vertices · coordinates ${(this.precomputeMs / 1000).toFixed(2)} s on ${pool?.workers ?? 0} workers`;
  }

  // --- cage editing --------------------------------------------------------------------------

  private updateCageHelpers(): void {
    this.viewA.cage?.setPositions(this.cagePos);
    this.viewB?.cage?.setPositions(this.cagePos);
    this.needsRender = true;
  }

  /** The cage moved (during an edit): redraw the cage now, the mesh at the next frame. */
  private cageMoved(): void {
    this.updateCageHelpers();
    this.requestDeform();
  }

  /** Ends an edit that started from `before`: one undo step, autosave. */
  private commit(before: Float64Array): void {
    if (before.every((x, i) => x === this.cagePos[i])) return;
    this.history.push(before);
    this.placePivot();
    this.scheduleSave();
  }

  setCage(positions: Float64Array, undoable = true): void {
    const before = Float64Array.from(this.cagePos);
    this.cagePos = Float64Array.from(positions);
    this.cageMoved();
    if (undoable) this.commit(before);
    else this.scheduleSave();
  }

  undo(): void {
    const prev = this.history.undo(this.cagePos);
    if (!prev) return notice('Nothing to undo.', 1500);
    this.cagePos = prev;
    this.cageMoved();
    this.placePivot();
    this.scheduleSave();
  }

  redo(): void {
    const next = this.history.redo(this.cagePos);
    if (!next) return notice('Nothing to redo.', 1500);
    this.cagePos = next;
    this.cageMoved();
    this.placePivot();
    this.scheduleSave();
  }

  setSelection(indices: Iterable<number>): void {
    this.selection = new Set(indices);
    this.viewA.cage?.setSelected(this.selection);
    this.viewB?.cage?.setSelected(this.selection);
    this.placePivot();
    this.needsRender = true;
  }

  /** Puts the gizmo at the selection's centroid (no rotation, unit scale), or hides it. */
  private placePivot(): void {
    if (this.selection.size === 0) {
      this.transform.detach();
      this.needsRender = true;
      return;
    }
    const c = new Vector3();
    for (const i of this.selection) c.add(this.vertex(i));
    c.divideScalar(this.selection.size);
    this.pivot.position.copy(c);
    this.pivot.quaternion.identity();
    this.pivot.scale.set(1, 1, 1);
    this.pivot.updateMatrixWorld();
    if (this.transform.object !== this.pivot) this.transform.attach(this.pivot);
    this.needsRender = true;
  }

  private vertex(i: number): Vector3 {
    return new Vector3(this.cagePos[3 * i], this.cagePos[3 * i + 1], this.cagePos[3 * i + 2]);
  }

  private setVertex(i: number, v: Vector3): void {
    this.cagePos[3 * i] = v.x;
    this.cagePos[3 * i + 1] = v.y;
    this.cagePos[3 * i + 2] = v.z;
  }

  /** Handle positions in CSS pixels of view A. */
  handleScreen(): { x: number; y: number }[] {
    const w = ui.canvasA.clientWidth;
    const h = ui.canvasA.clientHeight;
    this.frameCamera();
    this.camera.updateMatrixWorld();
    const out: { x: number; y: number }[] = [];
    const v = new Vector3();
    for (let i = 0; i < this.cagePos.length / 3; i++) {
      v.set(this.cagePos[3 * i], this.cagePos[3 * i + 1], this.cagePos[3 * i + 2]).project(this.camera);
      out.push({ x: ((v.x + 1) / 2) * w, y: ((1 - v.y) / 2) * h });
    }
    return out;
  }

  /**
   * The camera's aspect from view A; with one view on a wide screen, the picture is shifted left
   * by half the panel's width so that the model sits in the free space beside the panel.
   */
  private frameCamera(): void {
    const w = Math.max(1, ui.canvasA.clientWidth);
    const h = Math.max(1, ui.canvasA.clientHeight);
    const shift = !this.compare && w > 900 && this.gui ? Math.round((this.gui.domElement.offsetWidth + 24) / 2) : 0;
    this.camera.aspect = w / h;
    if (shift) this.camera.setViewOffset(w, h, shift, 0, w, h);
    else this.camera.clearViewOffset();
    this.camera.updateProjectionMatrix();
  }

  private pointer(ev: PointerEvent): { x: number; y: number } {
    const r = ui.canvasA.getBoundingClientRect();
    return { x: ev.clientX - r.left, y: ev.clientY - r.top };
  }

  /** The nearest handle to `p` (CSS pixels) within the pick radius, preferring the nearest to the camera on ties. */
  private pick(p: { x: number; y: number }): number {
    const screen = this.handleScreen();
    let best = -1;
    let bestD = HIT_RADIUS;
    screen.forEach((s, i) => {
      const d = Math.hypot(s.x - p.x, s.y - p.y);
      if (d < bestD - 0.5 || (d <= bestD + 0.5 && best >= 0 && this.vertex(i).distanceTo(this.camera.position) < this.vertex(best).distanceTo(this.camera.position))) {
        if (d <= HIT_RADIUS) {
          best = i;
          bestD = Math.min(bestD, d);
        }
      }
    });
    return best;
  }

  private ray(p: { x: number; y: number }): Raycaster {
    const ndc = new Vector2((p.x / ui.canvasA.clientWidth) * 2 - 1, 1 - (p.y / ui.canvasA.clientHeight) * 2);
    this.raycaster.setFromCamera(ndc, this.camera);
    return this.raycaster;
  }

  private bindEvents(): void {
    const canvas = ui.canvasA;
    canvas.addEventListener(
      'pointerdown',
      (ev) => {
        if (ev.button !== 0 || !this.model) return;
        if (this.transform.object && this.transform.axis !== null) return; // the gizmo takes it
        const p = this.pointer(ev);
        const hit = this.pick(p);
        if (hit >= 0) {
          if (ev.shiftKey || ev.ctrlKey || ev.metaKey) {
            const next = new Set(this.selection);
            if (next.has(hit)) next.delete(hit);
            else next.add(hit);
            this.setSelection(next);
          } else if (!this.selection.has(hit)) {
            this.setSelection([hit]);
          }
          if (this.selection.has(hit)) {
            const origin = this.vertex(hit);
            const normal = this.camera.getWorldDirection(new Vector3());
            const plane = new Plane().setFromNormalAndCoplanarPoint(normal, origin);
            const startHit = this.ray(p).ray.intersectPlane(plane, new Vector3()) ?? origin;
            const starts = new Map<number, Vector3>();
            for (const i of this.selection) starts.set(i, this.vertex(i));
            this.drag = { pointerId: ev.pointerId, plane, startHit, starts, before: Float64Array.from(this.cagePos), moved: false };
            canvas.setPointerCapture(ev.pointerId);
            canvas.classList.add('dragging');
          }
          ev.stopImmediatePropagation();
          ev.preventDefault();
        } else if (ev.shiftKey) {
          this.boxSel = { pointerId: ev.pointerId, x0: p.x, y0: p.y, x1: p.x, y1: p.y, add: true };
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
        for (const [i, start] of this.drag.starts) this.setVertex(i, start.clone().add(delta));
        this.drag.moved = true;
        this.placePivot();
        this.cageMoved();
      } else if (this.boxSel && ev.pointerId === this.boxSel.pointerId) {
        this.boxSel.x1 = p.x;
        this.boxSel.y1 = p.y;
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
        this.commit(before);
      } else if (this.boxSel && ev.pointerId === this.boxSel.pointerId) {
        const b = this.boxSel;
        this.boxSel = null;
        ui.box.hidden = true;
        const [x0, x1] = [Math.min(b.x0, b.x1), Math.max(b.x0, b.x1)];
        const [y0, y1] = [Math.min(b.y0, b.y1), Math.max(b.y0, b.y1)];
        const inBox: number[] = [];
        this.handleScreen().forEach((s, i) => {
          if (s.x >= x0 && s.x <= x1 && s.y >= y0 && s.y <= y1) inBox.push(i);
        });
        this.setSelection(b.add ? [...this.selection, ...inBox] : inBox);
      } else if (this.click && ev.type === 'pointerup') {
        const p = this.pointer(ev);
        if (Math.hypot(p.x - this.click.x, p.y - this.click.y) < 4 && !this.transform.dragging) this.setSelection([]);
      }
      this.click = null;
      if (canvas.hasPointerCapture(ev.pointerId)) canvas.releasePointerCapture(ev.pointerId);
    };
    canvas.addEventListener('pointerup', end);
    canvas.addEventListener('pointercancel', end);

    this.viewA.controls.addEventListener('change', () => this.onCamera());
    this.viewA.controls.addEventListener('end', () => this.scheduleSave());
    this.transform.addEventListener('change', () => (this.needsRender = true));
    this.transform.addEventListener('dragging-changed', (ev) => {
      this.viewA.controls.enabled = !ev.value;
      if (this.viewB) this.viewB.controls.enabled = !ev.value;
    });
    this.transform.addEventListener('mouseDown', () => {
      this.pivot.updateMatrixWorld();
      const starts = new Map<number, Vector3>();
      for (const i of this.selection) starts.set(i, this.vertex(i));
      this.gizmo = { before: Float64Array.from(this.cagePos), inverse: this.pivot.matrixWorld.clone().invert(), starts };
    });
    this.transform.addEventListener('objectChange', () => {
      if (!this.gizmo) return;
      this.pivot.updateMatrixWorld();
      const m = this.pivot.matrixWorld.clone().multiply(this.gizmo.inverse);
      for (const [i, start] of this.gizmo.starts) this.setVertex(i, start.clone().applyMatrix4(m));
      this.cageMoved();
    });
    this.transform.addEventListener('mouseUp', () => {
      const g = this.gizmo;
      this.gizmo = null;
      if (g) this.commit(g.before);
    });

    // Capture phase: lil-gui stops key events from leaving its panel.
    window.addEventListener('keydown', (ev) => {
      const t = ev.target as HTMLElement | null;
      if (t && (t.tagName === 'INPUT' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA')) return;
      const mod = ev.ctrlKey || ev.metaKey;
      const key = ev.key.toLowerCase();
      if (mod && key === 'z') {
        ev.preventDefault();
        if (ev.shiftKey) this.redo();
        else this.undo();
      } else if (mod && key === 'y') {
        ev.preventDefault();
        this.redo();
      } else if (mod && key === 'a') {
        ev.preventDefault();
        this.setSelection(this.cagePos.map((_, i) => i).filter((i) => i < this.cagePos.length / 3));
      } else if (key === 'escape') {
        this.setSelection([]);
      } else if (!mod && (key === 'w' || key === 'e' || key === 'r')) {
        this.setGizmoMode(key === 'w' ? 'translate' : key === 'e' ? 'rotate' : 'scale');
      }
    }, { capture: true });

    // Importing: the file picker and drag-and-drop anywhere on the page.
    ui.file.addEventListener('change', () => {
      const files = Array.from(ui.file.files ?? []);
      ui.file.value = '';
      if (files.length) this.importFiles(files).catch(showError);
    });
    let depth = 0;
    window.addEventListener('dragenter', (ev) => {
      if (!ev.dataTransfer?.types.includes('Files')) return;
      depth++;
      ui.drop.hidden = false;
    });
    window.addEventListener('dragleave', () => {
      depth = Math.max(0, depth - 1);
      if (depth === 0) ui.drop.hidden = true;
    });
    window.addEventListener('dragover', (ev) => ev.preventDefault());
    window.addEventListener('drop', (ev) => {
      ev.preventDefault();
      depth = 0;
      ui.drop.hidden = true;
      const files = Array.from(ev.dataTransfer?.files ?? []);
      if (files.length) this.importFiles(files).catch(showError);
    });
    ui.progressCancel.addEventListener('click', () => this.abort?.abort());
  }

  private onCamera(): void {
    this.needsRender = true;
  }

  private drawBox(): void {
    const b = this.boxSel;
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

  setGizmoMode(mode: 'translate' | 'rotate' | 'scale'): void {
    this.modelChoice.mode = mode;
    this.transform.setMode(mode);
    this.controllers.mode?.updateDisplay();
    this.needsRender = true;
  }

  // --- import and export ---------------------------------------------------------------------

  async importFiles(files: File[]): Promise<void> {
    clearError();
    const poses = files.filter((f) => /\.json$/i.test(f.name));
    const meshes = files.filter((f) => !/\.json$/i.test(f.name));
    for (const f of poses) this.importPose(f.name, await f.text());
    if (meshes.length === 0) return;
    if (meshes.length > 2) throw new ImportError('too-many-files', `drop one mesh, or a mesh and its cage (${meshes.length} files were given)`);
    const read = await Promise.all(meshes.map((f) => readMeshFile(f)));
    let model: Model;
    if (meshes.length === 2) {
      let cageAt = meshes.findIndex((f) => /cage/i.test(f.name));
      if (cageAt < 0) cageAt = read[0].positions.length <= read[1].positions.length ? 0 : 1;
      const meshAt = 1 - cageAt;
      model = customModel(meshes[meshAt].name, read[meshAt], read[cageAt]);
    } else if (/cage/i.test(meshes[0].name) && this.model) {
      model = customModel(this.model.title, this.model.mesh, read[0]);
      model.id = this.model.id.startsWith('custom:') ? this.model.id : `custom:${this.model.title}`;
    } else {
      model = customModel(meshes[0].name, read[0], boxCage(read[0].positions));
      notice(`${meshes[0].name}: no cage given; a box cage was made around it. Drop a mesh and its cage together to use your own.`, 8000);
    }
    await this.setModel(model);
    void storeModel({
      id: model.id,
      title: model.title,
      meshPositions: model.mesh.positions,
      meshFaces: model.mesh.faces,
      meshObj: model.mesh.obj?.text.join('\n'),
      cagePositions: model.rest,
      cageFaces: model.cage.faces,
    });
  }

  importPose(name: string, text: string): void {
    let data: { vertices?: unknown };
    try {
      data = JSON.parse(text) as { vertices?: unknown };
    } catch (e) {
      throw new ImportError('bad-json', `${name}: not valid JSON (${(e as Error).message})`);
    }
    const v = data.vertices;
    if (!Array.isArray(v) || !v.every((x) => typeof x === 'number' && Number.isFinite(x))) {
      throw new ImportError('bad-pose', `${name}: a cage pose needs "vertices": [x0, y0, z0, x1, …] (finite numbers)`);
    }
    if (v.length !== this.cagePos.length) {
      throw new ImportError('vertex-count-mismatch', `${name}: the pose has ${v.length / 3} vertices, this cage has ${this.cagePos.length / 3}`);
    }
    this.setCage(Float64Array.from(v as number[]));
  }

  exportObj(): string {
    const m = this.model!;
    const pos = this.viewA.target!.geometry.getAttribute('position').array as Float32Array;
    return writeMeshObj(m.mesh, pos, (d, p) => writeObj(d, p), m.title);
  }

  private baseName(): string {
    return (this.model?.title ?? 'model').replace(/\.[a-z0-9]+$/i, '');
  }

  async exportGlb(): Promise<void> {
    if (!this.viewA.mesh) return;
    download(`${this.baseName()}-${this.method}.glb`, await writeGlb(this.viewA.mesh), 'model/gltf-binary');
  }

  exportPose(): string {
    const m = this.model!;
    return JSON.stringify(
      { model: m.id, method: this.method, params: this.params, vertices: Array.from(this.cagePos), faces: Array.from(m.cage.faces) },
      null,
      1,
    );
  }

  // --- the parameter panel -------------------------------------------------------------------

  private buildGui(): void {
    const gui = new GUI({ title: 'Somigliana — 3D cage editor', width: 270 });
    gui.domElement.classList.add('panel');
    gui.domElement.id = 'gui';
    this.gui = gui;

    const model = gui.addFolder('Model');
    const names: Record<string, string> = {};
    for (const m of this.models) names[m.name] = m.name;
    this.controllers.model = model
      .add(this.modelChoice, 'model', names)
      .name('model')
      .onChange((name: string) => {
        const info = this.models.find((m) => m.name === name);
        if (!info) return;
        loadBuiltin(info)
          .then((m) => this.setModel(m))
          .catch(showError);
      });
    const actions = {
      reset: () => this.setCage(this.model!.rest),
      undo: () => this.undo(),
      redo: () => this.redo(),
      selectAll: () => this.setSelection(Array.from({ length: this.cagePos.length / 3 }, (_, i) => i)),
      clearSelection: () => this.setSelection([]),
      import: () => ui.file.click(),
      exportObj: () => download(`${this.baseName()}-${this.method}.obj`, this.exportObj(), 'model/obj'),
      exportGlb: () => this.exportGlb().catch(showError),
      exportPose: () => download(`${this.baseName()}-cage-pose.json`, this.exportPose(), 'application/json'),
      copyLink: () => {
        this.saveNow();
        navigator.clipboard?.writeText(urlFor(this.state())).then(
          () => notice('Link copied: it opens this model, deformer, parameters, cage pose and view.', 3000),
          () => notice(`Link: ${urlFor(this.state())}`, 10000),
        );
      },
    };
    model.add(actions, 'reset').name('reset to rest');
    model.add(actions, 'undo').name('undo (Ctrl+Z)');
    model.add(actions, 'redo').name('redo (Ctrl+Shift+Z)');
    this.poseFolder = model.addFolder('Poses');

    const d = gui.addFolder('Deformer');
    const methods = { Somigliana: 'somigliana', Green: 'green', 'mean value': 'mvc' };
    const view = this.guiState;
    view.method = this.method;
    view.compare = this.compare ?? 'off';
    this.controllers.method = d
      .add(view, 'method', methods)
      .name('deformer')
      .onChange((m: Method) => void this.setMethod(m));
    this.controllers.compare = d
      .add(view, 'compare', { off: 'off', ...methods })
      .name('side by side')
      .onChange((m: Method | 'off') => void this.setCompare(m === 'off' ? null : m));
    const live = (): void => {
      this.requestDeform();
      this.scheduleSave();
    };
    this.controllers.nu = d.add(this.params, 'nu', 0, 0.49, 0.01).name('ν (Poisson ratio)').onChange(live);
    this.controllers.blend = d.add(this.params, 'blend', 0, 1, 0.01).name('blend (local rotations)').onChange(live);
    this.controllers.bulging = d.add(this.params, 'bulging', ['none', 'solid-angle', 'swept-volume']).name('bulging').onChange(live);
    this.controllers.sigma = d.add(this.params, 'sigma', 0, 3, 0.05).name('σ (bulging strength)').onChange(live);

    const e = gui.addFolder('Selection');
    this.controllers.mode = e
      .add(this.modelChoice, 'mode', { 'translate (W)': 'translate', 'rotate (E)': 'rotate', 'scale (R)': 'scale' })
      .name('gizmo')
      .onChange((m: 'translate' | 'rotate' | 'scale') => this.setGizmoMode(m));
    e.add(actions, 'selectAll').name('select all (Ctrl+A)');
    e.add(actions, 'clearSelection').name('clear selection (Esc)');
    e.close();

    const f = gui.addFolder('File');
    f.add(actions, 'import').name('import mesh / cage…');
    f.add(actions, 'exportObj').name('export mesh (OBJ)');
    f.add(actions, 'exportGlb').name('export mesh (GLB)');
    f.add(actions, 'exportPose').name('export cage pose (JSON)');
    f.add(actions, 'copyLink').name('copy link to this state');
  }

  private refreshModelGui(): void {
    const m = this.model;
    if (!m || !this.poseFolder) return;
    if (m.id.startsWith('custom:')) {
      const names: Record<string, string> = {};
      for (const info of this.models) names[info.name] = info.name;
      names[m.title] = m.id;
      this.controllers.model.options(names).name('model').onChange((name: string) => {
        const info = this.models.find((x) => x.name === name);
        if (info) loadBuiltin(info).then((x) => this.setModel(x)).catch(showError);
      });
    }
    this.controllers.model.updateDisplay();
    for (const c of [...this.poseFolder.controllers]) c.destroy();
    const poses: Record<string, () => void> = {};
    for (const [name, p] of Object.entries(m.poses)) poses[name] = () => this.setCage(p);
    for (const name of Object.keys(poses)) this.poseFolder.add(poses, name).name(`pose: ${name}`);
    this.poseFolder.show(Object.keys(poses).length > 0);
  }
}

// ---------------------------------------------------------------------------------------------

/** The wasm core compiled once: the page's instance and every worker's instance are made from it. */
const wasmModule: Promise<WebAssembly.Module> = (async () => {
  const res = await fetch(wasmUrl);
  if (!res.ok) throw new SomiglianaError('wasm-load', `could not fetch the wasm core ${wasmUrl.href} (HTTP ${res.status})`);
  return WebAssembly.compile(await res.arrayBuffer());
})();

async function main(): Promise<void> {
  await init(await wasmModule);
  const editor = new Editor();
  const hooks: EditorHooks = {
    ready: false,
    get method() {
      return editor.method;
    },
    get compare() {
      return editor.compare;
    },
    get model() {
      return editor.model?.id ?? '';
    },
    get faceCount() {
      return (editor.model?.mesh.faces.length ?? 0) / 3;
    },
    handleScreen: () => editor.handleScreen(),
    checksum: () => {
      const a = editor.viewA.target?.geometry.getAttribute('position').array as Float32Array | undefined;
      let s = 0;
      if (a) for (let i = 0; i < a.length; i++) s += a[i] * (1 + (i % 7) * 0.1);
      return s;
    },
    exportObj: () => editor.exportObj(),
    stateUrl: () => urlFor(editor.state()),
    settled: () => editor.settled(),
    timeDeform: (n) => editor.timeDeform(n),
    pivotScreen: () => editor.pivotScreen(),
    setMethod: (m) => editor.setMethod(m),
    select: (indices) => editor.setSelection(indices),
    selection: () => [...editor.selection],
    cage: () => Array.from(editor.cagePos),
    applyToSelection: (step) => editor.applyGizmo(step),
  };
  window.__editor = hooks;
  await editor.start();
  await editor.settled();
  hooks.ready = true;
}

main().catch(showError);
