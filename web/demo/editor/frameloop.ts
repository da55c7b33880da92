// The editor's frame loop: at most one deformation in flight (both views' pools at once, each
// view's own time), a redraw only when something changed, no animation frames while a
// precompute runs with nothing to draw, the status line refreshed while idle, and `calm` for
// whoever waits until the result is on screen.
import { frameCamera, updateHud } from './display.ts';
import type { Editor } from './editor.ts';
import { showError } from './page.ts';

export class FrameLoop {
  /** The last deformation's time in view A and in view B (null: none yet, or one view); the last frame's draw time. */
  deformMs: number | null = null;
  deformMsB: number | null = null;
  renderMs = 0;
  private dirty = false;
  private inFlight = false;
  private frameTimes: number[] = [];
  private hudAt = 0;

  constructor(private readonly ed: Editor) {}

  /** Deforms at the next frame (once, however often it is asked before). */
  request(): void {
    this.dirty = true;
  }

  /** A new model: no deformation time to show yet. */
  resetTimes(): void {
    this.deformMs = this.deformMsB = null;
  }

  /** At most one deformation in flight, started from the animation frame loop. */
  private runDeform(): void {
    const ed = this.ed;
    if (ed.edit.active) {
      this.dirty = false; // the mesh stays at rest while the rest cage is edited
      return;
    }
    const a = ed.precompute.get(ed.method);
    if (!a || !ed.viewA.target) return;
    const b = ed.compare ? ed.precompute.get(ed.compare) : undefined;
    this.dirty = false;
    this.inFlight = true;
    const gen = ed.precompute.generation;
    const cage = Float64Array.from(ed.cagePos);
    const params = { ...ed.params };
    const t0 = performance.now();
    // Each view's own deformation time (the two pools run at once).
    const timed = (p: Promise<Float32Array>): Promise<{ pos: Float32Array; ms: number }> => p.then((pos) => ({ pos, ms: performance.now() - t0 }));
    Promise.all([timed(ed.precompute.deformer(ed.method, a).deform(cage, params)), b && ed.viewB && ed.compare ? timed(ed.precompute.deformer(ed.compare, b).deform(cage, params)) : Promise.resolve(null)])
      .then(([ra, rb]) => {
        if (gen !== ed.precompute.generation) return;
        ed.viewA.target?.apply(ra.pos);
        if (rb && ed.viewB?.target) ed.viewB.target.apply(rb.pos);
        this.deformMs = ra.ms;
        this.deformMsB = rb?.ms ?? null;
        ed.needsRender = true;
      })
      .catch((e) => {
        if (gen === ed.precompute.generation) showError(e);
      })
      .finally(() => {
        this.inFlight = false;
      });
  }

  /** Starts the loop: deform when asked, draw when something changed. */
  start(): void {
    const ed = this.ed;
    const tick = (now: number): void => {
      // While a precompute runs and nothing waits to be drawn or deformed, no animation frames: each is
      // main-thread, compositor and GPU-process work on the cores the workers compute on. The
      // loop looks again in 50 ms (the progress bar moves by itself, the status line every 500).
      if (ed.precompute.busy && !ed.needsRender && !this.inFlight && !(this.dirty && ed.precompute.get(ed.method))) {
        if (now - this.hudAt > 500) {
          updateHud(ed, 0);
          this.hudAt = now;
        }
        setTimeout(() => tick(performance.now()), 50);
        return;
      }
      requestAnimationFrame(tick);
      if (this.dirty && !this.inFlight) this.runDeform();
      const resized = ed.viewA.resize() || (ed.viewB?.resize() ?? false);
      const draw = ed.needsRender || resized;
      if (draw) {
        ed.needsRender = false;
        frameCamera(ed);
        ed.tools.beforeRender();
        const r0 = performance.now();
        ed.viewA.render();
        if (ed.compare && ed.viewB) ed.viewB.render();
        this.renderMs = performance.now() - r0;
        this.frameTimes.push(now);
      }
      // Also when nothing is drawn: the status line turns idle and follows the precompute.
      if (draw || now - this.hudAt > 500) {
        while (this.frameTimes.length && this.frameTimes[0] < now - 1000) this.frameTimes.shift();
        updateHud(ed, this.frameTimes.length);
        this.hudAt = now;
      }
    };
    requestAnimationFrame(tick);
  }

  /** Resolves once no precompute or deformation is pending and the result is on screen. */
  calm(): Promise<void> {
    return new Promise((resolve) => {
      let calm = 0;
      const check = (): void => {
        const busy = this.ed.precompute.busy || this.dirty || this.inFlight || this.ed.needsRender;
        calm = busy ? 0 : calm + 1;
        if (calm >= 2) resolve();
        else requestAnimationFrame(check);
      };
      requestAnimationFrame(check);
    });
  }
}
