// The influence view: the mesh painted with the weight of the selected cage vertex at each mesh
// point, the magnitude (Euclidean norm) of that vertex's numbers in the point's row of stored
// coordinates (the library's `CageDeformer.row`: Somigliana's nine ν-free numbers, Green's and
// mean value's φ), with a colour bar of the value range; side by side, each view with its own
// deformer's weights. The coordinates come from a deformer computed on the page in chunks (the
// pools' live in their workers), once per model and method.
import { Color, Float32BufferAttribute, MeshStandardMaterial } from 'three';
import { CageDeformer, SomiglianaError } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import type { Editor } from './editor.ts';
import type { Model } from './models.ts';
import type { View } from './view.ts';
import { notice, showError, ui } from './page.ts';
import { METHOD_NAMES } from './precompute.ts';

/** Viridis, five stops: the map of the mesh colours and of the colour bar. */
const STOPS = ['#440154', '#3b528b', '#21918c', '#5ec962', '#fde725'].map((c) => new Color(c));

export function rampColour(t: number, out = new Color()): Color {
  const x = Math.min(1, Math.max(0, t)) * (STOPS.length - 1);
  const i = Math.min(STOPS.length - 2, Math.floor(x));
  return out.copy(STOPS[i]).lerp(STOPS[i + 1], x - i);
}

/** Numbers per cage vertex at the start of a row (docs of the crate's layout module). */
const VERTEX_STRIDE: Record<Method, number> = { somigliana: 9, green: 1, mvc: 1 };

interface Weights {
  model: Model;
  /** Point-major: `data[p · vertices + v]`. */
  data: Float32Array;
  vertices: number;
}

export class Influence {
  on = false;
  /** The weights of each deformer computed for the current model. */
  private weights = new Map<Method, Weights>();
  private jobs = new Map<Method, Promise<void>>();
  /** What each view (A, B) shows, as a key; '' forces a repaint. */
  private shown = ['', ''];
  private bar: HTMLDivElement;

  constructor(private readonly ed: Editor) {
    this.bar = document.createElement('div');
    this.bar.id = 'influence-bar';
    this.bar.className = 'panel';
    this.bar.hidden = true;
    ui.hud.before(this.bar);
  }

  /** The vertex whose weights are painted: the last one selected. */
  vertex(): number {
    let last = -1;
    for (const i of this.ed.selection) last = i;
    return last;
  }

  /** The weights of `vertex` (one per mesh point) for `method` (default: view A's), or null before they are computed. */
  column(vertex: number, method: Method = this.ed.method): Float32Array | null {
    const w = this.weights.get(method);
    if (!w || w.model !== this.ed.model || vertex < 0 || vertex >= w.vertices) return null;
    const n = w.data.length / w.vertices;
    const out = new Float32Array(n);
    for (let p = 0; p < n; p++) out[p] = w.data[p * w.vertices + vertex];
    return out;
  }

  /** Computed and painted (for the tests: resolves when the colours are on screen or turned off). */
  async ready(): Promise<void> {
    do {
      await Promise.all(this.jobs.values());
      await this.ed.calm();
    } while (this.jobs.size);
  }

  changed(): void {
    this.shown = ['', ''];
    this.ed.needsRender = true;
    if (this.on && this.ed.edit.active) notice('The influence view shows the bound cage: bind the edited cage first (Tab).', 4000);
    else if (this.on && this.ed.model) for (const m of this.methods()) this.compute(this.ed.model, m);
  }

  private methods(): Method[] {
    const ed = this.ed;
    return ed.compare && ed.viewB ? [ed.method, ed.compare] : [ed.method];
  }

  private compute(model: Model, method: Method): void {
    if (this.jobs.has(method) || this.weights.get(method)?.model === model) return;
    const run = async (): Promise<void> => {
      notice(`Influence view: computing the ${METHOD_NAMES[method]} coordinates on the page…`, 3000);
      const points = model.mesh.positions;
      const d = await CageDeformer.compute(model.cage, points, { method, chunk: 256 });
      try {
        const V = model.rest.length / 3;
        const stride = VERTEX_STRIDE[method];
        const n = points.length / 3;
        const data = new Float32Array(n * V);
        for (let p = 0; p < n; p++) {
          const row = d.row(p);
          for (let v = 0; v < V; v++) {
            let s = 0;
            for (let k = 0; k < stride; k++) s += row[v * stride + k] ** 2;
            data[p * V + v] = Math.sqrt(s);
          }
        }
        if (this.ed.model === model) this.weights.set(method, { model, data, vertices: V });
      } finally {
        d.dispose();
      }
    };
    const job = run()
      .catch((e) => {
        if (!(e instanceof SomiglianaError && e.code === 'disposed')) showError(e);
      })
      .finally(() => {
        this.jobs.delete(method);
        this.shown = ['', ''];
        this.ed.needsRender = true;
      });
    this.jobs.set(method, job);
  }

  /** Before each frame: paints (or unpaints) each view's mesh when what it should show changed; the colour bar. */
  beforeRender(): void {
    const ed = this.ed;
    const model = ed.model;
    const active = this.on && !!model && !ed.edit.active;
    const vertex = this.vertex();
    const views: [View | null, Method | null][] = [
      [ed.viewA, ed.method],
      [ed.viewB, ed.compare],
    ];
    const ranges: string[] = [];
    views.forEach(([view, method], slot) => {
      const painting = active && !!view && !!method && (slot === 0 || !!ed.compare);
      const column = painting ? this.column(vertex, method!) : null;
      if (painting && !column) this.compute(model!, method!);
      let max = 0;
      for (const x of column ?? []) max = Math.max(max, x);
      if (column) ranges.push(`${METHOD_NAMES[method!]} 0 … ${max.toPrecision(3)}`);
      const key = column ? `${model!.id}:${method}:${vertex}` : 'off';
      if (key === this.shown[slot] || !view) return;
      if (paint(view, column, max)) this.shown[slot] = key;
    });
    if (!active) this.bar.hidden = true;
    else this.showBar(vertex, ranges);
  }

  private showBar(vertex: number, ranges: string[]): void {
    const text = vertex < 0 ? 'Influence view: select a cage vertex to paint its weight on the mesh.' : ranges.length ? `weight of cage vertex ${vertex + 1} (|coordinate|)` : 'Influence view: computing…';
    const key = `${text}|${ranges.join('|')}`;
    this.bar.hidden = false;
    if (this.bar.dataset.key === key) return;
    this.bar.dataset.key = key;
    this.bar.replaceChildren();
    const title = document.createElement('div');
    title.textContent = text;
    this.bar.append(title);
    if (vertex < 0) return;
    const gradient = STOPS.map((s, i) => `#${s.getHexString()} ${(100 * i) / (STOPS.length - 1)}%`).join(', ');
    for (const range of ranges) {
      const [name, span] = range.split(/ (?=0 …)/);
      const row = document.createElement('div');
      row.className = 'bar-row';
      const label = document.createElement('span');
      label.textContent = name;
      const lo = document.createElement('span');
      lo.textContent = '0';
      const strip = document.createElement('span');
      strip.className = 'strip';
      strip.style.background = `linear-gradient(to right, ${gradient})`;
      const hi = document.createElement('span');
      hi.className = 'max';
      hi.textContent = span.replace('0 … ', '');
      row.append(label, lo, strip, hi);
      this.bar.append(row);
    }
  }
}

/** Paints a view's mesh with `column / max` (null: its own colour again); false while the view has no mesh. */
function paint(view: View, column: Float32Array | null, max: number): boolean {
  const mesh = view.mesh;
  const target = view.target;
  if (!mesh || !target) return false;
  const material = mesh.material as MeshStandardMaterial;
  if (material.userData.colour === undefined) material.userData.colour = material.color.getHex();
  if (column) {
    const colours = new Float32Array(3 * column.length);
    const c = new Color();
    for (let p = 0; p < column.length; p++) rampColour(max > 0 ? column[p] / max : 0, c).toArray(colours, 3 * p);
    target.geometry.setAttribute('color', new Float32BufferAttribute(colours, 3));
  }
  material.color.setHex(column ? 0xffffff : material.userData.colour);
  material.vertexColors = !!column;
  material.needsUpdate = true;
  return true;
}
