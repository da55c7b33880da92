// The explanation panel: the seven steps of the Somigliana deformation
// (docs/math.md#deformation-pipeline), each with its formula (KaTeX, one line per equation so
// that it fits the panel), a glossary of every symbol it introduces (hovering an entry
// highlights that quantity on the Somigliana panel) and the engine's numbers for the cage on
// screen (the library's pose2D: the values the deformation itself uses).

import katex from 'katex';
import type { DeformParams } from '../../src/index.ts';
import { tractionFactors } from './fields.ts';
import type { Pose, V2 } from './pose.ts';

/** What a glossary entry highlights on the Somigliana panel. */
export type Highlight =
  | 'rest'
  | 'deformed'
  | 'registered'
  | 'centroids'
  | 'rotation'
  | 'edge-normals'
  | 'edge-rotations'
  | 'vertex-normals'
  | 'vertex-rotations'
  | 'edge-lengths'
  | 'stretch-labels'
  | 'tractions'
  | 'balanced'
  | 'net-force'
  | 'probe'
  | 'vertex-field'
  | 'edge-field';

export interface StepContext {
  pose: Pose;
  params: Required<DeformParams>;
  /** Step 7: the probe point and where the library's deformation puts it. */
  probe: { x: V2; library: V2 } | null;
}

export interface GlossaryEntry {
  /** The symbol as it appears in the formula. */
  sym: string;
  text: string;
  show?: Highlight;
}

export interface Step {
  title: string;
  /** What the canvas highlights. */
  shows: string;
  /** One equation per line. */
  tex: string[];
  symbols: GlossaryEntry[];
  numbers: (c: StepContext) => string;
}

const deg = (a: number): string => `${((a * 180) / Math.PI).toFixed(2)}°`;
const num = (x: number, d = 4): string => (Math.abs(x) < 1e-3 && x !== 0 ? x.toExponential(2) : x.toFixed(d));
const vec = (v: V2, d = 4): string => `(${num(v[0], d)}, ${num(v[1], d)})`;
/** A table cell that names the engine quantity it shows (the browser tests read them back). */
const cell = (q: string, k: number, text: string): string => `<td data-q="${q}" data-k="${k}">${text}</td>`;

function table(head: string[], rows: string[][]): string {
  const th = head.map((h) => `<th>${h}</th>`).join('');
  const body = rows.map((r) => `<tr>${r.map((c) => (c.startsWith('<td') ? c : `<td>${c}</td>`)).join('')}</tr>`).join('');
  return `<table class="numbers"><thead><tr>${th}</tr></thead><tbody>${body}</tbody></table>`;
}

function kv(pairs: [string, string, string?][]): string {
  return `<dl class="kv">${pairs.map(([k, v, q]) => `<dt>${k}</dt><dd${q ? ` data-q="${q}"` : ''}>${v}</dd>`).join('')}</dl>`;
}

export const STEPS: Step[] = [
  {
    title: '1 · Global similarity',
    shows: 'the registered rest cage sRV⁰ + t (dashed) and the centroid shift',
    tex: [
      String.raw`\min_{s,R,t}\ \sum_i \lVert s R v^0_i + t - v_i\rVert^2`,
      String.raw`\theta=\operatorname{atan2}\Big(\sum_i a_i\times b_i,\ \sum_i a_i\cdot b_i\Big),\qquad s=\frac{\operatorname{tr}(\Sigma D)}{\operatorname{var}(V^0)},\qquad t=\bar v - sR\,\bar v^0`,
    ],
    symbols: [
      { sym: 'v⁰ᵢ, V⁰', text: 'rest position of cage vertex i; V⁰ is all of them (the dashed grey cage)', show: 'rest' },
      { sym: 'vᵢ', text: 'deformed position of cage vertex i (the blue cage you drag)', show: 'deformed' },
      { sym: '∑ᵢ (big sigma with an index)', text: 'the sum over every vertex i' },
      { sym: 's, R, t', text: 'scale, rotation (by the angle θ) and translation of the best-fitting similarity', show: 'registered' },
      { sym: 'v̄⁰, v̄', text: 'centroids (mean positions) of the rest and deformed vertices', show: 'centroids' },
      { sym: 'aᵢ, bᵢ', text: 'v⁰ᵢ − v̄⁰ and vᵢ − v̄: the vertices relative to their centroids; × is the 2D cross product', show: 'centroids' },
      { sym: 'Σ (in s)', text: 'the 2×2 covariance matrix (1/n) ∑ᵢ bᵢ aᵢᵀ of the deformed and rest vertices (not a sum)' },
      { sym: 'D', text: 'diag(1, ±1): −1 only when the best fit would be a mirror image, so that R stays a rotation' },
      { sym: 'var(V⁰)', text: '(1/n) ∑ᵢ |aᵢ|², the spread of the rest vertices about their centroid' },
      { sym: 'tr', text: 'the trace, the sum of the diagonal of a matrix' },
    ],
    numbers: ({ pose }) =>
      kv([
        ['s', num(pose.scale), 'scale'],
        ['θ (R)', deg(pose.angle), 'angle'],
        ['R', `[[${num(Math.cos(pose.angle))}, ${num(-Math.sin(pose.angle))}], [${num(Math.sin(pose.angle))}, ${num(Math.cos(pose.angle))}]]`],
        ['t', vec(pose.translation), 'translation'],
        ['area of sRV⁰+t', num(pose.registeredArea)],
      ]) + '<p class="hint">Umeyama (1991) in closed form. Numbers: the engine’s own fit (pose2D).</p>',
  },
  {
    title: '2 · Edge rotations',
    shows: 'per edge: R n⁰ₖ (grey) and the blended direction Rₖ n⁰ₖ (orange)',
    tex: [
      String.raw`\hat R_k:\ n^0_k\mapsto n_k,\qquad R_k = R\,\operatorname{cay}\!\big(\beta\,\operatorname{cay}(R^\top \hat R_k)\big)`,
      String.raw`\operatorname{cay}(M)=(I-M)(I+M)^{-1}`,
    ],
    symbols: [
      { sym: 'k', text: 'an edge of the cage (edge k joins vertices k and k+1)' },
      { sym: 'n⁰ₖ, nₖ', text: 'outward unit normal of edge k at rest and deformed', show: 'edge-normals' },
      { sym: 'R̂ₖ', text: 'the rotation that turns edge k’s rest normal into its deformed normal (local rotation)', show: 'edge-normals' },
      { sym: 'Rₖ', text: 'the rotation step 5 uses for edge k: R, moved towards R̂ₖ by β', show: 'edge-rotations' },
      { sym: 'β', text: 'the “blend” slider: 0 = every edge turns like the whole cage (R), 1 = each edge by its own R̂ₖ' },
      { sym: 'cay, I, Rᵀ', text: 'the Cayley map (rotation ↔ skew matrix, where blending is linear), the identity, R transposed (its inverse)' },
    ],
    numbers: ({ pose, params }) =>
      `<p class="hint">β = ${params.blend.toFixed(2)}; with β = 0 every Rₖ = R. In 2D: θₖ = θ + 2 atan(β tan((θ̂ₖ − θ)/2)).</p>` +
      table(
        ['edge', 'θ̂ₖ (local)', 'θₖ (blended)'],
        pose.edgeLocal.map((a, k) => [String(k), cell('edgeLocal', k, deg(a)), cell('edgeAngle', k, deg(pose.edgeAngle[k]))]),
      ),
  },
  {
    title: '3 · Vertex rotations',
    shows: 'per vertex: the deformed vertex normal (grey) and Rᵢ n⁰ᵢ (orange)',
    tex: [
      String.raw`n_i=\frac{\sum_{e\ni i} L^0_e\,\perp(b_e-a_e)}{\big\lVert\sum_{e\ni i} L^0_e\,\perp(b_e-a_e)\big\rVert}`,
      String.raw`\hat R_i:\ n^0_i\mapsto n_i,\qquad R_i = R\,\operatorname{cay}\!\big(\beta\,\operatorname{cay}(R^\top\hat R_i)\big)`,
    ],
    symbols: [
      { sym: 'i', text: 'a cage vertex' },
      { sym: 'e ∋ i', text: 'the two edges e that meet at vertex i' },
      { sym: 'aₑ, bₑ', text: 'the first and second end of edge e (deformed)' },
      { sym: '⊥(b − a)', text: 'the edge vector turned a quarter turn clockwise: outward, as long as the edge' },
      { sym: 'L⁰ₑ', text: 'rest length of edge e (the weight of its direction)' },
      { sym: 'n⁰ᵢ, nᵢ', text: 'vertex normal at rest and deformed', show: 'vertex-normals' },
      { sym: 'R̂ᵢ, Rᵢ', text: 'local and blended rotation of vertex i (as in step 2)', show: 'vertex-rotations' },
    ],
    numbers: ({ pose }) =>
      table(
        ['vertex', 'θ̂ᵢ (local)', 'θᵢ (blended)'],
        pose.vertexLocal.map((a, i) => [String(i), cell('vertexLocal', i, deg(a)), cell('vertexAngle', i, deg(pose.vertexAngle[i]))]),
      ),
  },
  {
    title: '4 · Stretches and bulging',
    shows: 'edges coloured by ηₖ/s (red: stretched, blue: shortened), labelled with λₖ and ηₖ where they fit',
    tex: [
      String.raw`\lambda_k=\beta\,\frac{L_k}{L^0_k}+(1-\beta)\,s`,
      String.raw`\eta_k=\begin{cases}\lambda_k & \text{none}\\ \lambda_k\,e^{\sigma^2(\theta_k-\theta^0_k)/2\pi} & \text{solid angle}\\ \lambda_k\,e^{\sigma^2 S_k/S^r} & \text{swept volume}\end{cases}`,
    ],
    symbols: [
      { sym: 'Lₖ, L⁰ₖ', text: 'deformed and rest length of edge k', show: 'edge-lengths' },
      { sym: 'λₖ', text: 'stretch along edge k (tangential)', show: 'stretch-labels' },
      { sym: 'ηₖ', text: 'stretch across edge k (normal): λₖ times the bulging factor', show: 'stretch-labels' },
      { sym: 'σ', text: 'the bulging strength slider; σ = 0 means no bulging' },
      { sym: 'θₖ − θ⁰ₖ', text: 'solid angle mode: how much more the two vertex normals of edge k turn apart than at rest' },
      { sym: 'Sₖ', text: 'swept volume mode: signed area between edge k of the registered cage and the deformed edge', show: 'registered' },
      { sym: 'Sʳ', text: 'area of the registered rest cage sRV⁰ + t', show: 'registered' },
    ],
    numbers: ({ pose, params }) =>
      `<p class="hint">mode ${params.bulging}, σ = ${params.sigma.toFixed(2)}${params.sigma === 0 ? ' (no bulging: η = λ, factor 1)' : ''}; Sʳ = ${num(pose.registeredArea)}.</p>` +
      table(
        ['edge', 'Lₖ/L⁰ₖ', 'λₖ', 'bulging ηₖ/λₖ', 'ηₖ'],
        pose.lambda.map((l, k) => [
          String(k),
          num(pose.length[k] / pose.restLength[k]),
          cell('lambda', k, num(l)),
          cell('bulgeFactor', k, num(pose.bulgeFactor[k])),
          cell('eta', k, num(pose.eta[k])),
        ]),
      ),
  },
  {
    title: '5 · Tractions',
    shows: 'traction vectors mₖ tₖ at the edge midpoints (rest length: c_d)',
    tex: [
      String.raw`m_k = 2\mu\Big[\eta_k+\frac{\nu}{1-2\nu}\big(\eta_k+(d-1)\lambda_k\big)\Big]`,
      String.raw`t_k = R_k\,n^0_k,\qquad m_k^{\text{rest}}=c_d=\frac{2\mu}{1-2\nu}`,
    ],
    symbols: [
      { sym: 'mₖ', text: 'traction magnitude on edge k: the force per length the stretched material exerts there', show: 'tractions' },
      { sym: 'tₖ', text: 'its direction: the rest normal rotated by Rₖ', show: 'tractions' },
      { sym: 'μ, ν', text: 'shear modulus (1 here; it cancels) and Poisson ratio (the ν slider)' },
      { sym: 'd', text: 'dimension, 2 here' },
      { sym: 'c_d', text: 'the magnitude at rest, drawn as the reference arrow length' },
    ],
    numbers: ({ pose, params }) =>
      `<p class="hint">μ = 1, ν = ${params.nu.toFixed(2)}, d = 2: c_d = ${num(2 / (1 - 2 * params.nu))}.</p>` +
      table(
        ['edge', 'mₖ', 'tₖ'],
        pose.magnitude.map((m, k) => [String(k), cell('magnitude', k, num(m)), vec(pose.direction[k], 3)]),
      ),
  },
  {
    title: '6 · Equilibrium',
    shows: 'balanced tractions m′ₖ tₖ (teal) and the net force before the projection (red arrow at the centroid)',
    tex: [
      String.raw`m' = m - B^{-1}A^\top\big(AB^{-1}A^\top\big)^{-1}A\,m`,
      String.raw`A=\big[A^0_k t_k\big]_{d\times F},\quad B=\operatorname{diag}(A^0),\qquad \sum_k A^0_k m'_k t_k = 0`,
    ],
    symbols: [
      { sym: 'm, m′', text: 'all traction magnitudes before and after balancing (one per edge)', show: 'balanced' },
      { sym: 'A⁰ₖ', text: 'rest length of edge k (the “area” of a 2D face)' },
      { sym: 'A', text: 'the d × F matrix whose column k is A⁰ₖ tₖ: A m is the net force', show: 'net-force' },
      { sym: 'B', text: 'the diagonal matrix of the A⁰ₖ' },
      { sym: 'F', text: 'the number of edges' },
    ],
    numbers: ({ pose }) =>
      kv([
        ['net force before', vec(pose.netForce, 5), 'netForce'],
        ['net force after (∑ A⁰ₖ m′ₖ tₖ)', vec(pose.netForceAfter, 5)],
      ]) +
      table(
        ['edge', 'mₖ', 'm′ₖ', 'm′ₖ − mₖ'],
        pose.magnitude.map((m, k) => [String(k), num(m), cell('balanced', k, num(pose.balanced[k])), num(pose.balanced[k] - m)]),
      ),
  },
  {
    title: '7 · Solve per point',
    shows: 'the probe point; every content point is solved the same way',
    tex: [
      String.raw`\tilde x = M(x)^{-1}\Big[\sum_i R_i T_i(x) R_i^\top \tilde v_i + \sum_k m'_k R_k K_k(x)\,n^0_k\Big]`,
      String.raw`M(x)=\sum_i R_i T_i(x) R_i^\top,\qquad T_i = c_1(q_i I + W_i) + c_2 Q_i`,
    ],
    symbols: [
      { sym: 'x, x̃', text: 'a point of the content at rest, and where it goes', show: 'probe' },
      { sym: 'ṽᵢ', text: 'deformed position of cage vertex i', show: 'deformed' },
      { sym: 'Tᵢ(x)', text: 'the Somigliana coordinate of vertex i at x: a 2×2 matrix (drawn as a frame and ellipse by “field”)', show: 'vertex-field' },
      { sym: 'qᵢ', text: 'the scalar part of Tᵢ (a Green-like weight; the heat map of “field”)', show: 'vertex-field' },
      { sym: 'Wᵢ', text: 'the rotating (antisymmetric) part of Tᵢ', show: 'vertex-field' },
      { sym: 'Qᵢ', text: 'the symmetric stretching part of Tᵢ', show: 'vertex-field' },
      { sym: 'Kₖ(x)', text: 'the coordinate of edge k: how the traction on edge k moves x (arrows of “field” for an edge)', show: 'edge-field' },
      { sym: 'M(x)', text: 'the sum of the rotated vertex matrices; M = I when β = 0' },
      { sym: 'c₁, c₂', text: 'constants of ν (below)' },
    ],
    numbers: ({ params, probe }) => {
      const [c1, c2] = tractionFactors(params.nu);
      const rows: [string, string][] = [
        ['c₁ = (1−2ν)/(4π(1−ν))', num(c1, 5)],
        ['c₂ = 2/(4π(1−ν))', num(c2, 5)],
      ];
      if (probe) rows.push(['probe x', vec(probe.x)], ['x̃ (the library’s deformation)', vec(probe.library, 5)]);
      return kv(rows) + '<p class="hint">With β = 0, M = I and x̃ = R[∑ Tᵢ Rᵀ ṽᵢ + ∑ m′ₖ Kₖ n⁰ₖ]. The Rᵢ, Rₖ and m′ₖ are those of steps 2, 3 and 6.</p>';
    },
  },
];

const rendered = new Map<number, string>();

/** The step's formula as KaTeX HTML, one display block per equation (cached). */
export function formulaHtml(step: number): string {
  let html = rendered.get(step);
  if (html === undefined) {
    html = STEPS[step].tex.map((t) => katex.renderToString(t, { displayMode: true, throwOnError: false })).join('');
    rendered.set(step, html);
  }
  return html;
}

const escape = (s: string): string => s.replace(/&/g, '&amp;').replace(/</g, '&lt;');

/** The step's glossary: every symbol it introduces; entries with a highlight are focusable. */
export function glossaryHtml(step: number): string {
  const items = STEPS[step].symbols
    .map(
      (g) =>
        `<li${g.show ? ` tabindex="0" data-show="${g.show}"` : ''}><span class="sym">${escape(g.sym)}</span> ${escape(g.text)}</li>`,
    )
    .join('');
  return `<p class="hint">Symbols (hover or focus an underlined one to see it on the Somigliana panel):</p><ul class="glossary">${items}</ul>`;
}
