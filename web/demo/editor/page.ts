// The editor page's elements, its error panel and its transient notices.
import { element, errorPanel } from '../common/page.ts';

const el = <T extends HTMLElement>(id: string, type: new () => T): T => element('editor', id, type);

export const ui = {
  views: el('views', HTMLDivElement),
  canvasA: el('view', HTMLCanvasElement),
  canvasB: el('view2', HTMLCanvasElement),
  labelA: el('label-a', HTMLDivElement),
  labelB: el('label-b', HTMLDivElement),
  hud: el('hud', HTMLDivElement),
  progress: el('progress', HTMLDivElement),
  progressText: el('progress-text', HTMLSpanElement),
  progressBar: el('progress-bar', HTMLProgressElement),
  progressCancel: el('progress-cancel', HTMLButtonElement),
  error: el('error', HTMLDivElement),
  errorTitle: el('error-title', HTMLElement),
  errorMessage: el('error-message', HTMLSpanElement),
  errorClose: el('error-close', HTMLButtonElement),
  notice: el('notice', HTMLDivElement),
  drop: el('drop', HTMLDivElement),
  box: el('box', HTMLDivElement),
  poseFile: el('pose-file', HTMLInputElement),
  cageStatus: el('cage-status', HTMLDivElement),
  dialog: el('import-dialog', HTMLDialogElement),
  dialogForm: el('import-form', HTMLFormElement),
  importMesh: el('import-mesh', HTMLInputElement),
  importCage: el('import-cage', HTMLInputElement),
  importCageClear: el('import-cage-clear', HTMLButtonElement),
  importSwap: el('import-swap', HTMLButtonElement),
  importUp: el('import-up', HTMLSelectElement),
  importNoCage: el('import-nocage', HTMLFieldSetElement),
  importKindAuto: el('import-kind-auto', HTMLInputElement),
  importKindBox: el('import-kind-box', HTMLInputElement),
  importAutoOptions: el('import-auto-options', HTMLSpanElement),
  importFaces: el('import-faces', HTMLInputElement),
  importFacesValue: el('import-faces-value', HTMLOutputElement),
  importOffset: el('import-offset', HTMLInputElement),
  importOffsetValue: el('import-offset-value', HTMLOutputElement),
  importHint: el('import-hint', HTMLParagraphElement),
  importCancel: el('import-cancel', HTMLButtonElement),
};

const errors = errorPanel({ panel: ui.error, title: ui.errorTitle, message: ui.errorMessage, close: ui.errorClose });

/** Shows an error in the page's error panel, with the typed error's code. */
export const showError = errors.show;
export const clearError = errors.hide;

/**
 * A message in the notice stack (the dock above the status line) for `ms` milliseconds. The
 * same text again renews its notice rather than stacking a copy; at most four show at once.
 */
export function notice(text: string, ms = 5000): void {
  for (const n of ui.notice.querySelectorAll('.notice')) if (n.textContent === text) n.remove();
  const n = document.createElement('div');
  n.className = 'notice';
  n.textContent = text;
  ui.notice.append(n);
  while (ui.notice.children.length > 4) ui.notice.firstElementChild?.remove();
  ui.notice.hidden = false;
  window.setTimeout(() => {
    n.remove();
    if (!ui.notice.childElementCount) ui.notice.hidden = true;
  }, ms);
}

/** Removes every notice (a new import: what was said about the previous one no longer holds). */
export function clearNotices(): void {
  ui.notice.replaceChildren();
  ui.notice.hidden = true;
}
