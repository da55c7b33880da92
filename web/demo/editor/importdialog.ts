// The import dialog: the user names the mesh file, the cage file (optional) and the up axis;
// without a cage, the automatic cage (face count and offset) or a box. Files dropped on the page
// open it with the larger file as the mesh and the other as the cage ("swap" exchanges them).
import { AUTO_DEFAULTS, FACE_RANGE, OFFSET_RANGE } from './autocage.ts';
import type { Editor } from './editor.ts';
import { importModel } from './files.ts';
import { ui } from './page.ts';

let editor: Editor | null = null;

function setFile(input: HTMLInputElement, file: File | null): void {
  const dt = new DataTransfer();
  if (file) dt.items.add(file);
  input.files = dt.files;
}

/** Shows the options that apply: the cage kind only without a cage file, the sliders only for the automatic cage. */
function sync(): void {
  const noCage = !ui.importCage.files?.length;
  ui.importNoCage.disabled = !noCage;
  ui.importNoCage.classList.toggle('off', !noCage);
  ui.importAutoOptions.hidden = !ui.importKindAuto.checked;
  ui.importFacesValue.textContent = ui.importFaces.value;
  ui.importOffsetValue.textContent = `${(100 * Number(ui.importOffset.value)).toFixed(1)} % of the diagonal`;
  ui.importSwap.disabled = !ui.importMesh.files?.length || noCage;
  ui.importHint.textContent = ui.importMesh.files?.length ? '' : 'Choose the mesh to deform (OBJ, PLY, STL, glTF or GLB).';
}

/** Opens the dialog; `files` (dropped) fill the mesh and cage fields. */
export function openImportDialog(files: File[] = []): void {
  if (files.length) {
    const sorted = [...files].sort((a, b) => b.size - a.size);
    setFile(ui.importMesh, sorted[0]);
    setFile(ui.importCage, sorted[1] ?? null);
  }
  sync();
  if (!ui.dialog.open) ui.dialog.showModal();
}

/** Wires the dialog to the editor (once). */
export function bindImportDialog(ed: Editor): void {
  editor = ed;
  Object.assign(ui.importFaces, { min: String(FACE_RANGE.min), max: String(FACE_RANGE.max), step: String(FACE_RANGE.step), value: String(AUTO_DEFAULTS.faces) });
  Object.assign(ui.importOffset, { min: String(OFFSET_RANGE.min), max: String(OFFSET_RANGE.max), step: String(OFFSET_RANGE.step), value: String(AUTO_DEFAULTS.offset) });
  ui.importKindAuto.checked = true;
  for (const el of [ui.importMesh, ui.importCage, ui.importKindAuto, ui.importKindBox, ui.importFaces, ui.importOffset]) {
    el.addEventListener('input', sync);
    el.addEventListener('change', sync);
  }
  ui.importCageClear.addEventListener('click', () => {
    setFile(ui.importCage, null);
    sync();
  });
  ui.importSwap.addEventListener('click', () => {
    const [mesh, cage] = [ui.importMesh.files?.[0] ?? null, ui.importCage.files?.[0] ?? null];
    setFile(ui.importMesh, cage);
    setFile(ui.importCage, mesh);
    sync();
  });
  ui.importCancel.addEventListener('click', () => ui.dialog.close());
  ui.dialogForm.addEventListener('submit', (ev) => {
    ev.preventDefault();
    const mesh = ui.importMesh.files?.[0];
    if (!mesh) {
      sync();
      return;
    }
    ui.dialog.close();
    const choice = {
      mesh,
      cage: ui.importCage.files?.[0] ?? null,
      up: ui.importUp.value === 'z' ? ('z' as const) : ('y' as const),
      kind: ui.importKindAuto.checked ? ('auto' as const) : ('box' as const),
      faces: Number(ui.importFaces.value),
      offset: Number(ui.importOffset.value),
    };
    editor?.track(importModel(editor, choice));
  });
}
