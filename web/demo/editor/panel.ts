// The parameter panel (lil-gui): model and poses, deformer and its parameters, selection and
// gizmo mode, import and export. The panel shows what the editor holds; `sync` refreshes it.
import GUI from 'lil-gui';
import type { Controller } from 'lil-gui';
import { SomiglianaError } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import type { Editor } from './editor.ts';
import { AUTO_DEFAULTS, autoCage, FACE_RANGE, OFFSET_RANGE } from './autocage.ts';
import { frameAll, frameSelection, keepInView, viewFrom } from './display.ts';
import { downloadCage, downloadGlb, downloadObj, downloadPose, rebuildAutoCage } from './files.ts';
import { openImportDialog } from './importdialog.ts';
import type { GizmoMode } from './gizmo.ts';
import { loadBuiltin } from './models.ts';
import { notice, showError, ui } from './page.ts';
import { urlFor } from './state.ts';

/** A cancelled automatic cage leaves things as they were; other errors go on. */
function ignoreCancel(e: unknown): void {
  if (!(e instanceof SomiglianaError && e.code === 'cancelled')) throw e;
}

export class Panel {
  readonly gui: GUI;
  private controllers: Record<string, Controller> = {};
  private poseFolder: GUI;
  private cageFolder: GUI;
  private editFolder: GUI;
  private auto = { ...AUTO_DEFAULTS };
  /** What the deformer controls show; synced with the editor's `method` and `compare` by `sync`. */
  private deformer = { method: 'somigliana' as Method, compare: 'off' as Method | 'off' };
  private choice = { model: 'bar', mode: 'translate' as GizmoMode };

  constructor(private readonly editor: Editor) {
    const ed = editor;
    const gui = new GUI({ title: 'Somigliana — 3D cage editor', width: 270 });
    gui.domElement.classList.add('panel');
    gui.domElement.id = 'gui';
    this.gui = gui;
    this.choice.mode = ed.gizmo.transform.mode;

    const model = gui.addFolder('Model');
    this.controllers.model = model.add(this.choice, 'model', this.modelNames()).name('model');
    this.onModelChoice();
    const actions = {
      reset: () => ed.setCage(ed.model!.rest),
      undo: () => ed.undo(),
      redo: () => ed.redo(),
      selectAll: () => ed.selectAll(),
      clearSelection: () => ed.setSelection([]),
      import: () => openImportDialog(),
      loadPose: () => ui.poseFile.click(),
      exportRest: () => downloadCage(ed, 'rest'),
      exportDeformed: () => downloadCage(ed, 'deformed'),
      exportObj: () => downloadObj(ed),
      exportGlb: () => downloadGlb(ed).catch(showError),
      exportPose: () => downloadPose(ed),
      copyLink: () => {
        ed.saveNow();
        navigator.clipboard?.writeText(urlFor(ed.state())).then(
          () => notice('Link copied: it opens this model, deformer, parameters, cage pose and view.', 3000),
          () => notice(`Link: ${urlFor(ed.state())}`, 10000),
        );
      },
    };
    model.add(actions, 'reset').name('reset to rest');
    model.add(actions, 'undo').name('undo (Ctrl+Z)');
    model.add(actions, 'redo').name('redo (Ctrl+Shift+Z)');
    this.poseFolder = model.addFolder('Poses');

    const d = gui.addFolder('Deformer');
    const methods = { Somigliana: 'somigliana', Green: 'green', 'mean value': 'mvc' };
    this.deformer.method = ed.method;
    this.deformer.compare = ed.compare ?? 'off';
    this.controllers.method = d
      .add(this.deformer, 'method', methods)
      .name('deformer')
      .onChange((m: Method) => void ed.setMethod(m));
    this.controllers.compare = d
      .add(this.deformer, 'compare', { off: 'off', ...methods })
      .name('side by side')
      .onChange((m: Method | 'off') => void ed.setCompare(m === 'off' ? null : m));
    const live = (): void => {
      ed.requestDeform();
      ed.scheduleSave();
    };
    const done = (): void => ed.history.settingsDone();
    d.add(ed.params, 'nu', 0, 0.49, 0.01).name('ν (Poisson ratio)').onChange(live).onFinishChange(done);
    d.add(ed.params, 'blend', 0, 1, 0.01).name('blend (local rotations)').onChange(live).onFinishChange(done);
    d.add(ed.params, 'rotations', { 'per vertex (paper)': 'vertex', 'per point': 'point' }).name('rotations').onChange(live).onFinishChange(done);
    // Bulging needs σ > 0: the menu says so while σ = 0, σ is off without a bulging mode, and
    // picking a mode at σ = 0 sets σ = 1.
    this.controllers.bulging = d
      .add(ed.params, 'bulging', ['none', 'solid-angle', 'swept-volume'])
      .name('bulging')
      .onChange(() => {
        if (ed.params.bulging !== 'none' && ed.params.sigma === 0) {
          ed.params.sigma = 1;
          notice('Bulging needs σ > 0: σ is set to 1 (the σ slider sets its strength).', 5000);
        }
        this.showSettings();
        live();
      })
      .onFinishChange(done);
    this.controllers.sigma = d
      .add(ed.params, 'sigma', 0, 3, 0.05)
      .name('σ (bulging strength)')
      .onChange(() => {
        this.showSettings();
        live();
      })
      .onFinishChange(done);
    this.showSettings();

    const e = gui.addFolder('Selection');
    this.controllers.mode = e
      .add(this.choice, 'mode', { 'translate (W)': 'translate', 'rotate (E)': 'rotate', 'scale (R)': 'scale' })
      .name('gizmo')
      .onChange((m: GizmoMode) => ed.setGizmoMode(m));
    e.add(actions, 'selectAll').name('select all (Ctrl+A)');
    e.add(actions, 'clearSelection').name('clear selection (Esc)');
    e.close();

    const v = gui.addFolder('View');
    const views = {
      all: () => frameAll(ed),
      selection: () => frameSelection(ed),
      front: () => viewFrom(ed, 'front'),
      side: () => viewFrom(ed, 'side'),
      top: () => viewFrom(ed, 'top'),
    };
    v.add(views, 'all').name('frame all (Home)');
    v.add(views, 'selection').name('frame selection (F)');
    v.add(views, 'front').name('front view (1)');
    v.add(views, 'side').name('side view (3)');
    v.add(views, 'top').name('top view (7)');

    this.cageFolder = gui.addFolder('Cage');
    const rebuild = (): void => ed.track(rebuildAutoCage(ed, { ...this.auto }));
    this.controllers.faces = this.cageFolder.add(this.auto, 'faces', FACE_RANGE.min, FACE_RANGE.max, FACE_RANGE.step).name('automatic: faces').onFinishChange(rebuild);
    this.controllers.offset = this.cageFolder.add(this.auto, 'offset', OFFSET_RANGE.min, OFFSET_RANGE.max, OFFSET_RANGE.step).name('automatic: offset').onFinishChange(rebuild);
    const edit = {
      enter: () => ed.edit.enter(),
      bind: () => ed.track(ed.edit.bind()),
      subdivide: () => ed.edit.subdivideSelection(),
      collapse: () => ed.edit.collapseSelection(),
      box: () => ed.edit.remake(),
      auto: () => ed.track(autoCage(ed.model!.mesh, ed.model!.title, { ...this.auto }).then((c) => ed.edit.remake(c), ignoreCancel)),
    };
    this.controllers.enter = this.cageFolder.add(edit, 'enter').name('edit rest cage (Tab)');
    this.editFolder = this.cageFolder.addFolder('Cage edit');
    this.editFolder.add(edit, 'subdivide').name('subdivide selected faces');
    this.editFolder.add(edit, 'collapse').name('collapse selected edge');
    this.editFolder.add(edit, 'box').name('delete cage, make a box');
    this.editFolder.add(edit, 'auto').name('delete cage, make an automatic one');
    this.editFolder.add(edit, 'bind').name('bind (leave cage edit, Tab)');
    this.editFolder.hide();

    const f = gui.addFolder('File');
    f.add(actions, 'import').name('import mesh / cage…');
    f.add(actions, 'loadPose').name('load pose (OBJ / JSON)…');
    f.add(actions, 'exportRest').name('export rest cage (OBJ)');
    f.add(actions, 'exportDeformed').name('export deformed cage (OBJ)');
    f.add(actions, 'exportObj').name('export mesh (OBJ)');
    f.add(actions, 'exportGlb').name('export mesh (GLB)');
    f.add(actions, 'exportPose').name('export cage pose (JSON)');
    f.add(actions, 'copyLink').name('copy link to this state');
  }

  private modelNames(): Record<string, string> {
    const names: Record<string, string> = {};
    for (const m of this.editor.models) names[m.name] = m.name;
    return names;
  }

  /** Choosing a sample model in the list loads it. */
  private onModelChoice(): void {
    this.controllers.model.onChange((name: string) => {
      const info = this.editor.models.find((m) => m.name === name);
      if (info) loadBuiltin(info).then((m) => this.editor.setModel(m)).catch(showError);
    });
  }

  /** Shows the deformers the editor uses now. */
  sync(): void {
    this.deformer.method = this.editor.method;
    this.deformer.compare = this.editor.compare ?? 'off';
    this.controllers.method.updateDisplay();
    this.controllers.compare.updateDisplay();
  }

  /** Shows the parameters the editor holds: σ greyed out without a bulging mode, a bulging mode idle at σ = 0 says so. */
  showSettings(): void {
    const p = this.editor.params;
    const off = p.bulging === 'none';
    const sigma = this.controllers.sigma;
    sigma.updateDisplay().disable(off);
    sigma.domElement.title = off ? 'σ acts only with a bulging mode: pick one above' : '';
    const idle = !off && p.sigma === 0;
    this.controllers.bulging.updateDisplay().name(idle ? 'bulging (needs σ > 0)' : 'bulging');
    this.controllers.bulging.domElement.title = idle ? 'bulging does nothing at σ = 0: raise σ below' : '';
  }

  /** Shows the cage edit actions while the rest cage is edited. */
  showEditMode(on: boolean): void {
    this.showAutoSliders(on);
    this.editFolder.show(on);
    this.controllers.enter.show(!on);
    if (on) this.cageFolder.open();
  }

  /** The automatic cage's sliders: for a model with an automatic cage (they rebuild it), and in the cage edit mode (for its new cage). */
  private showAutoSliders(editing: boolean): void {
    const on = editing || this.editor.model?.source.kind === 'auto';
    this.controllers.faces.show(on).updateDisplay();
    this.controllers.offset.show(on).updateDisplay();
  }

  showGizmoMode(mode: GizmoMode): void {
    this.choice.mode = mode;
    this.controllers.mode.updateDisplay();
  }

  /** Shows the current model in the list (an imported one is added to it) and its poses. */
  showModel(): void {
    const m = this.editor.model;
    if (!m) return;
    this.choice.model = m.id;
    if (m.id.startsWith('custom:')) {
      const names = this.modelNames();
      names[m.title] = m.id;
      this.controllers.model.options(names).name('model');
      this.onModelChoice();
    }
    this.controllers.model.updateDisplay();
    const src = m.source;
    if (src.kind === 'auto') Object.assign(this.auto, { faces: src.faces, offset: src.offset });
    this.showAutoSliders(false);
    for (const c of [...this.poseFolder.controllers]) c.destroy();
    const poses: Record<string, () => void> = {};
    const ed = this.editor;
    const pose = async (p: Float64Array): Promise<void> => {
      ed.setCage(p);
      await ed.calm();
      keepInView(ed);
    };
    for (const [name, p] of Object.entries(m.poses)) poses[name] = () => ed.track(pose(p));
    for (const name of Object.keys(poses)) this.poseFolder.add(poses, name).name(`pose: ${name}`);
    this.poseFolder.show(Object.keys(poses).length > 0);
  }
}
