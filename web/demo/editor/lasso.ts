// Lasso selection in view A: Alt-drag on empty space draws a free-hand outline; the handles inside
// it become the selection (Shift+Alt adds them to it). Its pointerdown listener is registered after
// the picking's, so a press on a handle never gets here (the picking stops it).
import type { Editor } from './editor.ts';
import { ui } from './page.ts';

type Point = { x: number; y: number };

/** True when `p` lies inside the polygon `poly` (even-odd rule). */
export function insidePolygon(p: Point, poly: Point[]): boolean {
  let inside = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const a = poly[i];
    const b = poly[j];
    if (a.y > p.y !== b.y > p.y && p.x < ((b.x - a.x) * (p.y - a.y)) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

export function bindLasso(ed: Editor): void {
  const canvas = ui.canvasA;
  const svg = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
  svg.id = 'lasso';
  svg.setAttribute('hidden', '');
  const path = document.createElementNS('http://www.w3.org/2000/svg', 'polygon');
  svg.append(path);
  document.body.append(svg);
  let lasso: { pointerId: number; points: Point[]; add: boolean } | null = null;
  const at = (ev: PointerEvent): Point => {
    const r = canvas.getBoundingClientRect();
    return { x: ev.clientX - r.left, y: ev.clientY - r.top };
  };
  const draw = (): void => {
    const r = canvas.getBoundingClientRect();
    Object.assign(svg.style, { left: `${r.left}px`, top: `${r.top}px`, width: `${r.width}px`, height: `${r.height}px` });
    path.setAttribute('points', (lasso?.points ?? []).map((p) => `${p.x},${p.y}`).join(' '));
  };
  canvas.addEventListener(
    'pointerdown',
    (ev) => {
      if (ev.button !== 0 || !ev.altKey || !ed.model || ed.gizmo.hovered) return;
      lasso = { pointerId: ev.pointerId, points: [at(ev)], add: ev.shiftKey };
      canvas.setPointerCapture(ev.pointerId);
      svg.removeAttribute('hidden');
      draw();
      ev.stopImmediatePropagation();
      ev.preventDefault();
    },
    { capture: true },
  );
  canvas.addEventListener('pointermove', (ev) => {
    if (!lasso || ev.pointerId !== lasso.pointerId) return;
    lasso.points.push(at(ev));
    draw();
  });
  const end = (ev: PointerEvent): void => {
    if (!lasso || ev.pointerId !== lasso.pointerId) return;
    const l = lasso;
    lasso = null;
    svg.setAttribute('hidden', '');
    if (canvas.hasPointerCapture(ev.pointerId)) canvas.releasePointerCapture(ev.pointerId);
    if (l.points.length < 3) return;
    const inside: number[] = [];
    ed.picking.handleScreen().forEach((s, i) => {
      if (insidePolygon(s, l.points)) inside.push(i);
    });
    ed.setSelection(l.add ? [...ed.selection, ...inside] : inside);
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
}
