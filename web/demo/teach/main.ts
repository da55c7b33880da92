// Somigliana — the 2D teaching tool. One cage, three deformers side by side (MVC | Green |
// Somigliana) on the same edit, with the coordinate functions, normals, tractions and the
// similarity fit drawn on demand, and an explanation panel that steps through the deformation
// pipeline (docs/math.md#deformation-pipeline) on the current cage. The deformations and every
// number of the explanation come from the library (its public entry, as a user would import it;
// the per-step numbers from its pose2D).
//
// This file starts the page and exposes the test hooks; teach.ts holds the state and its flow.

import 'katex/dist/katex.min.css';
import { Cage, init, pose2D } from '../../src/index.ts';
import type { Method, Pose2D } from '../../src/index.ts';
import { STEPS } from './explain.ts';
import { PRESETS } from './geometry.ts';
import { showError, shownErrors, ui } from './page.ts';
import { openIntro } from './controls.ts';
import type { Highlight } from './explain.ts';
import type { LabelBox, LegendItem } from './overlays.ts';
import type { Pose } from './pose.ts';
import { introSeen, openingState } from './state.ts';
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
  /** Id of the picture kept in IndexedDB for the next visit (null: none written yet). */
  readonly storedPicture: string | null;
  /** Cage vertex positions of a panel, in client (viewport) CSS pixels. */
  screen(method: Method): { x: number; y: number }[];
  /** A world point in a panel's client coordinates. */
  worldToClient(method: Method, x: number, y: number): { x: number; y: number };
  /** Sum of every deformed coordinate of a panel's content (NaN before the first deformation). */
  checksum(method: Method): number;
  /** Fraction of a panel's deformed content points outside the deformed cage (NaN: none). */
  outsideCage(method: Method): number;
  heat(method: Method): HeatStats | null;
  readouts(): Partial<Record<Method, Readout>>;
  /** The pose the explanation shows (its `engine` part: what pose2D returned). */
  pose(): Pose | null;
  /** A fresh call of the library's pose2D for the current cage and parameters (the wasm API itself). */
  enginePose(): Pose2D | null;
  /** Step 4's edge labels as placed in the last draw, and how many edges there are. */
  labels(): { shown: LabelBox[]; total: number };
  legend(method: Method): LegendItem[];
  colourBar(method: Method): { min: number; max: number } | null;
  readonly highlight: Highlight | null;
  readonly undoDepth: number;
  readonly overlays: { field: boolean; normals: boolean; tractions: boolean; ghost: boolean };
  readonly params: { nu: number; blend: number; bulging: string; sigma: number; rotations: string };
  readonly rest: number[];
  readonly deformed: number[];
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
    get storedPicture() {
      return app.pictures.stored;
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
    outsideCage(m) {
      const o = app.out[m];
      if (!o || !app.validation.ok) return NaN;
      const cage = Cage.polygon(app.deformed);
      try {
        return cage.inside(o).reduce((n, x) => n + (x ? 0 : 1), 0) / (o.length / 2);
      } finally {
        cage.dispose();
      }
    },
    heat(m) {
      return app.overlays.field ? (app.heatStats[m] ?? null) : null;
    },
    readouts: () => app.readouts,
    pose: () => app.pose,
    enginePose() {
      if (!app.validation.ok) return null;
      const cage = Cage.polygon(app.rest);
      try {
        return pose2D(cage, app.deformed, app.params);
      } finally {
        cage.dispose();
      }
    },
    labels: () => app.labels,
    legend: (m) => app.legends[m] ?? [],
    colourBar: (m) => app.colourBars[m] ?? null,
    get highlight() {
      return app.highlight;
    },
    get undoDepth() {
      return app.history?.depth ?? 0;
    },
    get overlays() {
      return { ...app.overlays };
    },
    get params() {
      return { ...app.params };
    },
    get rest() {
      return Array.from(app.rest);
    },
    get deformed() {
      return Array.from(app.deformed);
    },
    get lastExport() {
      return app.lastExport;
    },
    errors: shownErrors,
  };
}

async function main(): Promise<void> {
  await init();
  const app = new Teach();
  // The state of the link, else of the last visit (with its picture), else the chosen preset.
  let restored = false;
  try {
    const s = openingState();
    if (s) {
      await app.pictures.restore(s.picture); // not found: the default picture
      app.applyState(s);
      restored = true;
    }
  } catch (e) {
    showError(e);
  }
  if (!restored) {
    app.preset = ui.preset.value;
    app.setRest(PRESETS[ui.preset.value].make());
  }
  app.commit();
  if (!introSeen()) openIntro();
  const h = hooks(app);
  window.__teach = h;
  app.draw();
  h.ready = true;
}

main().catch(showError);
