// One drawing vocabulary, two back ends: a canvas (the live view, PNG export) and an SVG
// document (the vector export). Coordinates are CSS pixels, y down.

export interface Style {
  fill?: string;
  stroke?: string;
  width?: number;
  dash?: number[];
  /** Fill rule for `path` with several loops. */
  evenOdd?: boolean;
  alpha?: number;
}

export interface TextStyle {
  colour: string;
  size: number;
  align?: 'left' | 'center' | 'right';
  bold?: boolean;
  /** A white outline, for labels drawn over pictures. */
  halo?: boolean;
}

export interface Painter {
  readonly width: number;
  readonly height: number;
  clear(colour: string): void;
  /** One or more loops/polylines (flat xy each) in one path. */
  path(loops: ArrayLike<number>[], closed: boolean, style: Style): void;
  /** Separate segments `[x0, y0, x1, y1, …]` in one stroke. */
  segments(seg: ArrayLike<number>, style: Style): void;
  circle(x: number, y: number, r: number, style: Style): void;
  text(x: number, y: number, s: string, style: TextStyle): void;
  /** Width in pixels of `s` drawn at `size` (the same font as `text`). */
  measure(s: string, size: number, bold?: boolean): number;
  /** Draws the triangle `src` (texture pixels) of `image` onto the triangle `dst`. */
  texturedTriangle(image: CanvasImageSource, imageId: string, src: ArrayLike<number>, dst: ArrayLike<number>): void;
}

/** The affine map [a, b, c, d, e, f] (x' = a x + c y + e, y' = b x + d y + f) taking triangle s to triangle d. */
export function affine(s: ArrayLike<number>, d: ArrayLike<number>): [number, number, number, number, number, number] | null {
  const [x0, y0, x1, y1, x2, y2] = [s[0], s[1], s[2], s[3], s[4], s[5]];
  const det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
  if (Math.abs(det) < 1e-12) return null;
  const ux = [d[2] - d[0], d[4] - d[0]];
  const uy = [d[3] - d[1], d[5] - d[1]];
  // Solve [a c; b d] · [s1 − s0, s2 − s0] = [d1 − d0, d2 − d0].
  const i00 = (y2 - y0) / det;
  const i01 = -(x2 - x0) / det;
  const i10 = -(y1 - y0) / det;
  const i11 = (x1 - x0) / det;
  const a = ux[0] * i00 + ux[1] * i10;
  const c = ux[0] * i01 + ux[1] * i11;
  const b = uy[0] * i00 + uy[1] * i10;
  const dd = uy[0] * i01 + uy[1] * i11;
  return [a, b, c, dd, d[0] - a * x0 - c * y0, d[1] - b * x0 - dd * y0];
}

/** The triangle grown by `px` pixels about its centroid, hiding the seams between neighbours. */
function grow(t: ArrayLike<number>, px: number): number[] {
  const cx = (t[0] + t[2] + t[4]) / 3;
  const cy = (t[1] + t[3] + t[5]) / 3;
  const out: number[] = [];
  for (let k = 0; k < 3; k++) {
    const dx = t[2 * k] - cx;
    const dy = t[2 * k + 1] - cy;
    const l = Math.hypot(dx, dy) || 1;
    out.push(t[2 * k] + (dx / l) * px, t[2 * k + 1] + (dy / l) * px);
  }
  return out;
}

let measurer: CanvasRenderingContext2D | null = null;

/** Width of `s` in the painters' font, measured on an offscreen canvas (both back ends agree). */
export function textWidth(s: string, size: number, bold = false): number {
  measurer ??= document.createElement('canvas').getContext('2d');
  if (!measurer) return 0.6 * size * s.length;
  measurer.font = `${bold ? '600 ' : ''}${size}px system-ui, sans-serif`;
  return measurer.measureText(s).width;
}

export class CanvasPainter implements Painter {
  constructor(
    readonly ctx: CanvasRenderingContext2D,
    readonly width: number,
    readonly height: number,
  ) {}

  clear(colour: string): void {
    this.ctx.fillStyle = colour;
    this.ctx.fillRect(0, 0, this.width, this.height);
  }

  private apply(p: Path2D, style: Style): void {
    const { ctx } = this;
    ctx.globalAlpha = style.alpha ?? 1;
    if (style.fill) {
      ctx.fillStyle = style.fill;
      ctx.fill(p, style.evenOdd ? 'evenodd' : 'nonzero');
    }
    if (style.stroke) {
      ctx.strokeStyle = style.stroke;
      ctx.lineWidth = style.width ?? 1;
      ctx.lineJoin = 'round';
      ctx.lineCap = 'round';
      ctx.setLineDash(style.dash ?? []);
      ctx.stroke(p);
      ctx.setLineDash([]);
    }
    ctx.globalAlpha = 1;
  }

  path(loops: ArrayLike<number>[], closed: boolean, style: Style): void {
    const p = new Path2D();
    for (const l of loops) {
      if (l.length < 4) continue;
      p.moveTo(l[0], l[1]);
      for (let i = 2; i < l.length; i += 2) p.lineTo(l[i], l[i + 1]);
      if (closed) p.closePath();
    }
    this.apply(p, style);
  }

  segments(seg: ArrayLike<number>, style: Style): void {
    const p = new Path2D();
    for (let i = 0; i + 3 < seg.length; i += 4) {
      p.moveTo(seg[i], seg[i + 1]);
      p.lineTo(seg[i + 2], seg[i + 3]);
    }
    this.apply(p, style);
  }

  circle(x: number, y: number, r: number, style: Style): void {
    const p = new Path2D();
    p.arc(x, y, r, 0, 2 * Math.PI);
    this.apply(p, style);
  }

  text(x: number, y: number, s: string, style: TextStyle): void {
    const { ctx } = this;
    ctx.fillStyle = style.colour;
    ctx.font = `${style.bold ? '600 ' : ''}${style.size}px system-ui, sans-serif`;
    ctx.textAlign = style.align ?? 'left';
    ctx.textBaseline = 'alphabetic';
    if (style.halo) {
      ctx.strokeStyle = 'rgba(255, 255, 255, 0.9)';
      ctx.lineWidth = 3;
      ctx.lineJoin = 'round';
      ctx.strokeText(s, x, y);
    }
    ctx.fillText(s, x, y);
  }

  measure(s: string, size: number, bold = false): number {
    return textWidth(s, size, bold);
  }

  texturedTriangle(image: CanvasImageSource, _id: string, src: ArrayLike<number>, dst: ArrayLike<number>): void {
    const m = affine(src, dst);
    if (!m) return;
    const { ctx } = this;
    const g = grow(dst, 0.6);
    ctx.save();
    ctx.beginPath();
    ctx.moveTo(g[0], g[1]);
    ctx.lineTo(g[2], g[3]);
    ctx.lineTo(g[4], g[5]);
    ctx.closePath();
    ctx.clip();
    ctx.transform(m[0], m[1], m[2], m[3], m[4], m[5]);
    ctx.drawImage(image, 0, 0);
    ctx.restore();
  }
}

const f = (v: number): string => (Math.round(v * 100) / 100).toString();
const esc = (s: string): string => s.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;').replace(/"/g, '&quot;');

/** Writes the drawing as SVG elements; `images` maps an image id to its data URL (embedded once in <defs>). */
export class SvgPainter implements Painter {
  readonly parts: string[] = [];
  readonly defs: string[] = [];
  private clipCount = 0;
  private readonly embedded = new Set<string>();

  constructor(
    readonly width: number,
    readonly height: number,
    private readonly images: Map<string, { url: string; width: number; height: number }>,
    private readonly prefix: string,
  ) {}

  private attrs(style: Style): string {
    let a = ` fill="${style.fill ?? 'none'}"`;
    if (style.evenOdd) a += ' fill-rule="evenodd"';
    if (style.stroke) {
      a += ` stroke="${style.stroke}" stroke-width="${f(style.width ?? 1)}" stroke-linejoin="round" stroke-linecap="round"`;
      if (style.dash?.length) a += ` stroke-dasharray="${style.dash.join(' ')}"`;
    }
    if (style.alpha !== undefined && style.alpha !== 1) a += ` opacity="${f(style.alpha)}"`;
    return a;
  }

  clear(colour: string): void {
    this.parts.push(`<rect width="${f(this.width)}" height="${f(this.height)}" fill="${colour}"/>`);
  }

  path(loops: ArrayLike<number>[], closed: boolean, style: Style): void {
    let d = '';
    for (const l of loops) {
      if (l.length < 4) continue;
      d += `M${f(l[0])} ${f(l[1])}`;
      for (let i = 2; i < l.length; i += 2) d += `L${f(l[i])} ${f(l[i + 1])}`;
      if (closed) d += 'Z';
    }
    if (d) this.parts.push(`<path d="${d}"${this.attrs(style)}/>`);
  }

  segments(seg: ArrayLike<number>, style: Style): void {
    let d = '';
    for (let i = 0; i + 3 < seg.length; i += 4) d += `M${f(seg[i])} ${f(seg[i + 1])}L${f(seg[i + 2])} ${f(seg[i + 3])}`;
    if (d) this.parts.push(`<path d="${d}"${this.attrs(style)}/>`);
  }

  circle(x: number, y: number, r: number, style: Style): void {
    this.parts.push(`<circle cx="${f(x)}" cy="${f(y)}" r="${f(r)}"${this.attrs(style)}/>`);
  }

  text(x: number, y: number, s: string, style: TextStyle): void {
    const anchor = style.align === 'center' ? 'middle' : style.align === 'right' ? 'end' : 'start';
    this.parts.push(
      `<text x="${f(x)}" y="${f(y)}" font-family="system-ui, sans-serif" font-size="${style.size}"${style.bold ? ' font-weight="600"' : ''} text-anchor="${anchor}" fill="${style.colour}"${style.halo ? ' stroke="#ffffff" stroke-width="3" stroke-opacity="0.9" paint-order="stroke"' : ''}>${esc(s)}</text>`,
    );
  }

  measure(s: string, size: number, bold = false): number {
    return textWidth(s, size, bold);
  }

  texturedTriangle(_image: CanvasImageSource, id: string, src: ArrayLike<number>, dst: ArrayLike<number>): void {
    const m = affine(src, dst);
    const img = this.images.get(id);
    if (!m || !img) return;
    const ref = `${this.prefix}-${id}`;
    if (!this.embedded.has(ref)) {
      this.embedded.add(ref);
      this.defs.push(`<image id="${ref}" href="${img.url}" width="${img.width}" height="${img.height}"/>`);
    }
    const c = `${this.prefix}-c${this.clipCount++}`;
    const g = grow(dst, 0.4);
    this.defs.push(`<clipPath id="${c}"><polygon points="${g.map(f).join(' ')}"/></clipPath>`);
    // The clip goes on a group: on the <use> itself it would be read in the transformed space.
    this.parts.push(`<g clip-path="url(#${c})"><use href="#${ref}" transform="matrix(${m.map((v) => v.toPrecision(6)).join(' ')})"/></g>`);
  }
}
