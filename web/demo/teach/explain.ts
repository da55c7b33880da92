// The explanation panel: the seven steps of the Somigliana deformation
// (docs/math.md#deformation-pipeline), each with its formula (KaTeX) and the current numbers of
// the cage on screen.

import katex from 'katex';
import type { PipelineParams, Pose, V2 } from './pipeline2.ts';
import { tractionFactors } from './pipeline2.ts';

export interface StepContext {
  pose: Pose;
  params: PipelineParams;
  /** Step 7: the probe point, the library's x̃ and the TypeScript recomputation from the stored row. */
  probe: { x: V2; library: V2; recomputed: V2 } | null;
}

export interface Step {
  title: string;
  /** What the canvas highlights. */
  shows: string;
  tex: string;
  numbers: (c: StepContext) => string;
}

const deg = (a: number): string => `${((a * 180) / Math.PI).toFixed(2)}°`;
const num = (x: number, d = 4): string => (Math.abs(x) < 1e-3 && x !== 0 ? x.toExponential(2) : x.toFixed(d));
const vec = (v: V2, d = 4): string => `(${num(v[0], d)}, ${num(v[1], d)})`;

function table(head: string[], rows: (string | number)[][]): string {
  const th = head.map((h) => `<th>${h}</th>`).join('');
  const body = rows.map((r) => `<tr>${r.map((c) => `<td>${c}</td>`).join('')}</tr>`).join('');
  return `<table class="numbers"><thead><tr>${th}</tr></thead><tbody>${body}</tbody></table>`;
}

function kv(pairs: [string, string][]): string {
  return `<dl class="kv">${pairs.map(([k, v]) => `<dt>${k}</dt><dd>${v}</dd>`).join('')}</dl>`;
}

export const STEPS: Step[] = [
  {
    title: '1 · Global similarity',
    shows: 'the registered rest cage sRV⁰ + t (dashed) and the centroid shift',
    tex: String.raw`\min_{s,R,t}\sum_i \lVert s R v^0_i + t - v_i\rVert^2,\quad \theta=\operatorname{atan2}\Big(\sum_i a_i\times b_i,\ \sum_i a_i\cdot b_i\Big),\quad s=\frac{\operatorname{tr}(\Sigma D)}{\operatorname{var}(V^0)},\quad t=\bar v - sR\,\bar v^0`,
    numbers: ({ pose }) =>
      kv([
        ['s', num(pose.scale)],
        ['θ (R)', deg(pose.angle)],
        ['R', `[[${num(Math.cos(pose.angle))}, ${num(-Math.sin(pose.angle))}], [${num(Math.sin(pose.angle))}, ${num(Math.cos(pose.angle))}]]`],
        ['t', vec(pose.translation)],
        ['area of sRV⁰+t', num(pose.registeredArea)],
      ]) + '<p class="hint">a_i, b_i: rest and deformed vertices minus their centroids. Umeyama (1991) in closed form.</p>',
  },
  {
    title: '2 · Edge rotations',
    shows: 'per edge: R n⁰ₖ (grey) and the blended direction Rₖ n⁰ₖ (orange)',
    tex: String.raw`\hat R_k:\ n^0_k\mapsto n_k,\qquad R_k = R\,\operatorname{cay}\!\big(\beta\,\operatorname{cay}(R^\top \hat R_k)\big),\qquad \operatorname{cay}(M)=(I-M)(I+M)^{-1}`,
    numbers: ({ pose, params }) =>
      `<p class="hint">β = ${params.blend.toFixed(2)}; with β = 0 every Rₖ = R. In 2D: θₖ = θ + 2 atan(β tan((θ̂ₖ − θ)/2)).</p>` +
      table(
        ['edge', 'θ̂ₖ (local)', 'θₖ (blended)'],
        pose.edgeLocal.map((a, k) => [k, deg(a), deg(pose.edgeAngle[k])]),
      ),
  },
  {
    title: '3 · Vertex rotations',
    shows: 'per vertex: the deformed vertex normal (grey) and Rᵢ n⁰ᵢ (orange)',
    tex: String.raw`n_i=\frac{\sum_{e\ni i} L^0_e\,\perp(b_e-a_e)}{\big\lVert\sum_{e\ni i} L^0_e\,\perp(b_e-a_e)\big\rVert},\qquad \hat R_i:\ n^0_i\mapsto n_i,\qquad R_i = R\,\operatorname{cay}\!\big(\beta\,\operatorname{cay}(R^\top\hat R_i)\big)`,
    numbers: ({ pose }) =>
      table(
        ['vertex', 'θ̂ᵢ (local)', 'θᵢ (blended)'],
        pose.vertexLocal.map((a, i) => [i, deg(a), deg(pose.vertexAngle[i])]),
      ),
  },
  {
    title: '4 · Stretches and bulging',
    shows: 'edges coloured by ηₖ/s (red: stretched, blue: shortened), labelled with λₖ and ηₖ',
    tex: String.raw`\lambda_k=\beta\frac{L_k}{L^0_k}+(1-\beta)s,\qquad \eta_k=\begin{cases}\lambda_k & \text{none}\\ \lambda_k\,e^{\sigma^2(\theta_k-\theta^0_k)/2\pi} & \text{solid angle}\\ \lambda_k\,e^{\sigma^2 S_k/S^r} & \text{swept volume}\end{cases}`,
    numbers: ({ pose, params }) =>
      `<p class="hint">mode ${params.bulging}, σ = ${params.sigma.toFixed(2)}${params.sigma === 0 ? ' (no bulging: η = λ)' : ''}; S^r = s²S⁰ = ${num(pose.registeredArea)}.</p>` +
      table(
        ['edge', 'Lₖ/L⁰ₖ', 'λₖ', params.bulging === 'solid-angle' ? 'θₖ − θ⁰ₖ' : 'Sₖ', 'ηₖ'],
        pose.lambda.map((l, k) => [k, num(pose.length[k] / pose.restLength[k]), num(l), num(pose.bulge[k]), num(pose.eta[k])]),
      ),
  },
  {
    title: '5 · Tractions',
    shows: 'traction vectors mₖ tₖ at the edge midpoints (rest length: c_d)',
    tex: String.raw`m_k = 2\mu\Big[\eta_k+\frac{\nu}{1-2\nu}\big(\eta_k+(d-1)\lambda_k\big)\Big],\qquad t_k = R_k\,n^0_k,\qquad m_k^{\text{rest}}=c_d=\frac{2\mu}{1-2\nu}`,
    numbers: ({ pose, params }) =>
      `<p class="hint">μ = 1, ν = ${params.nu.toFixed(2)}, d = 2: c_d = ${num(2 / (1 - 2 * params.nu))}.</p>` +
      table(
        ['edge', 'mₖ', 'tₖ'],
        pose.magnitude.map((m, k) => [k, num(m), vec(pose.direction[k], 3)]),
      ),
  },
  {
    title: '6 · Equilibrium',
    shows: 'balanced tractions m′ₖ tₖ (teal) and the net force before the projection (red arrow at the centroid)',
    tex: String.raw`m' = m - B^{-1}A^\top\big(AB^{-1}A^\top\big)^{-1}A\,m,\qquad A=\big[A^0_k t_k\big]_{d\times F},\quad B=\operatorname{diag}(A^0),\qquad \sum_k A^0_k m'_k t_k = 0`,
    numbers: ({ pose }) =>
      kv([
        ['net force before', vec(pose.netForce, 5)],
        ['net force after', vec(pose.netForceAfter, 5)],
      ]) +
      table(
        ['edge', 'mₖ', "m′ₖ", "m′ₖ − mₖ"],
        pose.magnitude.map((m, k) => [k, num(m), num(pose.balanced[k]), num(pose.balanced[k] - m)]),
      ),
  },
  {
    title: '7 · Solve per point',
    shows: 'the probe point; every content point is solved the same way',
    tex: String.raw`\tilde x = M(x)^{-1}\Big[\sum_i R_i T_i(x) R_i^\top \tilde v_i + \sum_k m'_k R_k K_k(x)\,n^0_k\Big],\quad M(x)=\sum_i R_i T_i(x) R_i^\top,\quad T_i = c_1(q_i I + W_i) + c_2 Q_i`,
    numbers: ({ params, probe }) => {
      const [c1, c2] = tractionFactors(params.nu);
      const rows: [string, string][] = [
        ['c₁ = (1−2ν)/(4π(1−ν))', num(c1, 5)],
        ['c₂ = 2/(4π(1−ν))', num(c2, 5)],
      ];
      if (probe) {
        const err = Math.hypot(probe.library[0] - probe.recomputed[0], probe.library[1] - probe.recomputed[1]);
        rows.push(
          ['probe x', vec(probe.x)],
          ['x̃ (library)', vec(probe.library, 5)],
          ['x̃ (this page, from the stored row)', vec(probe.recomputed, 5)],
          ['|difference|', err.toExponential(2)],
        );
      }
      return kv(rows) + '<p class="hint">With β = 0, M = I and x̃ = R[Σ Tᵢ Rᵀ ṽᵢ + Σ m′ₖ Kₖ n⁰ₖ].</p>';
    },
  },
];

const rendered = new Map<number, string>();

/** The step's formula as KaTeX HTML (cached). */
export function formulaHtml(step: number): string {
  let html = rendered.get(step);
  if (html === undefined) {
    html = katex.renderToString(STEPS[step].tex, { displayMode: true, throwOnError: false });
    rendered.set(step, html);
  }
  return html;
}
