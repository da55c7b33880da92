// The mouse on the three panels: dragging a vertex deforms the cage (or moves the rest cage in
// “edit rest cage”), a click chooses the vertex or edge whose coordinate is shown, a double
// click on an edge inserts a vertex, Shift-click deletes one, right-click opens a menu of these
// actions (nothing happens without a choice in it), and in “draw cage” clicks add vertices until
// the first one is clicked again. Every edit is committed to the undo history.
import { CageError } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import { updateHeat } from './coords.ts';
import { segmentDistance } from './geometry.ts';
import { showError, ui } from './page.ts';
import type { V2 } from './pose.ts';
import { METHODS, toScreen, toWorld } from './scene.ts';
import type { Pick } from './scene.ts';
import type { Teach } from './teach.ts';

/** Pick radius of a vertex, CSS pixels. */
const HIT = 10;

interface Drag {
  method: Method;
  index: number;
  pointerId: number;
  x: number;
  y: number;
  moved: boolean;
}

function pointer(m: Method, ev: MouseEvent): V2 {
  const r = ui.canvases[m].getBoundingClientRect();
  return [ev.clientX - r.left, ev.clientY - r.top];
}

/** The deformed cage's vertex nearest to `p` (panel pixels) within `HIT`, or -1. */
function vertexAt(app: Teach, m: Method, p: V2): number {
  const v = app.views[m];
  let best = -1;
  let bestD = HIT;
  for (let i = 0; i < app.deformed.length / 2; i++) {
    const q = toScreen(v, app.deformed[2 * i], app.deformed[2 * i + 1]);
    const d = Math.hypot(q[0] - p[0], q[1] - p[1]);
    if (d <= bestD) {
      best = i;
      bestD = d;
    }
  }
  return best;
}

/** The deformed cage's edge nearest to `p` within 7 pixels, with the parameter of the nearest point on it. */
function edgeAt(app: Teach, m: Method, p: V2): { edge: number; t: number } | null {
  const v = app.views[m];
  const n = app.deformed.length / 2;
  let best: { edge: number; t: number } | null = null;
  let bestD = 7;
  for (let k = 0; k < n; k++) {
    const b = (k + 1) % n;
    const a0 = toScreen(v, app.deformed[2 * k], app.deformed[2 * k + 1]);
    const b0 = toScreen(v, app.deformed[2 * b], app.deformed[2 * b + 1]);
    const s = segmentDistance(p[0], p[1], a0[0], a0[1], b0[0], b0[1]);
    if (s.d < bestD) {
      bestD = s.d;
      best = { edge: k, t: s.t };
    }
  }
  return best;
}

/** Shows the coordinate of `pick` in the field view (turning the field on). */
function choose(app: Teach, pick: Pick): void {
  app.pick = pick;
  ui.pick.value = `${pick.kind === 'vertex' ? 'v' : 'e'}${pick.index}`;
  app.overlays.field = true;
  ui.field.checked = true;
  updateHeat(app);
  app.requestFrame();
}

function closeDrawing(app: Teach): void {
  const flat = Float64Array.from(app.drawing);
  app.drawing = [];
  app.mode = 'edit';
  app.setRest(flat);
  app.setMode(app.validation.ok ? 'deform' : 'edit');
  app.commit();
}

function insertVertex(app: Teach, edge: number, t: number): void {
  const n = app.rest.length / 2;
  const b = (edge + 1) % n;
  const lerp = (c: Float64Array): number[] => [c[2 * edge] + t * (c[2 * b] - c[2 * edge]), c[2 * edge + 1] + t * (c[2 * b + 1] - c[2 * edge + 1])];
  const ins = (c: Float64Array): Float64Array => {
    const out = Array.from(c);
    out.splice(2 * edge + 2, 0, ...lerp(c));
    return Float64Array.from(out);
  };
  app.pick = { kind: 'vertex', index: edge + 1 };
  app.setRest(ins(app.rest), ins(app.deformed));
  app.commit();
}

function deleteVertex(app: Teach, i: number): void {
  if (app.rest.length / 2 <= 3) {
    showError(new CageError('too-few-vertices', 'teach: a cage needs at least 3 vertices; this one cannot lose another'));
    return;
  }
  const del = (c: Float64Array): Float64Array => {
    const out = Array.from(c);
    out.splice(2 * i, 2);
    return Float64Array.from(out);
  };
  app.pick = { kind: 'vertex', index: 0 };
  app.setRest(del(app.rest), del(app.deformed));
  app.commit();
}

/** The right-click menu at (x, y) (client pixels): the actions for the vertex or edge there. */
function openMenu(app: Teach, m: Method, ev: MouseEvent): void {
  const p = pointer(m, ev);
  const i = vertexAt(app, m, p);
  const e = i < 0 ? edgeAt(app, m, p) : null;
  const items: [string, () => void][] = [];
  if (i >= 0) {
    items.push([`show the coordinate of vertex ${i}`, () => choose(app, { kind: 'vertex', index: i })]);
    items.push([`delete vertex ${i}`, () => deleteVertex(app, i)]);
  } else if (e) {
    items.push([`show the coordinate of edge ${e.edge}`, () => choose(app, { kind: 'edge', index: e.edge })]);
    items.push([`insert a vertex here`, () => insertVertex(app, e.edge, e.t)]);
  }
  const menu = ui.ctxMenu;
  if (!items.length || app.mode === 'draw') {
    menu.hidden = true;
    return;
  }
  menu.innerHTML = '';
  items.forEach(([text, act], j) => {
    const b = document.createElement('button');
    b.type = 'button';
    b.setAttribute('role', 'menuitem');
    b.dataset.action = j === 0 ? 'show' : i >= 0 ? 'delete' : 'insert';
    b.textContent = text;
    b.addEventListener('click', () => {
      menu.hidden = true;
      act();
    });
    menu.append(b);
  });
  menu.hidden = false;
  const w = menu.offsetWidth;
  const h = menu.offsetHeight;
  menu.style.left = `${Math.max(0, Math.min(ev.clientX, window.innerWidth - w - 4))}px`;
  menu.style.top = `${Math.max(0, Math.min(ev.clientY, window.innerHeight - h - 4))}px`;
  (menu.firstElementChild as HTMLElement | null)?.focus();
}

export function bindInput(app: Teach): void {
  let drag: Drag | null = null;

  const onDown = (m: Method, ev: PointerEvent): void => {
    if (ev.button !== 0) return;
    ui.ctxMenu.hidden = true;
    const p = pointer(m, ev);
    const w = toWorld(app.views[m], p[0], p[1]);
    if (app.mode === 'draw') {
      if (app.drawing.length >= 6) {
        const first = toScreen(app.views[m], app.drawing[0], app.drawing[1]);
        if (Math.hypot(first[0] - p[0], first[1] - p[1]) <= HIT) {
          closeDrawing(app);
          return;
        }
      }
      app.drawing.push(w[0], w[1]);
      app.requestFrame();
      return;
    }
    const i = vertexAt(app, m, p);
    if (i >= 0) {
      if (ev.shiftKey) {
        deleteVertex(app, i);
        return;
      }
      drag = { method: m, index: i, pointerId: ev.pointerId, x: p[0], y: p[1], moved: false };
      app.active = i;
      ui.canvases[m].setPointerCapture(ev.pointerId);
      ev.preventDefault();
      app.requestFrame();
      return;
    }
    const e = edgeAt(app, m, p);
    if (e) choose(app, { kind: 'edge', index: e.edge });
  };

  const onMove = (m: Method, ev: PointerEvent): void => {
    const p = pointer(m, ev);
    const w = toWorld(app.views[m], p[0], p[1]);
    if (app.mode === 'draw') {
      app.cursor = w;
      app.requestFrame();
      return;
    }
    if (drag && drag.pointerId === ev.pointerId) {
      if (!drag.moved && Math.hypot(p[0] - drag.x, p[1] - drag.y) < 3) return;
      drag.moved = true;
      const dw = toWorld(app.views[drag.method], ...pointer(drag.method, ev));
      app.deformed[2 * drag.index] = dw[0];
      app.deformed[2 * drag.index + 1] = dw[1];
      if (app.mode === 'edit') {
        app.rest = Float64Array.from(app.deformed);
        app.rebuildPending = true;
        app.requestFrame();
      } else {
        app.deform();
      }
      return;
    }
    const hover = vertexAt(app, m, p);
    if (hover !== app.hover) {
      app.hover = hover;
      for (const c of Object.values(ui.canvases)) c.classList.toggle('over-handle', hover >= 0);
      app.requestFrame();
    }
  };

  const onUp = (ev: PointerEvent): void => {
    const d = drag;
    if (!d || d.pointerId !== ev.pointerId) return;
    drag = null;
    app.active = -1;
    const c = ui.canvases[d.method];
    if (c.hasPointerCapture(ev.pointerId)) c.releasePointerCapture(ev.pointerId);
    if (!d.moved) choose(app, { kind: 'vertex', index: d.index });
    else {
      if (app.mode === 'edit') {
        app.rebuildPending = false;
        app.setRest(Float64Array.from(app.deformed));
        app.mode = 'edit';
      }
      app.commit();
    }
    app.requestFrame();
  };

  const onDoubleClick = (m: Method, ev: MouseEvent): void => {
    if (app.mode === 'draw') return;
    const p = pointer(m, ev);
    if (vertexAt(app, m, p) >= 0) return;
    const e = edgeAt(app, m, p);
    if (e) insertVertex(app, e.edge, e.t);
  };

  for (const m of METHODS) {
    const canvas = ui.canvases[m];
    canvas.addEventListener('pointerdown', (ev) => onDown(m, ev));
    canvas.addEventListener('pointermove', (ev) => onMove(m, ev));
    canvas.addEventListener('pointerup', (ev) => onUp(ev));
    canvas.addEventListener('pointercancel', (ev) => onUp(ev));
    canvas.addEventListener('dblclick', (ev) => onDoubleClick(m, ev));
    canvas.addEventListener('contextmenu', (ev) => {
      ev.preventDefault();
      openMenu(app, m, ev);
    });
    canvas.addEventListener('pointerleave', () => {
      app.cursor = null;
      app.requestFrame();
    });
    new ResizeObserver(() => app.resize()).observe(canvas);
  }
}

/** A press anywhere outside the menu closes it. */
document.addEventListener('pointerdown', (ev) => {
  if (!ui.ctxMenu.hidden && !ui.ctxMenu.contains(ev.target as Node)) ui.ctxMenu.hidden = true;
});
