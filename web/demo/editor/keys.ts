// The editor's keyboard shortcuts: undo/redo, select all, clear the selection, gizmo modes,
// framing and the axis views (as Blender: Home, F here for the selection, 1 / 3 / 7 on the
// numpad or the main row), and Tab in the view for the cage edit mode.
import { frameAll, frameSelection, viewFrom } from './display.ts';
import type { Editor } from './editor.ts';

const VIEW_KEYS: Record<string, 'front' | 'side' | 'top'> = { '1': 'front', '3': 'side', '7': 'top' };

/**
 * Ctrl/Cmd+Z, Ctrl/Cmd+Shift+Z or Ctrl/Cmd+Y, Ctrl/Cmd+A, Escape, W/E/R, Home, F, 1/3/7, Tab
 * (not while typing in a field or while a dialog is open).
 */
export function bindKeys(ed: Editor): void {
  // Tab toggles the cage edit mode in a view the user works in (clicked, or focused by a script);
  // a view reached by Tab itself (keyboard navigation) lets the next Tab move on, so that Tab
  // reaches every control.
  let lastKeyTab = false;
  let tabbedIn = false;
  ed.viewA.canvas.addEventListener('focus', () => (tabbedIn = lastKeyTab));
  window.addEventListener(
    'pointerdown',
    (ev) => {
      lastKeyTab = false;
      if (ev.target === ed.viewA.canvas) tabbedIn = false;
    },
    { capture: true },
  );
  // Capture phase: lil-gui stops key events from leaving its panel.
  window.addEventListener('keydown', (ev) => {
    lastKeyTab = ev.key === 'Tab';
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
    } else if (!mod && !ev.shiftKey && key === 'tab' && t === ed.viewA.canvas && !tabbedIn) {
      // Only from the view: elsewhere Tab moves the focus as usual.
      ev.preventDefault();
      if (ed.edit.active) ed.track(ed.edit.bind());
      else ed.edit.enter();
    }
  }, { capture: true });
}
