// Exporting the three panels side by side: a PNG of the canvases, or an SVG drawn again through
// the SVG painter (the same picture, as vectors, with the texture embedded).
import { download } from '../common/page.ts';
import { showError, ui } from './page.ts';
import { SvgPainter } from './painter.ts';
import { drawPanel } from './render.ts';
import { METHODS } from './scene.ts';
import type { Teach } from './teach.ts';

const GAP = 8;

export function exportPng(app: Teach): void {
  const cs = METHODS.map((m) => ui.canvases[m]);
  const out = document.createElement('canvas');
  out.width = cs.reduce((s, c) => s + c.width, 0) + GAP * (cs.length - 1);
  out.height = Math.max(...cs.map((c) => c.height));
  const g = out.getContext('2d')!;
  g.fillStyle = '#ffffff';
  g.fillRect(0, 0, out.width, out.height);
  let x = 0;
  for (const c of cs) {
    g.drawImage(c, x, 0);
    x += c.width + GAP;
  }
  out.toBlob((blob) => {
    if (!blob) return showError(new Error('teach: the browser could not encode the PNG'));
    app.lastExport = { kind: 'png', bytes: blob.size };
    download('somigliana-2d.png', blob);
  }, 'image/png');
}

export function exportSvg(app: Teach): void {
  const scene = app.scene();
  const images = new Map<string, { url: string; width: number; height: number }>();
  images.set(app.texture.id, { url: app.texture.canvas.toDataURL('image/png'), width: app.texture.width, height: app.texture.height });
  let x = 0;
  const defs: string[] = [];
  const groups: string[] = [];
  let height = 0;
  METHODS.forEach((m, i) => {
    const v = app.views[m];
    const p = new SvgPainter(v.width, v.height, images, `p${i}`);
    drawPanel(p, v, scene, app.panelData(m), m === 'somigliana');
    defs.push(...p.defs);
    groups.push(`<g transform="translate(${x} 0)"><svg width="${v.width}" height="${v.height}" overflow="hidden">${p.parts.join('')}</svg></g>`);
    x += v.width + GAP;
    height = Math.max(height, v.height);
  });
  const svg =
    `<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="${x - GAP}" height="${height}" viewBox="0 0 ${x - GAP} ${height}">` +
    `<title>Somigliana 2D: MVC | Green | Somigliana</title><defs>${defs.join('')}</defs>${groups.join('')}</svg>\n`;
  const blob = new Blob([svg], { type: 'image/svg+xml' });
  app.lastExport = { kind: 'svg', bytes: blob.size, text: svg.slice(0, 400) };
  download('somigliana-2d.svg', blob);
}
