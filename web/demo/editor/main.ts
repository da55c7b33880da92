// Somigliana — the 3D cage editor. A sample model and its cage open at once; drag the cage's
// handles (or move a selection with the gizmo) and the mesh follows, deformed by Somigliana,
// Green or mean value coordinates computed off the main thread by a pool of Web Workers.
// The page uses the library as a user would: its public entry, the worker pool and the three.js adapter.
//
// This file starts the page and exposes the test hooks; editor.ts holds the state and its flow.
import { init, compileWasm } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import { Editor } from './editor.ts';
import { exportObj } from './files.ts';
import type { GizmoStep } from './gizmo.ts';
import { Vector3 } from 'three';
import { layoutPage } from './layout.ts';
import { showError, ui } from './page.ts';
import { urlFor } from './state.ts';

/** What the browser tests read and drive; `ready` turns true once the first model is on screen. */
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
  /** One gizmo drag of the current selection in one step (rotate or scale mode; see `Gizmo.apply`). */
  applyToSelection(step: GizmoStep): void;
  /** The cage's faces (the edited ones in the cage edit mode) and the bound model's rest cage. */
  cageFaces(): number[];
  restCage(): number[];
  /** The mesh as drawn in view A (flat xyz, the editor's y-up frame). */
  meshPositions(): number[];
  readonly editing: boolean;
  /** Cage faces drawn marked (red: invalid rest cage; amber: a pose's warning). */
  readonly marked: number;
  /** World points (flat xyz) in CSS pixels of view A, with the camera as drawn. */
  project(points: number[]): { x: number; y: number }[];
  camera(): { position: number[]; target: number[] };
  /** The colours of view A's handles (flat rgb, 0…1). */
  handleColours(): number[];
  /** The 3D cursor (the pivot of 'cursor' transforms), world xyz. */
  cursor(): number[];
  /** Whether the pointer is over one of the gizmo's handles (it would take a press there, but for a cage handle's). */
  readonly gizmoHovered: boolean;
  /** The influence view's painted vertex and its weight per mesh point (null: not computed), once on screen. */
  influence(method?: Method): Promise<{ vertex: number; weights: number[] } | null>;
  /** Wall time (ms) of the current model's precompute for `method` (default: the current one); NaN before it. */
  precomputeMs(method?: Method): number;
}

declare global {
  interface Window {
    __editor?: EditorHooks;
  }
}

function hooks(editor: Editor): EditorHooks {
  return {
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
    handleScreen: () => editor.picking.handleScreen(),
    checksum: () => {
      const a = editor.viewA.target?.geometry.getAttribute('position').array as Float32Array | undefined;
      let s = 0;
      if (a) for (let i = 0; i < a.length; i++) s += a[i] * (1 + (i % 7) * 0.1);
      return s;
    },
    exportObj: () => exportObj(editor),
    stateUrl: () => urlFor(editor.state()),
    settled: () => editor.settled(),
    timeDeform: (n) => timeDeform(editor, n),
    pivotScreen: () => editor.gizmo.screen(),
    setMethod: (m) => editor.setMethod(m),
    select: (indices) => editor.setSelection(indices),
    selection: () => [...editor.selection],
    cage: () => Array.from(editor.cagePos),
    applyToSelection: (step) => editor.gizmo.apply(step),
    cageFaces: () => Array.from(editor.edit.active ? editor.edit.faces : (editor.model?.cage.faces ?? [])),
    restCage: () => Array.from(editor.model?.rest ?? []),
    meshPositions: () => Array.from(editor.viewA.target?.geometry.getAttribute('position').array ?? []),
    get editing() {
      return editor.edit.active;
    },
    get marked() {
      return editor.viewA.markedCount;
    },
    project: (points) => {
      editor.frameCamera();
      editor.camera.updateMatrixWorld();
      const v = new Vector3();
      const out: { x: number; y: number }[] = [];
      for (let i = 0; i < points.length; i += 3) {
        v.set(points[i], points[i + 1], points[i + 2]).project(editor.camera);
        out.push({ x: ((v.x + 1) / 2) * ui.canvasA.clientWidth, y: ((1 - v.y) / 2) * ui.canvasA.clientHeight });
      }
      return out;
    },
    camera: () => ({ position: editor.camera.position.toArray(), target: editor.viewA.controls.target.toArray() }),
    cursor: () => editor.tools.cursor.toArray(),
    handleColours: () => Array.from(editor.viewA.cage?.handles.geometry.getAttribute('color').array ?? []),
    get gizmoHovered() {
      return editor.gizmo.hovered;
    },
    precomputeMs: (method) => editor.precompute.times.get(method ?? editor.method) ?? NaN,
    influence: async (method) => {
      const inf = editor.tools.influence;
      await inf.ready();
      const w = inf.column(inf.vertex(), method);
      return w ? { vertex: inf.vertex(), weights: Array.from(w) } : null;
    },
  };
}

/** Median wall time (ms) of `n` deformations of the current cage by the main pool, nothing drawn. */
async function timeDeform(ed: Editor, n: number): Promise<number> {
  const pool = ed.precompute.get(ed.method);
  if (!pool) return NaN;
  const times: number[] = [];
  const out = new Float32Array(3 * pool.count);
  for (let i = 0; i < n; i++) {
    const t0 = performance.now();
    await pool.deform(ed.cagePos, ed.params, out);
    times.push(performance.now() - t0);
  }
  times.sort((a, b) => a - b);
  return times[Math.floor(times.length / 2)];
}

async function main(): Promise<void> {
  // The wasm core is compiled once: the page's instance and every worker's are made from it.
  await init(await compileWasm());
  layoutPage();
  const editor = new Editor();
  const h = hooks(editor);
  window.__editor = h;
  await editor.start();
  await editor.settled();
  h.ready = true;
}

main().catch(showError);
