// The influence view: the mesh painted with the weight of the selected cage vertex at each mesh
// point, the magnitude (Euclidean norm) of that vertex's numbers in the point's row of stored
// coordinates (the library's `CageDeformer.row`: Somigliana's nine ν-free numbers, Green's and
// mean value's φ), with a colour bar of the value range. The coordinates come from a deformer
// computed on the page in chunks (the pools' live in their workers), once per model and method.
import { Color, Float32BufferAttribute, MeshStandardMaterial } from 'three';
import { CageDeformer, SomiglianaError } from '../../src/index.ts';
import type { Method } from '../../src/index.ts';
import type { Editor } from './editor.ts';
import type { Model } from './models.ts';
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

export class Influence {
  on = false;
  /** Weights, point-major: `weights[p · V + v]`, for `model` and `method`. */
  private weights: { model: Model; method: Method; data: Float32Array; vertices: number } | null = null;
  private job: Promise<void> | null = null;
  private shown = '';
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

  /** The painted weights of `vertex` (one per mesh point), or null before they are computed. */
  column(vertex: number): Float32Array | null {
    const w = this.weights;
    if (!w || vertex < 0 || vertex >= w.vertices) return null;
    const n = w.data.length / w.vertices;
    const out = new Float32Array(n);
    for (let p = 0; p < n; p++) out[p] = w.data[p * w.vertices + vertex];
    return out;
  }

  /** Computed and painted (for the tests: resolves when the colours are on screen or turned off). */
  async ready(): Promise<void> {
    do {
      await this.job;
      await this.ed.calm();
    } while (this.job);
  }

  changed(): void {
    this.shown = '';
    this.ed.needsRender = true;
    const ed = this.ed;
    if (this.on && ed.edit.active) notice('The influence view shows the bound cage: bind the edited cage first (Tab).', 4000);
    else if (this.on && ed.model && !(this.weights?.model === ed.model && this.weights.method === ed.method)) this.compute(ed.model, ed.method);
  }

  private compute(model: Model, method: Method): void {
    if (this.job) return;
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
        if (this.ed.model === model) this.weights = { model, method, data, vertices: V };
      } finally {
        d.dispose();
      }
    };
    this.job = run()
      .catch((e) => {
        if (!(e instanceof SomiglianaError && e.code === 'disposed')) showError(e);
      })
      .finally(() => {
        this.job = null;
        this.shown = '';
        this.ed.needsRender = true;
      });
  }

  /** Before each frame: paints (or unpaints) the mesh of view A when what it should show changed. */
  beforeRender(): void {
    const ed = this.ed;
    const model = ed.model;
    const active = this.on && !!model && !ed.edit.active;
    const vertex = this.vertex();
    const key = active ? `${model!.id}:${ed.method}:${vertex}:${this.weights?.data.length ?? 0}` : 'off';
    if (key === this.shown) return;
    const view = ed.viewA;
    const mesh = view.mesh;
    const target = view.target;
    if (!mesh || !target) return;
    const material = mesh.material as MeshStandardMaterial;
    const w = this.weights;
    const fresh = w && w.model === model && w.method === ed.method;
    if (active && !fresh) this.compute(model!, ed.method);
    const column = active && fresh ? this.column(vertex) : null;
    if (!column) {
      material.vertexColors = false;
      material.color.setHex(material.userData.colour ?? material.color.getHex());
      material.needsUpdate = true;
      this.bar.hidden = true;
      this.shown = active && fresh ? key : active ? '' : 'off';
      if (active && fresh && vertex < 0) this.showBar(null, 0);
      return;
    }
    let max = 0;
    for (const x of column) max = Math.max(max, x);
    const colours = new Float32Array(3 * column.length);
    const c = new Color();
    for (let p = 0; p < column.length; p++) rampColour(max > 0 ? column[p] / max : 0, c).toArray(colours, 3 * p);
    target.geometry.setAttribute('color', new Float32BufferAttribute(colours, 3));
    if (material.userData.colour === undefined) material.userData.colour = material.color.getHex();
    material.color.setHex(0xffffff);
    material.vertexColors = true;
    material.needsUpdate = true;
    this.showBar(vertex, max);
    this.shown = key;
  }

  private showBar(vertex: number | null, max: number): void {
    this.bar.hidden = false;
    if (vertex === null) {
      this.bar.textContent = 'Influence view: select a cage vertex to paint its weight on the mesh.';
      return;
    }
    const gradient = STOPS.map((s, i) => `#${s.getHexString()} ${(100 * i) / (STOPS.length - 1)}%`).join(', ');
    this.bar.innerHTML = '';
    const title = document.createElement('div');
    title.textContent = `weight of cage vertex ${vertex + 1} (|coordinate|, ${METHOD_NAMES[this.ed.method]})`;
    const row = document.createElement('div');
    row.className = 'bar-row';
    const lo = document.createElement('span');
    lo.textContent = '0';
    const strip = document.createElement('span');
    strip.className = 'strip';
    strip.style.background = `linear-gradient(to right, ${gradient})`;
    const hi = document.createElement('span');
    hi.className = 'max';
    hi.textContent = max.toPrecision(3);
    row.append(lo, strip, hi);
    this.bar.append(title, row);
  }
}
