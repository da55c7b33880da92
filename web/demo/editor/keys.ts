// The editor's keyboard shortcuts: undo/redo, select all, clear the selection, gizmo modes,
// framing and the axis views (as Blender: Home, F here for the selection, 1 / 3 / 7 on the
// numpad or the main row), and Tab for the cage edit mode.
import { frameAll, frameSelection, viewFrom } from './display.ts';
import type { Editor } from './editor.ts';

const VIEW_KEYS: Record<string, 'front' | 'side' | 'top'> = { '1': 'front', '3': 'side', '7': 'top' };

/**
 * Ctrl/Cmd+Z, Ctrl/Cmd+Shift+Z or Ctrl/Cmd+Y, Ctrl/Cmd+A, Escape, W/E/R, Home, F, 1/3/7, Tab
 * (not while typing in a field or while a dialog is open).
 */
export function bindKeys(ed: Editor): void {
  // Capture phase: lil-gui stops key events from leaving its panel.
  window.addEventListener('keydown', (ev) => {
    const t = ev.target as HTMLElement | null;
    if (t && (t.tagName === 'INPUT' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA' || t.closest('dialog'))) return;
    const mod = ev.ctrlKey || ev.metaKey;
    const key = ev.key.toLowerCase();
    if (mod && key === 'z') {
      ev.preventDefault();
      if (ev.shiftKey) ed.redo();
      else ed.undo();
    } else if (mod && key === 'y') {
      ev.preventDefault();
      ed.redo();
    } else if (mod && key === 'a') {
      ev.preventDefault();
      ed.selectAll();
    } else if (key === 'escape') {
      ed.setSelection([]);
    } else if (!mod && (key === 'w' || key === 'e' || key === 'r')) {
      ed.setGizmoMode(key === 'w' ? 'translate' : key === 'e' ? 'rotate' : 'scale');
    } else if (!mod && key === 'home') {
      ev.preventDefault();
      frameAll(ed);
    } else if (!mod && key === 'f') {
      frameSelection(ed);
    } else if (!mod && VIEW_KEYS[ev.key]) {
      viewFrom(ed, VIEW_KEYS[ev.key]);
    } else if (!mod && key === 'tab' && (t === document.body || t === ed.viewA.canvas)) {
      // Only from the view (or nothing focused): elsewhere Tab moves the focus as usual.
      ev.preventDefault();
      if (ed.edit.active) ed.track(ed.edit.bind());
      else ed.edit.enter();
    }
  }, { capture: true });
}
