// The toolbar and the side panel: mode buttons, preset and content, the coordinate to show and
// the overlays, the deformation parameters, undo/redo, the share link, reset and export, the
// intro and the panel tabs of a narrow screen; the cage's validation report.
import type { Content } from './scene.ts';
import { readDeformControls } from '../common/page.ts';
import { measureAccuracy, updateHeat } from './coords.ts';
import { exportPng, exportSvg } from './export.ts';
import { PRESETS, twiceArea } from './geometry.ts';
import { showError, ui } from './page.ts';
import { setStep } from './steps.ts';
import { DEFAULT_PICTURE } from './picture.ts';
import { markIntroSeen, urlFor } from './state.ts';
import type { TeachState } from './state.ts';
import type { Method } from '../../src/index.ts';
import type { Teach } from './teach.ts';

/** Shows whether the cage is valid, and if not, the library's error and the edges at fault. */
export function showValidation(app: Teach): void {
  const v = app.validation;
  const n = app.rest.length / 2;
  ui.validation.classList.toggle('bad', !v.ok);
  ui.validation.classList.toggle('note', v.ok && v.reoriented);
  if (v.ok) {
    ui.validationTitle.textContent = `valid cage · ${n} vertices · area ${(twiceArea(app.rest) / 2).toFixed(3)}`;
    ui.validationMessage.textContent = v.reoriented
      ? 'Orientation fixed: the cage was drawn clockwise, so its loop is read backwards (now counter-clockwise, outward normals point out).'
      : 'A simple polygon, counter-clockwise.';
  } else {
    const pairs = v.defects.crossings.map(([a, b]) => `edges ${a}–${(a + 1) % n} × ${b}–${(b + 1) % n}`);
    const short = v.defects.shortEdges.map((k) => `edge ${k}–${(k + 1) % n} has zero length`);
    ui.validationTitle.textContent = `CageError [${v.code}]`;
    ui.validationMessage.textContent = `${v.message}${pairs.length || short.length ? `\nhighlighted in red: ${[...pairs, ...short].join('; ')}` : ''}\nMove the vertices (“edit rest cage”) until the cage is valid.`;
  }
}

/** The “coordinate of” list: every vertex and edge of the cage. */
export function fillPickOptions(app: Teach): void {
  const n = app.rest.length / 2;
  const opts: string[] = [];
  for (let i = 0; i < n; i++) opts.push(`<option value="v${i}">vertex ${i}</option>`);
  for (let k = 0; k < n; k++) opts.push(`<option value="e${k}">edge ${k}–${(k + 1) % n}</option>`);
  ui.pick.innerHTML = opts.join('');
  ui.pick.value = `${app.pick.kind === 'vertex' ? 'v' : 'e'}${app.pick.index}`;
}

/** Shows a state's settings in the controls (an undo, a redo, a link). */
export function showSettings(s: TeachState): void {
  ui.nu.value = String(s.params.nu);
  ui.blend.value = String(s.params.blend);
  ui.sigma.value = String(s.params.sigma);
  ui.bulging.value = s.params.bulging;
  ui.rotations.value = s.params.rotations;
  ui.nuValue.textContent = s.params.nu.toFixed(2);
  ui.blendValue.textContent = s.params.blend.toFixed(2);
  ui.sigmaValue.textContent = s.params.sigma.toFixed(2);
  ui.content.value = s.content;
  if (s.preset in PRESETS) ui.preset.value = s.preset;
}

export function bindControls(app: Teach): void {
  ui.modeDraw.addEventListener('click', () => app.setMode('draw'));
  ui.modeEdit.addEventListener('click', () => {
    if (app.mode === 'draw') app.drawing = [];
    app.setMode('edit');
  });
  ui.modeDeform.addEventListener('click', () => app.setMode('deform'));
  ui.preset.addEventListener('change', () => {
    app.drawing = [];
    app.mode = 'deform';
    app.preset = ui.preset.value;
    const preset = PRESETS[ui.preset.value];
    if (preset.params) app.params = { ...app.params, ...preset.params };
    const rest = preset.make();
    app.setRest(rest, preset.pose?.(rest));
    if (preset.params) showSettings(app.snapshot());
    app.setMode('deform');
    app.commit();
  });
  ui.content.addEventListener('change', () => {
    app.content = ui.content.value as Content;
    app.requestFrame();
    app.commit();
  });
  ui.image.addEventListener('change', () => {
    const file = ui.image.files?.[0];
    ui.image.value = ''; // choosing the same file again (after an undo) is a change again
    if (file) app.loadPicture(file).catch(showError);
  });
  ui.pick.addEventListener('change', () => {
    const v = ui.pick.value;
    app.pick = { kind: v[0] === 'v' ? 'vertex' : 'edge', index: Number(v.slice(1)) };
    updateHeat(app);
    app.requestFrame();
  });
  const toggles: [HTMLInputElement, keyof Teach['overlays']][] = [
    [ui.field, 'field'],
    [ui.normals, 'normals'],
    [ui.tractions, 'tractions'],
    [ui.ghost, 'ghost'],
  ];
  for (const [input, key] of toggles) {
    input.addEventListener('change', () => {
      app.overlays[key] = input.checked;
      app.requestFrame();
    });
  }
  for (const input of [ui.nu, ui.blend, ui.sigma, ui.bulging, ui.rotations]) {
    input.addEventListener('input', () => {
      const nu = app.params.nu;
      app.params = readDeformControls(ui);
      if (nu !== app.params.nu) {
        measureAccuracy(app);
        updateHeat(app);
      }
      app.deform();
    });
    // One undo step per slider gesture: 'change' fires when it is released.
    input.addEventListener('change', () => app.commit());
  }
  ui.reset.addEventListener('click', () => {
    app.deformed = Float64Array.from(app.rest);
    app.deform();
    app.requestFrame();
    app.commit();
  });
  ui.undo.addEventListener('click', () => app.undo());
  ui.redo.addEventListener('click', () => app.redo());
  ui.share.addEventListener('click', () => {
    const url = urlFor(app.snapshot());
    ui.shareBox.hidden = false;
    ui.shareUrl.value = url;
    ui.shareUrl.select();
    // A picture cannot go into a link: say so whenever the user's own is shown.
    const own = app.texture.id !== DEFAULT_PICTURE ? ' Your own picture is not in the link: whoever opens it sees the default picture (this browser keeps yours for your next visit).' : '';
    ui.shareNote.textContent = `The page’s address carries this state too; it is also kept for your next visit.${own}`;
    navigator.clipboard?.writeText(url).then(
      () => (ui.shareNote.textContent = `Copied to the clipboard. The page’s address carries this state too.${own}`),
      () => undefined,
    );
  });
  ui.introOpen.addEventListener('click', () => openIntro());
  ui.introClose.addEventListener('click', () => closeIntro());
  ui.introDemo.addEventListener('click', () => {
    closeIntro();
    demoPull(app);
  });
  ui.intro.addEventListener('click', (ev) => {
    if (ev.target === ui.intro) closeIntro();
  });
  ui.panelTabs.addEventListener('click', (ev) => {
    const b = (ev.target as HTMLElement).closest<HTMLButtonElement>('button[data-panel]');
    if (b) showTab(app, b.dataset.panel as Method);
  });
  ui.exportPng.addEventListener('click', () => exportPng(app));
  ui.exportSvg.addEventListener('click', () => exportSvg(app));
  ui.stepPrev.addEventListener('click', () => setStep(app, app.step - 1));
  ui.stepNext.addEventListener('click', () => setStep(app, app.step + 1));
  window.addEventListener('keydown', (ev) => {
    const key = ev.key.toLowerCase();
    if ((ev.ctrlKey || ev.metaKey) && (key === 'z' || key === 'y')) {
      const t = ev.target as HTMLElement | null;
      if (t instanceof HTMLInputElement && t.type === 'text') return;
      ev.preventDefault();
      if (key === 'y' || ev.shiftKey) app.redo();
      else app.undo();
      return;
    }
    if (ev.key === 'Escape' && !ui.intro.hidden) {
      closeIntro();
      return;
    }
    if (ev.key === 'Escape' && !ui.ctxMenu.hidden) {
      ui.ctxMenu.hidden = true;
      return;
    }
    if (ev.key === 'Escape' && app.mode === 'draw') {
      app.drawing = [];
      app.setMode(app.validation.ok ? app.previousMode : 'edit');
    }
  });
}

export function openIntro(): void {
  ui.intro.hidden = false;
  ui.introClose.focus();
}

export function closeIntro(): void {
  ui.intro.hidden = true;
  markIntroSeen();
}

/** On a narrow screen one panel shows at a time: the tabs choose it. */
export function showTab(app: Teach, m: Method): void {
  app.tab = m;
  ui.panels.dataset.tab = m;
  for (const b of ui.panelTabs.querySelectorAll<HTMLButtonElement>('button[data-panel]')) b.setAttribute('aria-selected', String(b.dataset.panel === m));
  app.resize();
}

/** The first screen's demonstration: the highest cage vertex pulled up and aside (one undoable edit). */
function demoPull(app: Teach): void {
  if (!app.validation.ok) return;
  if (app.mode !== 'deform') app.setMode('deform');
  let top = 0;
  for (let i = 1; i < app.deformed.length / 2; i++) if (app.deformed[2 * i + 1] > app.deformed[2 * top + 1]) top = i;
  app.deformed[2 * top] += 0.35;
  app.deformed[2 * top + 1] += 0.22;
  app.deform();
  app.commit();
}
