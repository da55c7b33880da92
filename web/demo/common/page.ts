// What every demo page needs around its drawing: typed lookup of its elements, the error panel,
// downloads, and the deformation controls (ν, blend, σ, bulging) of the 2D pages.
import { SomiglianaError } from '../../src/index.ts';
import type { Bulging, DeformParams, Rotations } from '../../src/index.ts';

/** The element `#id`, checked to be a `type`; `page` names the page in the error when it is missing. */
export function element<T extends HTMLElement>(page: string, id: string, type: new () => T): T {
  const el = document.getElementById(id);
  if (!(el instanceof type)) throw new Error(`${page}: element #${id} is missing from the page`);
  return el;
}

/** Errors the user caused (bad file, bad cage): typed, with a code; shown, not logged as console errors. */
export function isExpected(e: unknown): boolean {
  return e instanceof SomiglianaError || (e instanceof Error && typeof (e as { code?: unknown }).code === 'string');
}

/** The page's error panel: a title (the error's name and code), a message and an optional close button. */
export interface ErrorPanelElements {
  panel: HTMLElement;
  title: HTMLElement;
  message: HTMLElement;
  close?: HTMLButtonElement;
}

export interface ErrorPanel {
  /** Shows an error in the panel, its code in the title. */
  show(e: unknown): void;
  hide(): void;
}

/**
 * Wires the error panel: uncaught errors and rejections of the page show in it. Unexpected
 * errors (not typed) also go to the console; `logAll` logs the typed ones too. `onShow` sees
 * each shown error as `title: message`.
 */
export function errorPanel(el: ErrorPanelElements, options: { logAll?: boolean; onShow?: (line: string) => void } = {}): ErrorPanel {
  const show = (e: unknown): void => {
    const err = e instanceof Error ? e : new Error(String(e));
    const code = (err as { code?: unknown }).code;
    const title = typeof code === 'string' ? `${err.name} [${code}]` : err.name || 'Error';
    el.title.textContent = title;
    el.message.textContent = err.message;
    el.panel.hidden = false;
    options.onShow?.(`${title}: ${err.message}`);
    if (options.logAll || !isExpected(err)) console.error(err);
  };
  const hide = (): void => {
    el.panel.hidden = true;
  };
  el.close?.addEventListener('click', hide);
  window.addEventListener('error', (ev) => show(ev.error ?? ev.message));
  window.addEventListener('unhandledrejection', (ev) => show(ev.reason));
  return { show, hide };
}

/** Saves `data` as a download named `name` (`type`: its MIME type, or the blob's own). */
export function download(name: string, data: BlobPart, type?: string): void {
  const blob = data instanceof Blob && type === undefined ? data : new Blob([data], { type });
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** The sliders and select of the deformation parameters, with the outputs that show their values. */
export interface DeformControls {
  nu: HTMLInputElement;
  blend: HTMLInputElement;
  sigma: HTMLInputElement;
  bulging: HTMLSelectElement;
  /** The rotation mode (docs/math.md#point-rotations); pages without it use the paper's. */
  rotations?: HTMLSelectElement;
  nuValue: HTMLOutputElement;
  blendValue: HTMLOutputElement;
  sigmaValue: HTMLOutputElement;
}

/** Reads the deformation parameters from the controls and shows their values beside the sliders. */
export function readDeformControls(c: DeformControls): Required<DeformParams> {
  const params = {
    nu: Number(c.nu.value),
    blend: Number(c.blend.value),
    sigma: Number(c.sigma.value),
    bulging: c.bulging.value as Bulging,
    rotations: (c.rotations?.value ?? 'vertex') as Rotations,
  };
  c.nuValue.textContent = params.nu.toFixed(2);
  c.blendValue.textContent = params.blend.toFixed(2);
  c.sigmaValue.textContent = params.sigma.toFixed(2);
  return params;
}
