// The parameter panel (lil-gui): model and poses, deformer and its parameters, selection and
// gizmo mode, import and export. The panel shows what the editor holds; `sync` refreshes it.
import GUI from 'lil-gui';
import type { Controller } from 'lil-gui';
import type { Method } from '../../src/index.ts';
import type { Editor } from './editor.ts';
import { downloadGlb, downloadObj, downloadPose } from './files.ts';
import type { GizmoMode } from './gizmo.ts';
import { loadBuiltin } from './models.ts';
import { notice, showError, ui } from './page.ts';
import { urlFor } from './state.ts';

export class Panel {
  readonly gui: GUI;
  private controllers: Record<string, Controller> = {};
  private poseFolder: GUI;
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
      import: () => ui.file.click(),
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
    d.add(ed.params, 'nu', 0, 0.49, 0.01).name('ν (Poisson ratio)').onChange(live);
    d.add(ed.params, 'blend', 0, 1, 0.01).name('blend (local rotations)').onChange(live);
    d.add(ed.params, 'bulging', ['none', 'solid-angle', 'swept-volume']).name('bulging').onChange(live);
    d.add(ed.params, 'sigma', 0, 3, 0.05).name('σ (bulging strength)').onChange(live);

    const e = gui.addFolder('Selection');
    this.controllers.mode = e
      .add(this.choice, 'mode', { 'translate (W)': 'translate', 'rotate (E)': 'rotate', 'scale (R)': 'scale' })
      .name('gizmo')
      .onChange((m: GizmoMode) => ed.setGizmoMode(m));
    e.add(actions, 'selectAll').name('select all (Ctrl+A)');
    e.add(actions, 'clearSelection').name('clear selection (Esc)');
    e.close();

    const f = gui.addFolder('File');
    f.add(actions, 'import').name('import mesh / cage…');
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
    for (const c of [...this.poseFolder.controllers]) c.destroy();
    const poses: Record<string, () => void> = {};
    for (const [name, p] of Object.entries(m.poses)) poses[name] = () => this.editor.setCage(p);
    for (const name of Object.keys(poses)) this.poseFolder.add(poses, name).name(`pose: ${name}`);
    this.poseFolder.show(Object.keys(poses).length > 0);
  }
}
