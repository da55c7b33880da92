// Somigliana — the 2D teaching tool. One cage, three deformers side by side (MVC | Green |
// Somigliana) on the same edit, with the coordinate functions, normals, tractions and the
// similarity fit drawn on demand, and an explanation panel that steps through the deformation
// pipeline (docs/math.md#deformation-pipeline) on the current cage. The deformations come from the
// library (its public entry, as a user would import it); the per-step numbers are recomputed for
// display in pipeline2.ts.
//
// This file starts the page and exposes the test hooks; teach.ts holds the state and its flow.

import 'katex/dist/katex.min.css';
import { init } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import { STEPS } from './explain.ts';
import { PRESETS } from './geometry.ts';
import { showError, shownErrors, ui } from './page.ts';
import type { Pose } from './pipeline2.ts';
import { toScreen } from './scene.ts';
import type { Content, Mode, Pick } from './scene.ts';
import { Teach } from './teach.ts';
import type { HeatStats, Readout } from './teach.ts';

/** What the browser tests read; `ready` turns true after the first draw. */
interface TeachHooks {
  ready: boolean;
  readonly mode: Mode;
  readonly step: number;
  readonly stepCount: number;
  readonly vertexCount: number;
  readonly validation: { ok: boolean; code: string; message: string; reoriented: boolean; crossings: [number, number][] };
  readonly pick: Pick;
  readonly content: Content;
  readonly draws: number;
  /** Id of the picture in use: 'default' or 'user…' after loading an image. */
  readonly textureId: string;
  /** Cage vertex positions of a panel, in client (viewport) CSS pixels. */
  screen(method: Method): { x: number; y: number }[];
  /** A world point in a panel's client coordinates. */
  worldToClient(method: Method, x: number, y: number): { x: number; y: number };
  /** Sum of every deformed coordinate of a panel's content (NaN before the first deformation). */
  checksum(method: Method): number;
  heat(method: Method): HeatStats | null;
  readouts(): Partial<Record<Method, Readout>>;
  /** |x̃ (library) − x̃ (this page's step 7 from the stored row)| at the probe point. */
  stepCheck(): number;
  pose(): Pose | null;
  readonly lastExport: { kind: string; bytes: number; text?: string } | null;
  readonly errors: string[];
}

declare global {
  interface Window {
    __teach?: TeachHooks;
  }
}

function hooks(app: Teach): TeachHooks {
  return {
    ready: false,
    get mode() {
      return app.mode;
    },
    get step() {
      return app.step;
    },
    stepCount: STEPS.length,
    get vertexCount() {
      return app.rest.length / 2;
    },
    get validation() {
      const v = app.validation;
      return { ok: v.ok, code: v.code, message: v.message, reoriented: v.reoriented, crossings: v.defects.crossings };
    },
    get pick() {
      return app.pick;
    },
    get content() {
      return app.content;
    },
    get draws() {
      return app.draws;
    },
    get textureId() {
      return app.textureId;
    },
    screen(m) {
      const r = ui.canvases[m].getBoundingClientRect();
      const out: { x: number; y: number }[] = [];
      for (let i = 0; i < app.deformed.length; i += 2) {
        const q = toScreen(app.views[m], app.deformed[i], app.deformed[i + 1]);
        out.push({ x: r.left + q[0], y: r.top + q[1] });
      }
      return out;
    },
    worldToClient(m, x, y) {
      const r = ui.canvases[m].getBoundingClientRect();
      const q = toScreen(app.views[m], x, y);
      return { x: r.left + q[0], y: r.top + q[1] };
    },
    checksum(m) {
      const o = app.out[m];
      return o ? o.reduce((s, v) => s + v, 0) : NaN;
    },
    heat(m) {
      return app.overlays.field ? (app.heatStats[m] ?? null) : null;
    },
    readouts: () => app.readouts,
    stepCheck() {
      const p = app.probeCheck;
      return p ? Math.hypot(p.library[0] - p.recomputed[0], p.library[1] - p.recomputed[1]) : NaN;
    },
    pose: () => app.pose,
    get lastExport() {
      return app.lastExport;
    },
    errors: shownErrors,
  };
}

async function main(): Promise<void> {
  await init();
  const app = new Teach();
  app.setRest(PRESETS[ui.preset.value].make());
  const h = hooks(app);
  window.__teach = h;
  app.draw();
  h.ready = true;
}

main().catch(showError);
