// What the editor shows around the views: the camera framing, the deformer labels of the
// side-by-side mode and the status line (HUD).
import { Vector3 } from 'three';
import type { Editor } from './editor.ts';
import { ui } from './page.ts';
import { METHOD_NAMES } from './precompute.ts';
import type { EditorState } from './state.ts';

/** Frames the model's rest cage, or restores a saved camera (position and target). */
export function fitCamera(ed: Editor, camera: EditorState['camera']): void {
  const p = ed.model!.rest;
  const lo = new Vector3(Infinity, Infinity, Infinity);
  const hi = new Vector3(-Infinity, -Infinity, -Infinity);
  for (let i = 0; i < p.length; i += 3) {
    lo.min(new Vector3(p[i], p[i + 1], p[i + 2]));
    hi.max(new Vector3(p[i], p[i + 1], p[i + 2]));
  }
  const centre = lo.clone().add(hi).multiplyScalar(0.5);
  const radius = hi.distanceTo(lo) / 2;
  ed.camera.near = radius / 100;
  ed.camera.far = radius * 100;
  const controls = ed.viewA.controls;
  if (camera) {
    ed.camera.position.set(camera[0], camera[1], camera[2]);
    controls.target.set(camera[3], camera[4], camera[5]);
  } else {
    ed.camera.position.copy(centre).add(new Vector3(0.55, 0.6, 1).normalize().multiplyScalar(radius * 3.2));
    controls.target.copy(centre);
  }
  controls.update();
  ed.gizmo.transform.setSize(0.8);
}

/**
 * The camera's aspect from view A; with one view on a wide screen, the picture is shifted left
 * by half the panel's width so that the model sits in the free space beside the panel.
 */
export function frameCamera(ed: Editor): void {
  const w = Math.max(1, ui.canvasA.clientWidth);
  const h = Math.max(1, ui.canvasA.clientHeight);
  const gui = ed.panel?.gui;
  const shift = !ed.compare && w > 900 && gui ? Math.round((gui.domElement.offsetWidth + 24) / 2) : 0;
  ed.camera.aspect = w / h;
  if (shift) ed.camera.setViewOffset(w, h, shift, 0, w, h);
  else ed.camera.clearViewOffset();
  ed.camera.updateProjectionMatrix();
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
    `cage ${m.rest.length / 3} vertices · coordinates ${(ed.precompute.ms / 1000).toFixed(2)} s on ${pool?.workers ?? 0} workers`;
}
