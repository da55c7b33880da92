// The teaching tool's page elements and its error panel.
import type { Method } from '../../src/index.ts';
import { element, errorPanel } from '../common/page.ts';

const el = <T extends HTMLElement>(id: string, type: new () => T): T => element('teach', id, type);

export const ui = {
  modeDraw: el('mode-draw', HTMLButtonElement),
  modeEdit: el('mode-edit', HTMLButtonElement),
  modeDeform: el('mode-deform', HTMLButtonElement),
  preset: el('preset', HTMLSelectElement),
  content: el('content', HTMLSelectElement),
  image: el('image', HTMLInputElement),
  pick: el('pick', HTMLSelectElement),
  field: el('show-field', HTMLInputElement),
  normals: el('show-normals', HTMLInputElement),
  tractions: el('show-tractions', HTMLInputElement),
  ghost: el('show-ghost', HTMLInputElement),
  nu: el('nu', HTMLInputElement),
  blend: el('blend', HTMLInputElement),
  sigma: el('sigma', HTMLInputElement),
  bulging: el('bulging', HTMLSelectElement),
  rotations: el('rotations', HTMLSelectElement),
  nuValue: el('nu-value', HTMLOutputElement),
  blendValue: el('blend-value', HTMLOutputElement),
  sigmaValue: el('sigma-value', HTMLOutputElement),
  reset: el('reset', HTMLButtonElement),
  undo: el('undo', HTMLButtonElement),
  redo: el('redo', HTMLButtonElement),
  share: el('share', HTMLButtonElement),
  shareBox: el('share-box', HTMLElement),
  shareUrl: el('share-url', HTMLInputElement),
  shareNote: el('share-note', HTMLParagraphElement),
  introOpen: el('intro-open', HTMLButtonElement),
  intro: el('intro', HTMLDivElement),
  introClose: el('intro-close', HTMLButtonElement),
  introDemo: el('intro-demo', HTMLButtonElement),
  ctxMenu: el('ctx-menu', HTMLDivElement),
  panels: el('panels', HTMLElement),
  panelTabs: el('panel-tabs', HTMLDivElement),
  stepGlossary: el('step-glossary', HTMLDivElement),
  exportPng: el('export-png', HTMLButtonElement),
  exportSvg: el('export-svg', HTMLButtonElement),
  stepPrev: el('step-prev', HTMLButtonElement),
  stepNext: el('step-next', HTMLButtonElement),
  stepButtons: el('step-buttons', HTMLSpanElement),
  stepTitle: el('step-title', HTMLHeadingElement),
  stepShows: el('step-shows', HTMLParagraphElement),
  stepFormula: el('step-formula', HTMLDivElement),
  stepNumbers: el('step-numbers', HTMLDivElement),
  validation: el('validation', HTMLElement),
  validationTitle: el('validation-title', HTMLDivElement),
  validationMessage: el('validation-message', HTMLDivElement),
  error: el('error', HTMLElement),
  errorTitle: el('error-title', HTMLHeadingElement),
  errorMessage: el('error-message', HTMLPreElement),
  canvases: {
    mvc: el('panel-mvc', HTMLCanvasElement),
    green: el('panel-green', HTMLCanvasElement),
    somigliana: el('panel-somigliana', HTMLCanvasElement),
  } as Record<Method, HTMLCanvasElement>,
};

/** Every error shown so far, as `title: message` (the test hooks read it). */
export const shownErrors: string[] = [];

/** Shows an error in the page's error panel. Library errors (typed, with a code) are expected user errors: no console. */
export const showError = errorPanel(
  { panel: ui.error, title: ui.errorTitle, message: ui.errorMessage },
  { onShow: (line) => shownErrors.push(line) },
).show;
