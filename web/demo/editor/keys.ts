// The editor's keyboard shortcuts: undo/redo, select all, clear the selection, gizmo modes.
import type { Editor } from './editor.ts';

/** Ctrl/Cmd+Z, Ctrl/Cmd+Shift+Z or Ctrl/Cmd+Y, Ctrl/Cmd+A, Escape, W/E/R (not while typing in a field). */
export function bindKeys(ed: Editor): void {
  // Capture phase: lil-gui stops key events from leaving its panel.
  window.addEventListener('keydown', (ev) => {
    const t = ev.target as HTMLElement | null;
    if (t && (t.tagName === 'INPUT' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA')) return;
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
    }
  }, { capture: true });
}
