// Import and export: meshes and cages from the file picker or dropped anywhere on the page,
// cage poses (JSON), and the deformed mesh as OBJ or GLB.
import { writeObj } from '../../src/index.ts';
import type { Editor } from './editor.ts';
import { boxCage, ImportError, readMeshFile, writeGlb, writeMeshObj } from './io.ts';
import { customModel } from './models.ts';
import type { Model } from './models.ts';
import { clearError, notice, showError, ui } from './page.ts';
import { storeModel } from './state.ts';
import { download } from '../common/page.ts';

/**
 * Imports dropped or picked files: cage poses (.json) apply to the current cage; one mesh gets a
 * box cage, a mesh and a cage (the file named *cage*, else the one with fewer vertices) go
 * together, and a cage alone replaces the current model's cage.
 */
export async function importFiles(ed: Editor, files: File[]): Promise<void> {
  clearError();
  const poses = files.filter((f) => /\.json$/i.test(f.name));
  const meshes = files.filter((f) => !/\.json$/i.test(f.name));
  for (const f of poses) importPose(ed, f.name, await f.text());
  if (meshes.length === 0) return;
  if (meshes.length > 2) throw new ImportError('too-many-files', `drop one mesh, or a mesh and its cage (${meshes.length} files were given)`);
  const read = await Promise.all(meshes.map((f) => readMeshFile(f)));
  let model: Model;
  if (meshes.length === 2) {
    let cageAt = meshes.findIndex((f) => /cage/i.test(f.name));
    if (cageAt < 0) cageAt = read[0].positions.length <= read[1].positions.length ? 0 : 1;
    const meshAt = 1 - cageAt;
    model = customModel(meshes[meshAt].name, read[meshAt], read[cageAt]);
  } else if (/cage/i.test(meshes[0].name) && ed.model) {
    model = customModel(ed.model.title, ed.model.mesh, read[0]);
    model.id = ed.model.id.startsWith('custom:') ? ed.model.id : `custom:${ed.model.title}`;
  } else {
    model = customModel(meshes[0].name, read[0], boxCage(read[0].positions));
    notice(`${meshes[0].name}: no cage given; a box cage was made around it. Drop a mesh and its cage together to use your own.`, 8000);
  }
  await ed.setModel(model);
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

/** Applies a cage pose `{ "vertices": [x0, y0, z0, …] }` (one undo step). */
export function importPose(ed: Editor, name: string, text: string): void {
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
  if (v.length !== ed.cagePos.length) {
    throw new ImportError('vertex-count-mismatch', `${name}: the pose has ${v.length / 3} vertices, this cage has ${ed.cagePos.length / 3}`);
  }
  ed.setCage(Float64Array.from(v as number[]));
}

/** The deformed mesh of view A as OBJ text. */
export function exportObj(ed: Editor): string {
  const m = ed.model!;
  const pos = ed.viewA.target!.geometry.getAttribute('position').array as Float32Array;
  return writeMeshObj(m.mesh, pos, (d, p) => writeObj(d, p), m.title);
}

/** The current cage pose, with the model, deformer and parameters, as JSON. */
export function exportPose(ed: Editor): string {
  const m = ed.model!;
  return JSON.stringify(
    { model: m.id, method: ed.method, params: ed.params, vertices: Array.from(ed.cagePos), faces: Array.from(m.cage.faces) },
    null,
    1,
  );
}

function baseName(ed: Editor): string {
  return (ed.model?.title ?? 'model').replace(/\.[a-z0-9]+$/i, '');
}

export function downloadObj(ed: Editor): void {
  download(`${baseName(ed)}-${ed.method}.obj`, exportObj(ed), 'model/obj');
}

export async function downloadGlb(ed: Editor): Promise<void> {
  if (!ed.viewA.mesh) return;
  download(`${baseName(ed)}-${ed.method}.glb`, await writeGlb(ed.viewA.mesh), 'model/gltf-binary');
}

export function downloadPose(ed: Editor): void {
  download(`${baseName(ed)}-cage-pose.json`, exportPose(ed), 'application/json');
}

/** The file picker and drag-and-drop anywhere on the page. */
export function bindImport(ed: Editor): void {
  ui.file.addEventListener('change', () => {
    const files = Array.from(ui.file.files ?? []);
    ui.file.value = '';
    if (files.length) importFiles(ed, files).catch(showError);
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
    if (files.length) importFiles(ed, files).catch(showError);
  });
}
