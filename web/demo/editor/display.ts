// What the editor shows around the views: the camera framing, the deformer labels of the
// side-by-side mode and the status line (HUD).
import { Box3, Vector3 } from 'three';
import type { Editor } from './editor.ts';
import { ui } from './page.ts';
import { METHOD_NAMES } from './precompute.ts';
import type { EditorState } from './state.ts';

/** Frames the model (mesh and cage) from the front, above and right, or restores a saved camera (position and target). */
export function fitCamera(ed: Editor, camera: EditorState['camera']): void {
  ed.gizmo.transform.setSize(0.8);
  if (!camera) return frameAll(ed, new Vector3(0.55, 0.6, 1));
  const radius = grow(new Box3(), ed.model!.rest).getSize(new Vector3()).length() / 2;
  ed.camera.near = radius / 100;
  ed.camera.far = radius * 100;
  ed.camera.position.set(camera[0], camera[1], camera[2]);
  ed.viewA.controls.target.set(camera[3], camera[4], camera[5]);
  ed.viewA.controls.update();
}

/**
 * The camera's aspect from view A; with one view on a wide screen, the picture is shifted left
 * by half the panel's width so that the model sits in the free space beside the panel.
 */
export function frameCamera(ed: Editor): void {
  const w = Math.max(1, ui.canvasA.clientWidth);
  const h = Math.max(1, ui.canvasA.clientHeight);
  const shift = panelShift(ed);
  ed.camera.aspect = w / h;
  if (shift) ed.camera.setViewOffset(w, h, shift, 0, w, h);
  else ed.camera.clearViewOffset();
  ed.camera.updateProjectionMatrix();
}

/** How far the picture is shifted left (CSS pixels) to keep the model beside the panel. */
function panelShift(ed: Editor): number {
  const gui = ed.panel?.gui;
  return !ed.compare && ui.canvasA.clientWidth > 900 && gui ? Math.round((gui.domElement.offsetWidth + 24) / 2) : 0;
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
 * the box's bounding sphere fits the free part of view A (beside the panel), with a margin.
 */
export function frameBox(ed: Editor, box: Box3, direction?: Vector3): void {
  if (box.isEmpty()) return;
  const controls = ed.viewA.controls;
  const dir = (direction ?? ed.camera.position.clone().sub(controls.target)).normalize();
  if (!Number.isFinite(dir.x) || dir.lengthSq() === 0) dir.set(0, 0, 1);
  const centre = box.getCenter(new Vector3());
  const radius = Math.max(box.getSize(new Vector3()).length() / 2, 1e-9);
  const w = Math.max(1, ui.canvasA.clientWidth - 2 * panelShift(ed));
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

/** Frames the whole model when some corner of its box is out of the free part of view A. */
export function keepInView(ed: Editor): void {
  frameCamera(ed);
  ed.camera.updateMatrixWorld();
  const box = modelBox(ed);
  const v = new Vector3();
  const w = ui.canvasA.clientWidth - 2 * panelShift(ed);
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

/** The status line: deformers, deformation time, frame rate, model and precompute figures. */
export function updateHud(ed: Editor, fps: number): void {
  const m = ed.model;
  if (!m) return;
  const pool = ed.precompute.get(ed.method);
  ui.hud.textContent =
    `${METHOD_NAMES[ed.method]}${ed.compare ? ` | ${METHOD_NAMES[ed.compare]}` : ''} · deform ${ed.deformMs.toFixed(1)} ms · ${fps} fps\n` +
    `${m.title}: ${(m.mesh.positions.length / 3).toLocaleString('en')} vertices, ${(m.mesh.faces.length / 3).toLocaleString('en')} faces · ` +
    `cage ${ed.edit.active ? `${ed.cagePos.length / 3} vertices (editing)` : `${m.rest.length / 3} vertices`} · coordinates ${(ed.precompute.ms / 1000).toFixed(2)} s on ${pool?.workers ?? 0} workers${ed.precompute.backend ? ` · deforms on ${ed.precompute.backend}` : ''}`;
}
