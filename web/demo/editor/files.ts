// Import and export: a mesh with its cage (or an automatic or box cage) from the import dialog,
// poses (a deformed cage as OBJ, or JSON) from the pose picker or dropped on the page, and the
// deformed mesh (OBJ, GLB), the rest and the deformed cage (OBJ) and the pose (JSON) as downloads.
// Files keep their own frame: a z-up file is turned y-up on import and back on export.
import { objPositions, parseObj, SomiglianaError, writeObj } from '../../src/index.ts';
import { autoCage } from './autocage.ts';
import type { AutoCageOptions } from './autocage.ts';
import { faceRecords } from './cagecheck.ts';
import { frameAll } from './display.ts';
import type { Editor } from './editor.ts';
import { boxCage, ImportError, readMeshFile, writeGlb, writeMeshObj } from './io.ts';
import type { MeshArrays } from './io.ts';
import { customModel, fromUp, toUp } from './models.ts';
import type { Model, UpAxis } from './models.ts';
import { clearError, clearNotices, notice, showError, ui } from './page.ts';
import { download } from '../common/page.ts';
import { bindImportDialog, openImportDialog } from './importdialog.ts';

/** What the import dialog names: the mesh, its cage file (or how to make one) and the up axis. */
export interface ImportChoice extends AutoCageOptions {
  mesh: File;
  cage: File | null;
  up: UpAxis;
  /** Without a cage file: the automatic cage or the box. */
  kind: 'auto' | 'box';
}

const cancelled = (e: unknown): boolean => e instanceof SomiglianaError && e.code === 'cancelled';

/** Reads the mesh and makes its model: with the cage file, else an automatic or box cage (said in `said`). Null when cancelled. */
async function makeModel(c: ImportChoice, said: string[]): Promise<Model | null> {
  const name = c.mesh.name;
  const raw = await readMeshFile(c.mesh);
  const mesh: MeshArrays = { ...raw, positions: fromUp(raw.positions, c.up) };
  if (c.cage) {
    const cage = await readMeshFile(c.cage);
    const origin = { name: c.cage.name, faceRecord: cage.obj ? faceRecords(cage.obj.faces) : undefined };
    return customModel(name, mesh, { positions: fromUp(cage.positions, c.up), faces: cage.faces }, { up: c.up, origin, source: { kind: 'file' } });
  }
  if (c.kind === 'auto') {
    const options = { faces: c.faces, offset: c.offset };
    let cage: MeshArrays;
    try {
      cage = await autoCage(mesh, name, options);
    } catch (e) {
      if (cancelled(e)) return null;
      throw e;
    }
    said.push(`${name}: an automatic cage of ${cage.faces.length / 3} faces was made (Cage panel: face count and offset).`);
    return customModel(name, mesh, cage, { up: c.up, origin: { name: `the automatic cage of ${name}` }, source: { kind: 'auto', ...options } });
  }
  said.push(`${name}: no cage given; a box cage was made around it. Name a cage file in the import dialog to use your own.`);
  return customModel(name, mesh, boxCage(mesh.positions), { up: c.up, origin: { name: `the box cage of ${name}` }, source: { kind: 'box' } });
}

/** Imports what the dialog names; the model replaces the current one (kept for the next visit). */
export async function importModel(ed: Editor, c: ImportChoice): Promise<void> {
  clearError();
  clearNotices();
  const said: string[] = [];
  const model = await makeModel(c, said);
  if (!model) return notice('Automatic cage cancelled; the model is unchanged.', 4000);
  if (model.cage.reoriented) said.push(`${model.origin.name}: ${model.cage.warnings.join('; ')}.`);
  // Said once the model shows (setModel puts it on screen before its precompute), not while the cage is made.
  const shown = ed.setModel(model);
  for (const text of said) notice(text, 10_000);
  await shown;
  ed.persist(model);
}

/** Makes the automatic cage again with other options (the panel's sliders) and binds the mesh to it. */
export async function rebuildAutoCage(ed: Editor, options: AutoCageOptions): Promise<void> {
  const m = ed.model;
  if (!m || m.source.kind !== 'auto' || ed.edit.active) return;
  let cage: MeshArrays;
  try {
    cage = await autoCage(m.mesh, m.title, options);
  } catch (e) {
    if (cancelled(e)) return notice('Automatic cage cancelled; the cage is unchanged.', 4000);
    throw e;
  }
  const model = customModel(m.title, m.mesh, cage, { up: m.up, origin: m.origin, source: { kind: 'auto', ...options } });
  model.id = m.id;
  await ed.setModel(model, { ...ed.state(), cage: [] });
  ed.persist(model);
}

/** The vertices of a JSON pose: `{ "vertices": [x0, y0, z0, x1, …] }` (other fields are ignored). */
function jsonPose(name: string, text: string): Float64Array {
  let data: { vertices?: unknown };
  try {
    data = JSON.parse(text) as { vertices?: unknown };
  } catch (e) {
    throw new ImportError('bad-json', `${name}: not valid JSON (${(e as Error).message})`);
  }
  const v = data?.vertices;
  if (!Array.isArray(v) || !v.every((x) => typeof x === 'number' && Number.isFinite(x))) {
    throw new ImportError('bad-pose', `${name}: a cage pose needs "vertices": [x0, y0, z0, x1, …] (finite numbers)`);
  }
  if (v.length % 3 !== 0) throw new ImportError('bad-pose', `${name}: "vertices" has ${v.length} numbers, not a multiple of 3`);
  return Float64Array.from(v as number[]);
}

/**
 * Applies a pose file (one undo step): a deformed cage as OBJ (the rest cage's vertices, same
 * count and order) or JSON. The camera then frames the deformed model.
 */
export async function loadPose(ed: Editor, file: File): Promise<void> {
  const m = ed.model;
  if (!m) return;
  if (ed.edit.active) throw new ImportError('cage-edit', `${file.name}: a pose moves the bound cage; bind the edited cage first`);
  const text = await file.text();
  let pose: Float64Array;
  if (/\.json$/i.test(file.name)) pose = jsonPose(file.name, text);
  else if (/\.obj$/i.test(file.name)) pose = objPositions(parseObj(text, file.name), 3);
  else throw new ImportError('unsupported-format', `${file.name}: a pose is a deformed cage as OBJ, or JSON`);
  const n = m.rest.length / 3;
  if (pose.length !== m.rest.length) {
    throw new ImportError(
      'vertex-count-mismatch',
      `${file.name}: the pose has ${pose.length / 3} vertices, the rest cage (${m.origin.name}) has ${n}; a pose lists the rest cage's vertices in the same order`,
    );
  }
  ed.setCage(fromUp(pose, m.up));
  await ed.calm();
  frameAll(ed);
  await ed.calm();
}

/** The deformed mesh of view A as OBJ text (in the file's frame). */
export function exportObj(ed: Editor): string {
  const m = ed.model!;
  const pos = ed.viewA.target!.geometry.getAttribute('position').array as Float32Array;
  return writeMeshObj(m.mesh, toUp(pos, m.up), (d, p) => writeObj(d, p), m.title);
}

/** A cage as OBJ text (in the file's frame): the rest cage, or the current pose. */
export function exportCage(ed: Editor, which: 'rest' | 'deformed'): string {
  const m = ed.model!;
  const editing = ed.edit.active;
  const p = toUp(which === 'rest' && !editing ? m.rest : ed.cagePos, m.up);
  const faces = editing ? ed.edit.faces : m.cage.faces;
  const lines = [`# ${which === 'rest' || editing ? 'rest' : 'deformed'} cage of ${m.title}, written by the Somigliana editor (${p.length / 3} vertices, ${faces.length / 3} faces)`];
  for (let i = 0; i < p.length; i += 3) lines.push(`v ${p[i]} ${p[i + 1]} ${p[i + 2]}`);
  for (let f = 0; f < faces.length; f += 3) lines.push(`f ${faces[f] + 1} ${faces[f + 1] + 1} ${faces[f + 2] + 1}`);
  return `${lines.join('\n')}\n`;
}

/** The current cage pose, with the model, deformer and parameters, as JSON (in the file's frame). */
export function exportPose(ed: Editor): string {
  const m = ed.model!;
  const vertices = Array.from(toUp(ed.cagePos, m.up));
  return JSON.stringify({ model: m.id, method: ed.method, params: ed.params, vertices, faces: Array.from(m.cage.faces) }, null, 1);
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

export function downloadCage(ed: Editor, which: 'rest' | 'deformed'): void {
  download(`${baseName(ed)}-${which}-cage.obj`, exportCage(ed, which), 'model/obj');
}

/** The pose picker, and drag-and-drop anywhere on the page: poses apply, meshes open the import dialog. */
export function bindImport(ed: Editor): void {
  bindImportDialog(ed);
  ui.poseFile.addEventListener('change', () => {
    const file = ui.poseFile.files?.[0];
    ui.poseFile.value = '';
    if (file) ed.track(loadPose(ed, file));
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
    const poses = files.filter((f) => /\.json$/i.test(f.name));
    const meshes = files.filter((f) => !/\.json$/i.test(f.name));
    ed.track(
      (async () => {
        for (const f of poses) await loadPose(ed, f);
        if (meshes.length) openImportDialog(meshes);
      })(),
    );
  });
}
