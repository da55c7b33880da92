// The "Poses & animation" folder of the editor's panel: the pose library's actions (save, apply,
// rename, overwrite, delete, import and export poses and the whole library) and the timeline's
// settings (keys, interpolation, frame rate, loop, the side-by-side comparison, exports). The
// actions are the Animation's (timeline.ts); this file only lays them out.
import type { GUI } from 'lil-gui';
import { INTERPOLATIONS } from '../../src/index.ts';
import type { Interpolation } from '../../src/index.ts';
import { showError } from './page.ts';
import { exportLibrary, exportPose } from './posefiles.ts';
import type { Animation } from './timeline.ts';

export function buildTimelinePanel(a: Animation, gui: GUI): void {
  const f = gui.addFolder('Poses & animation');
  const c = a.choice;
  const run = (fn: () => void): (() => void) => () => {
    try {
      fn();
    } catch (e) {
      showError(e);
    }
  };
  const actions = {
    save: run(() => a.savePose(c.name)),
    apply: run(() => a.applyPose(c.pose)),
    rename: run(() => a.renamePose(c.pose, c.name)),
    overwrite: run(() => a.overwritePose(c.pose)),
    remove: run(() => a.removePose(c.pose)),
    exportPose: run(() => exportPose(a, c.pose)),
    importPose: () => a.poseInput.click(),
    exportLibrary: run(() => exportLibrary(a)),
    importLibrary: () => a.libraryInput.click(),
    key: run(() => a.keyPose(c.pose, c.keyTime)),
    unkey: run(() => a.removeKeyAt(a.time)),
    demo: run(() => a.turnDemo()),
    glb: () => a.ed.track(a.exportAnimation('glb')),
    objs: () => a.ed.track(a.exportAnimation('obj')),
  };
  a.controllers.name = f.add(c, 'name').name('name');
  f.add(actions, 'save').name('save current pose as name');
  a.controllers.pose = f.add(c, 'pose', ['']).name('pose');
  f.add(actions, 'apply').name('apply pose');
  f.add(actions, 'rename').name('rename pose to name');
  f.add(actions, 'overwrite').name('overwrite pose with current');
  f.add(actions, 'remove').name('delete pose');
  f.add(actions, 'exportPose').name('export pose (OBJ)');
  f.add(actions, 'importPose').name('import pose (OBJ)…');
  f.add(actions, 'exportLibrary').name('export library (JSON)');
  f.add(actions, 'importLibrary').name('import library (JSON)…');
  const t = f.addFolder('Timeline');
  t.add(c, 'keyTime', 0, 60, 0.01).name('key time (s)');
  t.add(actions, 'key').name('key pose at key time');
  t.add(actions, 'unkey').name('remove key at playhead');
  a.controllers.interpolation = t
    .add(c, 'interpolation', INTERPOLATIONS)
    .name('interpolation')
    .onChange((m: Interpolation) => a.setInterpolation(m));
  a.controllers.fps = t
    .add(c, 'fps', 1, 120, 1)
    .name('frames a second')
    .onFinishChange((v: number) => a.setFps(v));
  a.controllers.loop = t
    .add(c, 'loop')
    .name('loop')
    .onChange((v: boolean) => {
      if (a.library) a.library.loop = v;
      a.save();
    });
  a.controllers.compare = t
    .add(c, 'compare')
    .name('three interpolations side by side')
    .onChange((v: boolean) => a.setCompare(v));
  t.add(actions, 'demo').name('demo: a 120° turn');
  t.add(actions, 'glb').name('export animation (GLB)');
  t.add(actions, 'objs').name('export frames (OBJ sequence, tar)');
}
