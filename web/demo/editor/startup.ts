// Opening the editor: the state of the link or of the last visit (an imported model comes back
// from IndexedDB), else the sample bar; then the panel and the first model.
import type { Editor } from './editor.ts';
import { loadBuiltin, loadModelIndex, restoreModel } from './models.ts';
import type { Model } from './models.ts';
import { notice, showError } from './page.ts';
import { Panel } from './panel.ts';
import { Animation } from './timeline.ts';
import { bindPanel } from './layout.ts';
import { loadHistory, readHistory } from './undo.ts';
import { decodeState, loadLocal, loadStoredModel, stateFromUrl } from './state.ts';
import type { EditorState } from './state.ts';

export async function startEditor(ed: Editor, defaults: EditorState): Promise<void> {
  ed.models = await loadModelIndex();
  const history = readHistory();
  let state = defaults;
  const link = stateFromUrl();
  const saved = link ?? loadLocal();
  if (saved) {
    try {
      state = decodeState(saved, defaults, link ? 'the link' : 'the autosave of your last visit');
    } catch (e) {
      showError(e); // a StateError: typed, shown in the error panel; the defaults open
    }
  }
  let custom: Model | null = null;
  if (state.model.startsWith('custom:')) {
    const stored = await loadStoredModel(state.model);
    if (stored) {
      try {
        custom = restoreModel(stored);
      } catch (e) {
        showError(e);
      }
    }
  }
  if (!custom && !ed.models.some((m) => m.name === state.model)) {
    if (state.model.startsWith('custom:')) {
      notice(`The imported model '${state.model.slice(7)}' is kept only in the browser that imported it; showing the sample bar.`, 8000);
    }
    state = { ...state, model: 'bar', cage: [], camera: null };
  }
  Object.assign(ed.params, state.params);
  ed.method = state.method;
  ed.compare = state.compare;
  ed.panel = new Panel(ed);
  ed.tools.addPanel(ed.panel.gui);
  ed.anim = new Animation(ed, ed.panel.gui);
  bindPanel(ed.panel.gui);
  if (custom) {
    await ed.setModel(custom, state);
  } else {
    const info = ed.models.find((m) => m.name === state.model)!;
    await ed.setModel(await loadBuiltin(info), state);
  }
  loadHistory(ed, history);
}
