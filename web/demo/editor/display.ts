// What the editor shows around the views: the camera framing, the deformer labels of the
// side-by-side mode and the status line (HUD).
import { Box3, Vector3 } from 'three';
import type { Editor } from './editor.ts';
import { ui } from './page.ts';
import { METHOD_NAMES } from './precompute.ts';
import type { EditorState } from './state.ts';

/** Frames the model (mesh and cage) from the front, above and right, or restores a saved camera (position and target), reframed if the model is out of view. */
export function fitCamera(ed: Editor, camera: EditorState['camera']): void {
  ed.gizmo.transform.setSize(0.8);
  if (!camera) return frameAll(ed, new Vector3(0.55, 0.6, 1));
  const radius = grow(new Box3(), ed.model!.rest).getSize(new Vector3()).length() / 2;
  ed.camera.near = radius / 100;
  ed.camera.far = radius * 100;
  ed.camera.position.set(camera[0], camera[1], camera[2]);
  ed.viewA.controls.target.set(camera[3], camera[4], camera[5]);
  ed.viewA.controls.update();
  keepInView(ed); // a camera saved on a wider screen may leave the model out of this one
}

/** The camera's aspect from view A (the views lie beside the panel: layout.ts). */
export function frameCamera(ed: Editor): void {
  const w = Math.max(1, ui.canvasA.clientWidth);
  const h = Math.max(1, ui.canvasA.clientHeight);
  ed.camera.aspect = w / h;
  ed.camera.clearViewOffset();
  ed.camera.updateProjectionMatrix();
}

/** The box of flat xyz points (all of them, or the vertices `only`), grown by `into`. */
function grow(into: Box3, p: ArrayLike<number>, only?: Iterable<number>): Box3 {
  const v = new Vector3();
  if (only) for (const i of only) into.expandByPoint(v.set(p[3 * i], p[3 * i + 1], p[3 * i + 2]));
  else for (let i = 0; i < p.length; i += 3) into.expandByPoint(v.set(p[i], p[i + 1], p[i + 2]));
  return into;
}

/**
 * Points the camera at `box` from `direction` (default: the current one) and moves it back until
 * the box's bounding sphere fits view A, with a margin.
 */
export function frameBox(ed: Editor, box: Box3, direction?: Vector3): void {
  if (box.isEmpty()) return;
  const controls = ed.viewA.controls;
  const dir = (direction ?? ed.camera.position.clone().sub(controls.target)).normalize();
  if (!Number.isFinite(dir.x) || dir.lengthSq() === 0) dir.set(0, 0, 1);
  const centre = box.getCenter(new Vector3());
  const radius = Math.max(box.getSize(new Vector3()).length() / 2, 1e-9);
  const w = Math.max(1, ui.canvasA.clientWidth);
  const h = Math.max(1, ui.canvasA.clientHeight);
  const halfV = (ed.camera.fov * Math.PI) / 360;
  const halfH = Math.atan(Math.tan(halfV) * (w / h));
  const distance = (1.08 * radius) / Math.sin(Math.min(halfV, halfH));
  ed.camera.near = radius / 100;
  ed.camera.far = (distance + radius) * 100;
  ed.camera.position.copy(centre).addScaledVector(dir, distance);
  controls.target.copy(centre);
  controls.update();
  ed.needsRender = true;
  ed.scheduleSave();
}

/** The box of the whole model: the mesh as drawn (deformed) and the cage. */
function modelBox(ed: Editor): Box3 {
  const box = grow(new Box3(), ed.cagePos);
  const mesh = ed.viewA.target?.geometry.getAttribute('position');
  if (mesh) grow(box, mesh.array);
  return box;
}

/** Frames the whole model. */
export function frameAll(ed: Editor, direction?: Vector3): void {
  frameBox(ed, modelBox(ed), direction);
}

/** Frames the whole model when some corner of its box is out of view A. */
export function keepInView(ed: Editor): void {
  frameCamera(ed);
  ed.camera.updateMatrixWorld();
  const box = modelBox(ed);
  const v = new Vector3();
  const w = ui.canvasA.clientWidth;
  for (let c = 0; c < 8; c++) {
    v.set(c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y, c & 4 ? box.max.z : box.min.z).project(ed.camera);
    const x = ((v.x + 1) / 2) * ui.canvasA.clientWidth;
    if (v.z > 1 || Math.abs(v.y) > 1 || x < 0 || x > w) return frameAll(ed);
  }
}

/** Frames the selected cage vertices (the whole model when nothing is selected). */
export function frameSelection(ed: Editor): void {
  if (ed.selection.size === 0) return frameAll(ed);
  const box = grow(new Box3(), ed.cagePos, ed.selection);
  // A single vertex: a box a tenth of the cage's size around it.
  const size = grow(new Box3(), ed.cagePos).getSize(new Vector3()).length();
  if (box.getSize(new Vector3()).length() < 0.1 * size) box.expandByScalar(0.05 * size);
  frameBox(ed, box);
}

/** The views along the axes, as Blender's numpad 1 / 3 / 7: front (from +z), side (from +x), top (from +y). */
export const VIEWS = { front: new Vector3(0, 0, 1), side: new Vector3(1, 0, 0), top: new Vector3(0, 1, 1e-6) } as const;

export function viewFrom(ed: Editor, view: keyof typeof VIEWS): void {
  frameAll(ed, VIEWS[view].clone());
}

/** The deformer names over the views (shown in the side-by-side mode). */
export function updateLabels(ed: Editor): void {
  ui.labelA.textContent = METHOD_NAMES[ed.method];
  ui.labelB.textContent = ed.compare ? METHOD_NAMES[ed.compare] : '';
  ui.labelA.hidden = ed.compare === null;
}

const ms = (x: number | null): string => (x === null ? '—' : `${x.toFixed(1)} ms`);
const seconds = (x: number | undefined): string => (x === undefined ? 'not computed' : `${(x / 1000).toFixed(2)} s`);

/**
 * The status line: each view's deformer and its last deformation time, the draw time of a frame
 * and the frame rate (or "idle" when nothing was drawn in the last second), the model, and the
 * precompute: its progress while it runs, else each deformer's time and the pool's workers.
 */
export function updateHud(ed: Editor, fps: number): void {
  const m = ed.model;
  if (!m) return;
  const pc = ed.precompute;
  const views = [`${METHOD_NAMES[ed.method]}: deform ${ms(ed.frames.deformMs)}`];
  if (ed.compare) views.push(`${METHOD_NAMES[ed.compare]}: deform ${ms(ed.frames.deformMsB)}`);
  const drawing = fps > 0 ? `render ${ed.frames.renderMs.toFixed(1)} ms · ${fps} fps` : `render ${ed.frames.renderMs.toFixed(1)} ms · idle`;
  const cage = ed.edit.active ? `${ed.cagePos.length / 3} vertices (editing)` : `${m.rest.length / 3} vertices`;
  let coords: string;
  const run = pc.current;
  if (run) {
    coords = `computing ${METHOD_NAMES[run.method]} coordinates: ${run.done.toLocaleString('en')} / ${run.n.toLocaleString('en')} points`;
  } else {
    const used = ed.compare && ed.compare !== ed.method ? [ed.method, ed.compare] : [ed.method];
    const pool = pc.get(ed.method);
    const times = used.map((k) => `${METHOD_NAMES[k]} ${seconds(pc.times.get(k))}`).join(', ');
    coords = `coordinates ${times}${pool ? ` on ${pool.workers} workers` : ''}${pc.backend ? ` · deforms on ${pc.backend}` : ''}`;
  }
  ui.hud.textContent =
    `${views.join(' | ')} · ${drawing}\n` +
    `${m.title}: ${(m.mesh.positions.length / 3).toLocaleString('en')} vertices, ${(m.mesh.faces.length / 3).toLocaleString('en')} faces · ` +
    `cage ${cage} · ${coords}`;
}
