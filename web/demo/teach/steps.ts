// The explanation panel: the step buttons, and for the current step its title, what the
// Somigliana panel shows, the formula and the numbers on the current cage.
import { STEPS, formulaHtml } from './explain.ts';
import { ui } from './page.ts';
import type { Teach } from './teach.ts';

export function buildStepButtons(app: Teach): void {
  ui.stepButtons.innerHTML = STEPS.map((_, i) => `<button type="button" data-step="${i}">${i + 1}</button>`).join('');
  ui.stepButtons.addEventListener('click', (ev) => {
    const b = (ev.target as HTMLElement).closest('button');
    if (b?.dataset.step) setStep(app, Number(b.dataset.step));
  });
  setStep(app, 0);
}

export function setStep(app: Teach, i: number): void {
  app.step = Math.max(0, Math.min(STEPS.length - 1, i));
  const s = STEPS[app.step];
  ui.stepTitle.textContent = s.title;
  ui.stepShows.textContent = `On the Somigliana panel: ${s.shows}.`;
  ui.stepFormula.innerHTML = formulaHtml(app.step);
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
  ui.stepNumbers.innerHTML = STEPS[app.step].numbers({ pose: app.pose, params: app.params, probe: app.probeCheck });
}
