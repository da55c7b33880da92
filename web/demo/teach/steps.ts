// The explanation panel: the step buttons, and for the current step its title, what the
// Somigliana panel shows, the formula, the glossary of its symbols (hover or focus an entry to
// highlight that quantity on the Somigliana panel) and the engine's numbers on the current cage.
import { STEPS, formulaHtml, glossaryHtml } from './explain.ts';
import type { Highlight } from './explain.ts';
import { showTab } from './controls.ts';
import { ui } from './page.ts';
import type { Teach } from './teach.ts';

export function buildStepButtons(app: Teach): void {
  ui.stepButtons.innerHTML = STEPS.map((_, i) => `<button type="button" data-step="${i}">${i + 1}</button>`).join('');
  ui.stepButtons.addEventListener('click', (ev) => {
    const b = (ev.target as HTMLElement).closest('button');
    if (b?.dataset.step) setStep(app, Number(b.dataset.step));
  });
  const show = (ev: Event): void => {
    const li = (ev.target as HTMLElement).closest<HTMLElement>('li[data-show]');
    const h = (li?.dataset.show as Highlight | undefined) ?? null;
    if (h === app.highlight) return;
    for (const el of ui.stepGlossary.querySelectorAll('li.on')) el.classList.remove('on');
    li?.classList.add('on');
    app.highlight = h;
    // On a phone (one panel at a time) the highlight is on the Somigliana panel: show it.
    if (h && app.tab !== 'somigliana' && window.matchMedia('(max-width: 700px)').matches) showTab(app, 'somigliana');
    app.requestFrame();
  };
  const clear = (): void => {
    if (app.highlight === null) return;
    for (const el of ui.stepGlossary.querySelectorAll('li.on')) el.classList.remove('on');
    app.highlight = null;
    app.requestFrame();
  };
  ui.stepGlossary.addEventListener('mouseover', show);
  ui.stepGlossary.addEventListener('focusin', show);
  ui.stepGlossary.addEventListener('mouseleave', clear);
  ui.stepGlossary.addEventListener('focusout', clear);
  setStep(app, 0);
}

export function setStep(app: Teach, i: number): void {
  app.step = Math.max(0, Math.min(STEPS.length - 1, i));
  const s = STEPS[app.step];
  ui.stepTitle.textContent = s.title;
  ui.stepShows.textContent = `On the Somigliana panel: ${s.shows}.`;
  ui.stepFormula.innerHTML = formulaHtml(app.step);
  ui.stepGlossary.innerHTML = glossaryHtml(app.step);
  app.highlight = null;
  ui.stepPrev.disabled = app.step === 0;
  ui.stepNext.disabled = app.step === STEPS.length - 1;
  for (const b of ui.stepButtons.querySelectorAll('button')) b.setAttribute('aria-pressed', String(Number(b.dataset.step) === app.step));
  updateNumbers(app);
  app.requestFrame();
}

/** The current step's numbers on the current cage. */
export function updateNumbers(app: Teach): void {
  if (!app.pose) {
    ui.stepNumbers.innerHTML = '<p class="hint">No valid cage yet.</p>';
    return;
  }
  ui.stepNumbers.innerHTML = STEPS[app.step].numbers({ pose: app.pose, params: app.params, probe: app.probeOut });
}
