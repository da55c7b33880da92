// The page's layout around the views: the views take the space beside the panel (the panel
// never covers a view); the notices, the cage status, the status line and the help (folded to a
// button at first) stack in one dock at the bottom left, so that none covers another. On a narrow screen (a phone) the panel is a
// drawer, closed at first, over the full-screen view.
import type GUI from 'lil-gui';
import { ui } from './page.ts';

/** Below this width (CSS pixels) the panel is a drawer over the view. */
export const NARROW = 700;

const narrow = (): boolean => window.innerWidth < NARROW;

/** The dock and the help toggle; the panel's room is set by `bindPanel`. */
export function layoutPage(): void {
  const dock = document.createElement('div');
  dock.id = 'dock';
  dock.append(ui.notice, ui.cageStatus, ui.hud);
  document.body.append(dock);

  const help = document.getElementById('help');
  if (help) {
    dock.append(help);
    const toggle = document.createElement('button');
    toggle.id = 'help-toggle';
    toggle.type = 'button';
    toggle.textContent = '?';
    toggle.title = 'mouse and keyboard help';
    const fold = (closed: boolean): void => {
      help.classList.toggle('folded', closed);
      toggle.setAttribute('aria-expanded', String(!closed));
      toggle.textContent = closed ? '?' : '×';
      toggle.setAttribute('aria-label', closed ? 'show the help' : 'hide the help');
    };
    toggle.addEventListener('click', () => fold(!help.classList.contains('folded')));
    help.prepend(toggle);
    fold(true);
  }
}

/** Keeps the views beside the open panel (wide screens); a drawer closed at first on narrow ones. */
export function bindPanel(gui: GUI): void {
  const el = gui.domElement;
  if (narrow()) gui.close();
  const room = (): void => {
    const open = !gui._closed;
    const space = !narrow() && open ? el.offsetWidth + 24 : 0;
    document.documentElement.style.setProperty('--panel-space', `${space}px`);
    document.body.classList.toggle('drawer-open', narrow() && open);
  };
  gui.onOpenClose(() => room());
  new ResizeObserver(room).observe(el);
  window.addEventListener('resize', room);
  room();
}
