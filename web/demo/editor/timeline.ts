// The pose library and the timeline of the editor: a "Poses & animation" folder in the panel
// (save, apply, rename, overwrite, delete, import and export poses and the whole library), a
// timeline dock under the view (keys placed on and dragged along the lane, play / pause, scrub),
// loop at the chosen frame rate, the interpolation, the three interpolations side by side, and
// the animation's export (GLB, or an OBJ per frame in a tar file) with progress and cancel. The
// data and its file format are poselib.ts; the cage at a time is the library's CageAnimation;
// the meshes are deformed by the editor's worker pool (off the main thread). Around this file:
// its panel folder (timelinepanel.ts), its dock (timelinedock.ts), the pose files
// (posefiles.ts), the side-by-side comparison (sides.ts) and the exports and the 120° demo
// (animexport.ts; the export's worker animexport.worker.ts).
import type { Controller, GUI } from 'lil-gui';
import type { CageAnimation, Interpolation } from '../../src/index.ts';
import type { Editor } from './editor.ts';
import type { Model } from './models.ts';
import { notice, showError, ui } from './page.ts';
import { decodeAnim, PoseLibrary, PoseLibraryError } from './poselib.ts';
import { SideBySide } from './sides.ts';
import { TimelineDock } from './timelinedock.ts';
import { buildTimelinePanel } from './timelinepanel.ts';
import { bakeAnimation, turnDemo } from './animexport.ts';
import { importLibrary, importPose, libraryJson } from './posefiles.ts';
import type { AnimState } from './poselib.ts';

const STORE = 'somigliana.editor.poses.';

/** What the browser tests (tests/browser/editor-anim.spec.mjs) read and drive. */
export interface AnimationHooks {
  readonly time: number;
  readonly playing: boolean;
  /** An export is running (its worker alive). */
  readonly exporting: boolean;
  readonly interpolation: Interpolation;
  readonly fps: number;
  poses(): string[];
  /** The keys with their poses' cages (flat xyz, the editor's frame). */
  keys(): { time: number; pose: string; cage: number[] }[];
  /** The side meshes of the comparison (their interpolation, positions in view A, offset removed). */
  sides(): { mode: Interpolation; positions: number[] }[];
  libraryJson(): string;
}

declare global {
  interface Window {
    __anim?: AnimationHooks;
  }
}

export class Animation {
  library: PoseLibrary | null = null;
  /** The playhead (seconds). */
  time = 0;
  playing = false;
  /** The three interpolations side by side in view A. */
  compare = false;
  model: Model | null = null;
  anim: CageAnimation | null = null;
  private last = 0;
  exporting: AbortController | null = null;
  private readonly sideBySide: SideBySide;
  readonly choice = { name: 'pose', pose: '', keyTime: 0, interpolation: 'similarity' as Interpolation, fps: 30, loop: true, compare: false };
  readonly controllers: Record<string, Controller> = {};
  private readonly dock: TimelineDock;
  readonly poseInput: HTMLInputElement;
  readonly libraryInput: HTMLInputElement;

  constructor(readonly ed: Editor, gui: GUI) {
    this.sideBySide = new SideBySide(ed);
    this.dock = new TimelineDock(this);
    this.poseInput = this.fileInput('poselib-pose-file', '.obj', (f) => importPose(this, f));
    this.libraryInput = this.fileInput('poselib-library-file', '.json', (f) => importLibrary(this, f));
    ui.progressCancel.addEventListener('click', () => this.exporting?.abort());
    buildTimelinePanel(this, gui);
    const self = this;
    window.__anim = {
      get time() {
        return self.time;
      },
      get playing() {
        return self.playing;
      },
      get exporting() {
        return self.exporting !== null;
      },
      get interpolation() {
        return self.library?.interpolation ?? 'similarity';
      },
      get fps() {
        return self.library?.fps ?? 30;
      },
      poses: () => self.library?.poses.map((p) => p.name) ?? [],
      keys: () => self.library?.keys.map((k) => ({ time: k.time, pose: k.pose, cage: Array.from(self.library!.get(k.pose)!.cage) })) ?? [],
      sides: () => self.sideBySide.snapshot(),
      libraryJson: () => libraryJson(self),
    };
  }

  /** Resolves when the side meshes show the current time. */
  sidesDone(): Promise<void> {
    return this.sideBySide.pending;
  }

  private fileInput(id: string, accept: string, then: (f: File) => Promise<void>): HTMLInputElement {
    const input = document.createElement('input');
    input.id = id;
    input.type = 'file';
    input.accept = accept;
    input.hidden = true;
    input.addEventListener('change', () => {
      const f = input.files?.[0];
      input.value = '';
      if (f) this.ed.track(then(f));
    });
    document.body.append(input);
    return input;
  }

  // --- model, state and persistence -----------------------------------------------------------

  /** A new model: its library from the state (link or autosave) when given, else the one kept for it. */
  modelChanged(model: Model, state: AnimState | null | undefined): void {
    this.pause();
    this.exporting?.abort();
    this.setCompare(false);
    this.model = model;
    this.library = new PoseLibrary(model.rest);
    if (!(state && this.library.load(state))) {
      const kept = this.stored(model);
      if (kept) this.library.load(kept);
    }
    this.time = this.library.span[0];
    this.changed(false);
  }

  private stored(model: Model): AnimState | null {
    try {
      return decodeAnim(JSON.parse(localStorage.getItem(STORE + model.id) ?? 'null'));
    } catch {
      return null;
    }
  }

  /** The library for the share link and the autosave. */
  state(): AnimState | null {
    return this.library && (this.library.poses.length > 0 || this.library.keys.length > 0) ? this.library.state() : null;
  }

  /** Keeps the library for this model (localStorage) and saves the state (link, autosave). */
  save(): void {
    const m = this.model;
    if (!m || !this.library) return;
    try {
      localStorage.setItem(STORE + m.id, JSON.stringify(this.library.state()));
    } catch {
      // storage full or disabled: the link still carries the library
    }
    this.ed.scheduleSave();
  }

  /** The library changed: the animation, the panel's list, the dock; saved unless `persist` is false. */
  changed(persist = true): void {
    const lib = this.library;
    if (!lib) return;
    try {
      this.anim = lib.animation();
    } catch (e) {
      this.anim = null;
      showError(e);
    }
    const names = lib.poses.map((p) => p.name);
    if (!names.includes(this.choice.pose)) this.choice.pose = names[0] ?? '';
    this.controllers.pose = this.controllers.pose.options(names.length ? names : ['']).name('pose');
    Object.assign(this.choice, { interpolation: lib.interpolation, fps: lib.fps, loop: lib.loop });
    for (const k of ['interpolation', 'fps', 'loop']) this.controllers[k].updateDisplay();
    this.dock.draw();
    if (persist) this.save();
  }

  need(name: string): void {
    if (!this.library) throw new PoseLibraryError('no-model', 'no model is open');
    if (!name || !this.library.get(name)) throw new PoseLibraryError('no-pose', name ? `no pose named '${name}'` : 'the library has no pose yet: save one first');
  }

  // --- the pose library -----------------------------------------------------------------------

  savePose(name: string, cage: ArrayLike<number> = this.ed.cagePos): string {
    if (!this.library) throw new PoseLibraryError('no-model', 'no model is open');
    const n = this.library.save(name, cage);
    this.choice.pose = n;
    this.changed();
    notice(`Pose '${n}' saved.`, 2000);
    return n;
  }

  /** Applies a pose: one undo step. */
  applyPose(name: string): void {
    this.need(name);
    this.pause();
    this.ed.setCage(this.library!.get(name)!.cage);
  }

  renamePose(name: string, to: string): void {
    this.need(name);
    this.choice.pose = this.library!.rename(name, to);
    this.changed();
  }

  overwritePose(name: string): void {
    this.need(name);
    this.library!.overwrite(name, this.ed.cagePos);
    this.changed();
  }

  removePose(name: string): void {
    this.need(name);
    const keys = this.library!.remove(name);
    this.changed();
    notice(`Pose '${name}' deleted${keys ? ` with its ${keys} key${keys > 1 ? 's' : ''}` : ''}.`, 3000);
  }

  // --- the timeline ---------------------------------------------------------------------------

  /** Keys a pose at `time` (the field's time to the microsecond; a lane's, already a frame time, as it is). */
  keyPose(name: string, time: number, frameTime = false): void {
    this.need(name);
    this.library!.addKey(frameTime ? time : Math.round(time * 1e6) / 1e6, name);
    this.changed();
  }

  removeKeyAt(time: number): void {
    const lib = this.library;
    if (!lib) return;
    const i = lib.keys.findIndex((k) => Math.abs(k.time - time) < 0.5 / lib.fps);
    if (i < 0) return notice('No key at the playhead.', 2000);
    lib.removeKey(i);
    this.changed();
  }

  setInterpolation(m: Interpolation): void {
    if (!this.library) return;
    this.library.interpolation = m;
    this.changed();
    this.seek(this.time);
  }

  setFps(fps: number): void {
    if (!this.library || !(fps > 0)) return;
    this.library.fps = fps;
    this.changed();
    this.seek(this.time);
  }

  /** The time snapped to the frame grid k / fps inside the keys' span. */
  private snap(t: number): number {
    const lib = this.library!;
    const [a, b] = lib.span;
    const s = Math.round(t * lib.fps) / lib.fps;
    return Math.min(b, Math.max(a, s));
  }

  /** Shows the animation at `t` (snapped to a frame): the cage and, at the next frame, the mesh. */
  seek(t: number): void {
    if (!this.library || !this.anim) return;
    if (this.ed.edit.active) return notice('The timeline moves the bound cage: bind the edited cage first (Tab).', 4000);
    this.time = this.snap(t);
    this.ed.setCage(this.anim.at(this.time), false);
    this.updateSides();
    this.dock.drawClock(this.time);
  }

  play(): void {
    const lib = this.library;
    if (!lib || lib.keys.length < 2) return notice('Key at least two poses to play (Poses & animation → Timeline).', 4000);
    if (this.time >= lib.span[1]) this.time = lib.span[0];
    this.playing = true;
    this.dock.showPlaying(true);
    this.last = performance.now();
    const tick = (now: number): void => {
      if (!this.playing || !this.library) return;
      const [a, b] = this.library.span;
      let t = this.time + (now - this.last) / 1000;
      this.last = now;
      if (t > b) {
        if (this.library.loop && b > a) t = a + ((t - a) % (b - a));
        else {
          this.seek(b);
          return this.pause();
        }
      }
      this.time = t;
      const shown = this.snap(t);
      if (!this.anim) return this.pause();
      this.ed.setCage(this.anim.at(shown), false);
      this.updateSides();
      this.dock.drawClock(shown);
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  pause(): void {
    if (!this.playing) return;
    this.playing = false;
    this.time = this.library ? this.snap(this.time) : 0;
    this.dock.showPlaying(false);
    this.dock.drawClock(this.time);
  }

  // --- the three interpolations side by side --------------------------------------------------

  /**
   * On: the two other interpolations are drawn left and right of the model in view A (each its
   * mesh and cage, deformed by the same deformer), the camera frames the three.
   */
  setCompare(on: boolean): void {
    this.sideBySide.clear();
    this.compare = on && !!this.model && !!this.ed.viewA.mesh;
    this.choice.compare = this.compare;
    this.controllers.compare?.updateDisplay();
    this.dock.legend.textContent = '';
    if (!this.compare || !this.library) return this.ed.requestDeform();
    this.dock.legend.textContent = this.sideBySide.show(this.model!, this.library.interpolation);
    this.updateSides();
  }

  /** Deforms the side meshes for the current time (the latest request wins). */
  private updateSides(): void {
    if (this.library) this.sideBySide.update(this.library, this.snap(this.time));
  }

  /** The built-in 120° turn demonstration (animexport.ts). */
  turnDemo(): void {
    turnDemo(this);
  }

  // --- export ---------------------------------------------------------------------------------

  /** Bakes and downloads the animation (animexport.ts, off the main thread). */
  exportAnimation(kind: 'glb' | 'obj'): Promise<Blob | null> {
    return bakeAnimation(this, kind);
  }
}
