//! Closed-form 3D Somigliana coordinates of triangle cages, in the ν-free layout of
//! docs/math.md#nu-free-storage.
//!
//! # Conventions
//!
//! `x` is the interior point, `y` a point of the cage, **`r = y − x`**, `n` the outward
//! unit normal `normalize((b − a) × (c − a))` of face `(a, b, c)` (faces counter-clockwise
//! seen from outside), `φ_i` the piecewise-linear hat function of vertex `i`.
//!
//! Output layout, per point (the caller's slices are overwritten):
//! - per vertex `i`, [`VERTEX_STRIDE`] = 9 numbers `[Qxx, Qyy, Qzz, Qxy, Qxz, Qyz, wx, wy, wz]`
//!   with `Q_i = ∫ φ_i (n·r) r rᵀ / r⁵ dσ` and `w_i = ∫ φ_i (r × n) / r³ dσ`;
//! - per face `k`, [`FACE_STRIDE`] = 4 numbers `[a_k, gx, gy, gz]` with
//!   `a_k = ∫_k 1/r dσ` and `g_k = ∫_k r (r·n_k) / r³ dσ`.
//!
//! The Kelvin coordinates follow for any Poisson ratio ν without recomputation:
//! `T_i = c₁ (q_i I + W_i) + c₂ Q_i` ([`recombine`]; `q_i = tr Q_i`, `W_i v = w_i × v`) and
//! `K_k n_k = [(3 − 4ν) a_k n_k + g_k] / (16π(1 − ν))` ([`face_kn`]).
//!
//! # Derivation (docs/math.md#closed-form-in-3d, "in-plane moments" route; docs/math.md#edge-integrals)
//!
//! For one triangle write `r = h n + ρ`, `h = n·(y − x)` (constant on the face, > 0 when
//! `x` lies behind it) and `ρ` the in-plane offset from the foot `p` of `x`. A hat function
//! is affine, `φ_j = β_j + g_j·ρ` (`β_j = φ_j(p)`, `g_j = ∇φ_j`), so every output is a
//! combination of the moments `∫ ρ^α / r^(2m+1)` (|α| ≤ 3, m ≤ 2), and only these enter,
//! pre-multiplied by the power of `h` they carry in the integrands:
//!
//! - `Ω = h ∫ r⁻³` (signed solid angle, Van Oosterom–Strackee, the one `atan2`),
//! - `∫ r⁻¹ = Σ_e s_e E10_e − h Ω`, from `div(ρ/r) = 1/r + h²/r³`,
//! - `∫ ρ/r³ = −Σ_e m_e E10_e`, from `∇(1/r) = −ρ/r³`,
//! - `∫ ρρᵀ/r³ = I ∫r⁻¹ − Σ_e m_e (s_e m_e E10 + t_e E11)ᵀ`,
//! - `h³ ∫ r⁻⁵ = (h Σ_e s_e E30_e + Ω)/3`, from `div(ρ/r³) = −1/r³ + 3h²/r⁵`,
//! - `h² ∫ ρ/r⁵ = −h²/3 Σ_e m_e E30_e`,
//! - `h ∫ ρρᵀ/r⁵ = [Ω I − h Σ_e m_e (s_e m_e E30 + t_e E31)ᵀ]/3`,
//! - `h ∫ (g·ρ) ρρᵀ/r⁵ = h/3 [g G1ᵀ + G1 gᵀ − Σ_e (g·m_e) ∫_e ρρᵀ/r³ dl]`, `G1 = ∫ ρ/r³`,
//!
//! each one the in-plane divergence theorem `∫_t div f = Σ_e ∫_e f·m_e dl` applied to the
//! identity named (`m_e`, `t_e`: outward normal and direction of edge `e` in the plane,
//! `s_e = (P_e − x)·m_e`). On edge `e` with `l` the coordinate along `t_e` from the foot of
//! `x` on its line, `D² = s_e² + h²` and `r² = l² + D²`, the edge integrals
//! `E_pk = ∫ l^k r^(−p) dl` are elementary. They are evaluated without cancellation:
//! with endpoints `l_P < l_Q = l_P + L`, `z = L (l_P + l_Q) / (l_Q r_P + l_P r_Q)` when the
//! foot lies beyond an end of the edge and `z = (l_Q r_P − l_P r_Q)/D²` when it lies
//! between them; then `E30 = z/(r_P r_Q)`, `E11 = L (l_P + l_Q)/(r_P + r_Q)`,
//! `E31 = E11/(r_P r_Q)`, `E32 = E10 − D² E30` and `E10 = log1p(…)` in the branch's
//! cancellation-free form (the one logarithm per edge). No term divides by `h` or by `D`
//! except through these bounded combinations, so points near the face planes, on the
//! lines carrying edges (`D = 0`, off the segment) and near edges and vertices are stable.
//! The moments are assembled in the face's frame `(e₁, e₂, n)` and rotated to the world
//! frame once per corner.
//!
//! # References
//! - J. Chen, F. de Goes, M. Desbrun, *Somigliana Coordinates: an elasticity-derived
//!   approach for cage deformation*, SIGGRAPH 2023 Conference Proceedings.
//! - J.-M. Thiery, É. Michel, J. Chen, *Biharmonic Coordinates and their Derivatives for
//!   Triangular 3D Cages*, SIGGRAPH 2024 (Sec. 4.3: closed-form 3D Somigliana coordinates).
//! - A. van Oosterom, J. Strackee, *The solid angle of a plane triangle*, IEEE Trans.
//!   Biomed. Eng. 30(2), 1983.

use crate::kernels::kelvin::traction_factors;
use crate::coords::lane2::{Lane, F2};
use glam::{DMat3, DVec3};
use std::f64::consts::PI;

/// Numbers stored per (point, cage vertex): `[Qxx, Qyy, Qzz, Qxy, Qxz, Qyz, wx, wy, wz]`.
pub const VERTEX_STRIDE: usize = 9;
/// Numbers stored per (point, cage face): `[a_k, gx, gy, gz]`.
pub const FACE_STRIDE: usize = 4;

/// Point-independent geometry of one triangle: its frame `(e1, e2, n)`, its edges in that
/// frame and the gradients of its hat functions.
#[derive(Clone, Copy, Debug)]
pub struct FaceGeometry {
    p: [DVec3; 3],
    e1: DVec3,
    e2: DVec3,
    n: DVec3,
    inv_two_area: f64,
    two_area: f64,
    /// Edge `e` runs from corner `e+1` to corner `e+2` (opposite corner `e`):
    /// unit direction `(tx, ty)` in the frame, and length.
    t: [[f64; 2]; 3],
    len: [f64; 3],
}

impl FaceGeometry {
    /// Geometry of the triangle `(a, b, c)` (counter-clockwise seen from outside).
    pub fn new(a: DVec3, b: DVec3, c: DVec3) -> Self {
        let p = [a, b, c];
        let nn = (b - a).cross(c - a);
        let two_area = nn.length();
        let n = nn / two_area;
        // Edge 2 runs from a to b: it gives e1, and (1, 0) in the frame.
        let ab = b - a;
        let len2 = ab.length();
        let e1 = ab / len2;
        let e2 = n.cross(e1);
        let mut t = [[1.0, 0.0]; 3];
        let mut len = [0.0, 0.0, len2];
        for e in 0..2 {
            let d = p[(e + 2) % 3] - p[(e + 1) % 3];
            let l = d.length();
            len[e] = l;
            t[e] = [d.dot(e1) / l, d.dot(e2) / l];
        }
        FaceGeometry { p, e1, e2, n, inv_two_area: 1.0 / two_area, two_area, t, len }
    }

    /// Unit outward normal.
    pub fn normal(&self) -> DVec3 {
        self.n
    }
}

/// Contribution of one triangle to the coordinates of one point (`T = f64`) or of two points
/// at once (`T = F2`, one per lane).
#[derive(Clone, Copy, Debug, Default)]
pub struct FaceContribution<T = f64> {
    /// Per corner: `[Qxx, Qyy, Qzz, Qxy, Qxz, Qyz, wx, wy, wz]` of `∫_t φ_corner …`.
    pub corner: [[T; 9]; 3],
    /// `a = ∫_t 1/r`.
    pub a: T,
    /// `g = ∫_t r (r·n)/r³`, `[x, y, z]`.
    pub g: [T; 3],
}

/// Symmetric 2×2 matrix stored as `[s11, s12, s22]`.
type Sym2<T = f64> = [T; 3];

#[inline(always)]
fn axpy3<T: Lane>(acc: &mut Sym2<T>, a: T, m: &Sym2) {
    acc[0] += a * m[0];
    acc[1] += a * m[1];
    acc[2] += a * m[2];
}

/// `acc += a m` for a constant `a` and a point-dependent `m`.
#[inline(always)]
fn axpy3c<T: Lane>(acc: &mut Sym2<T>, a: f64, m: &Sym2<T>) {
    acc[0] += m[0] * a;
    acc[1] += m[1] * a;
    acc[2] += m[2] * a;
}

/// `E10 = ∫ dl / r` and `z` with `E30 = z / (r_P r_Q)`, for the edge `[l_p, l_q]`,
/// `l_q = l_p + len`, squared line distance `d2`, endpoint distances `rp, rq`, and
/// `e11 = r_Q − r_P`. Every branch is free of cancellation.
#[inline(always)]
fn edge_log(lp: f64, lq: f64, len: f64, d2: f64, rp: f64, rq: f64, e11: f64) -> (f64, f64) {
    if lp >= 0.0 {
        // Foot beyond P (before the edge): r + l has no cancellation.
        let z = len * (lp + lq) / (lq * rp + lp * rq);
        ((((len + e11) / (rp + lp)).ln_1p()), z)
    } else if lq <= 0.0 {
        // Foot beyond Q: r − l has no cancellation.
        let z = len * (lp + lq) / (lq * rp + lp * rq);
        ((((len - e11) / (rq - lq)).ln_1p()), z)
    } else {
        // Foot between the ends: E10 = log((r_Q + l_Q)(r_P − l_P)/D²), written as log1p of
        // a sum of non-negative terms.
        let cross = lq * rp - lp * rq; // both terms ≥ 0
        let rprq_minus_d2 = (lp * lp * lq * lq + d2 * (lp * lp + lq * lq)) / (rp * rq + d2);
        let num = rprq_minus_d2 - lp * lq + cross;
        ((num / d2).ln_1p(), cross / d2)
    }
}

/// Integrals of one triangle for one point `x` (see the module documentation). `x` must
/// not lie on the closed triangle.
#[inline]
pub fn face_contribution(f: &FaceGeometry, x: DVec3) -> FaceContribution {
    face_contribution_by(f, [x.x, x.y, x.z], &mut NoEdgeCache)
}

/// Where a face finds `(E10, z)` of its edges, which are the same for the two faces of an
/// edge whatever its direction (`E10 = ∫ dl/r`, `E30 = z/(r_P r_Q) = ∫ dl/r³`).
trait EdgeCache<T> {
    fn get(&mut self, e: usize) -> Option<(T, T)>;
    fn put(&mut self, e: usize, v: (T, T));
}

struct NoEdgeCache;

impl<T> EdgeCache<T> for NoEdgeCache {
    #[inline(always)]
    fn get(&mut self, _: usize) -> Option<(T, T)> {
        None
    }
    #[inline(always)]
    fn put(&mut self, _: usize, _: (T, T)) {}
}

/// The edges of one face in a point's memo of [`Prepared`]: the first face of an edge (in
/// face order) computes its integrals, the later one reads them.
struct FaceEdges<'a, T> {
    edges: &'a [FaceEdge; 3],
    memo: &'a mut [(T, T)],
}

impl<T: Copy> EdgeCache<T> for FaceEdges<'_, T> {
    #[inline(always)]
    fn get(&mut self, e: usize) -> Option<(T, T)> {
        let FaceEdge { id, first } = self.edges[e];
        (!first).then(|| self.memo[id as usize])
    }
    #[inline(always)]
    fn put(&mut self, e: usize, v: (T, T)) {
        self.memo[self.edges[e].id as usize] = v;
    }
}

/// A face's edge: the undirected cage edge, and whether this face comes first among its faces.
#[derive(Debug, Clone, Copy)]
struct FaceEdge {
    id: u32,
    first: bool,
}

#[inline(always)]
fn dot<T: Lane>(a: &[T; 3], b: DVec3) -> T {
    a[0] * b.x + a[1] * b.y + a[2] * b.z
}

#[inline(always)]
fn dot_t<T: Lane>(a: &[T; 3], b: &[T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `u a + v b + w c` for constant vectors and point-dependent weights, component `i`.
#[inline(always)]
fn comb<T: Lane>(a: DVec3, u: T, b: DVec3, v: T, c: DVec3, w: T) -> [T; 3] {
    [u * a.x + v * b.x + w * c.x, u * a.y + v * b.y + w * c.y, u * a.z + v * b.z + w * c.z]
}

/// [`face_contribution`] with the edge integrals looked up in (and added to) `cache`, for
/// one point (`T = f64`) or two (`T = F2`; the same operations in the same order per lane).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // corner and edge indices are the mathematics' own
fn face_contribution_by<T: Lane>(f: &FaceGeometry, x: [T; 3], cache: &mut impl EdgeCache<T>) -> FaceContribution<T> {
    let rel = |p: DVec3| [T::splat(p.x) - x[0], T::splat(p.y) - x[1], T::splat(p.z) - x[2]];
    let r = [rel(f.p[0]), rel(f.p[1]), rel(f.p[2])];
    let rl = [dot_t(&r[0], &r[0]).sqrt(), dot_t(&r[1], &r[1]).sqrt(), dot_t(&r[2], &r[2]).sqrt()];
    let h = dot(&r[0], f.n);
    // In-plane coordinates of the corners relative to the foot of x.
    let q = [
        [dot(&r[0], f.e1), dot(&r[0], f.e2)],
        [dot(&r[1], f.e1), dot(&r[1], f.e2)],
        [dot(&r[2], f.e1), dot(&r[2], f.e2)],
    ];
    // Signed solid angle, Van Oosterom–Strackee; det[r0 r1 r2] = 2A h.
    let den = rl[0] * rl[1] * rl[2]
        + dot_t(&r[0], &r[1]) * rl[2]
        + dot_t(&r[1], &r[2]) * rl[0]
        + dot_t(&r[2], &r[0]) * rl[1];
    let omega = (h * f.two_area).atan2(den) * 2.0;

    let zero = T::splat(0.0);
    let mut se10 = zero; // Σ s E10
    let mut ve10 = [zero; 2]; // Σ m E10
    let mut g2acc: Sym2<T> = [zero; 3]; // Σ s E10 mm + E11 sym(m tᵀ)
    let mut se30 = zero; // Σ s E30
    let mut ve30 = [zero; 2]; // Σ m E30
    let mut r2acc: Sym2<T> = [zero; 3]; // Σ s E30 mm + E31 sym(m tᵀ)
    let mut r3x: Sym2<T> = [zero; 3]; // Σ m_x ∫_e ρρᵀ/r³
    let mut r3y: Sym2<T> = [zero; 3]; // Σ m_y ∫_e ρρᵀ/r³
    let mut s_edge = [zero; 3];
    for e in 0..3 {
        let ip = (e + 1) % 3;
        let iq = (e + 2) % 3;
        let [tx, ty] = f.t[e];
        let len = f.len[e];
        let (mx, my) = (ty, -tx);
        let s = q[ip][0] * mx + q[ip][1] * my;
        s_edge[e] = s;
        let lp = q[ip][0] * tx + q[ip][1] * ty;
        let lq = lp + len;
        let (rp, rq) = (rl[ip], rl[iq]);
        let d2 = s * s + h * h;
        let e11 = (lp + lq) * len / (rp + rq);
        let (e10, z) = match cache.get(e) {
            Some(v) => v,
            None => {
                let v = T::map7([lp, lq, T::splat(len), d2, rp, rq, e11], |[lp, lq, len, d2, rp, rq, e11]| edge_log(lp, lq, len, d2, rp, rq, e11));
                cache.put(e, v);
                v
            }
        };
        let inv_rr = T::splat(1.0) / (rp * rq);
        let e30 = z * inv_rr;
        let e31 = e11 * inv_rr;
        let e32 = e10 - d2 * e30;
        let mm: Sym2 = [ty * ty, -tx * ty, tx * tx];
        let mt: Sym2 = [tx * ty, 0.5 * (ty * ty - tx * tx), -tx * ty];
        let tt: Sym2 = [tx * tx, tx * ty, ty * ty];

        se10 += s * e10;
        ve10[0] += e10 * mx;
        ve10[1] += e10 * my;
        axpy3(&mut g2acc, s * e10, &mm);
        axpy3(&mut g2acc, e11, &mt);

        se30 += s * e30;
        ve30[0] += e30 * mx;
        ve30[1] += e30 * my;
        axpy3(&mut r2acc, s * e30, &mm);
        axpy3(&mut r2acc, e31, &mt);

        // ∫_e ρρᵀ/r³ dl = s² E30 mm + 2 s E31 sym(m tᵀ) + E32 ttᵀ
        let mut me: Sym2<T> = [zero; 3];
        axpy3(&mut me, s * s * e30, &mm);
        axpy3(&mut me, s * 2.0 * e31, &mt);
        axpy3(&mut me, e32, &tt);
        axpy3c(&mut r3x, mx, &me);
        axpy3c(&mut r3y, my, &me);
    }

    // Moments (in the face frame).
    let m1 = se10 - h * omega; // ∫ 1/r
    let g1 = [-ve10[0], -ve10[1]]; // ∫ ρ/r³
    let g2: Sym2<T> = [m1 - g2acc[0], -g2acc[1], m1 - g2acc[2]]; // ∫ ρρᵀ/r³
    let third = 1.0 / 3.0;
    let p0 = (h * se30 + omega) * third; // h³ ∫ 1/r⁵
    let c1 = -h * h * third;
    let r1 = [c1 * ve30[0], c1 * ve30[1]]; // h² ∫ ρ/r⁵
    let r2: Sym2<T> = [
        (omega - h * r2acc[0]) * third,
        (-h * r2acc[1]) * third,
        (omega - h * r2acc[2]) * third,
    ]; // h ∫ ρρᵀ/r⁵
    let h3 = h * third;
    // h ∫ ρ_x ρρᵀ/r⁵ and h ∫ ρ_y ρρᵀ/r⁵
    let t3x: Sym2<T> = [h3 * (g1[0] * 2.0 - r3x[0]), h3 * (g1[1] - r3x[1]), h3 * (-r3x[2])];
    let t3y: Sym2<T> = [h3 * (-r3y[0]), h3 * (g1[0] - r3y[1]), h3 * (g1[1] * 2.0 - r3y[2])];

    let (e1, e2, n) = (f.e1, f.e2, f.n);
    let gw = comb(n, omega, e1, g1[0], e2, g1[1]);
    let mut out = FaceContribution { a: m1, g: [gw[0] * h, gw[1] * h, gw[2] * h], corner: [[zero; 9]; 3] };
    for j in 0..3 {
        // Hat function of corner j: φ_j = β + g·ρ, from the opposite edge j.
        let k = f.len[j] * f.inv_two_area;
        let beta = s_edge[j] * k;
        let [tx, ty] = f.t[j];
        let (gx, gy) = (-ty * k, tx * k);
        let qnn = beta * p0 + h * (r1[0] * gx + r1[1] * gy);
        let v = [
            beta * r1[0] + h * (r2[0] * gx + r2[1] * gy),
            beta * r1[1] + h * (r2[1] * gx + r2[2] * gy),
        ];
        let s = [
            beta * r2[0] + t3x[0] * gx + t3y[0] * gy,
            beta * r2[1] + t3x[1] * gx + t3y[1] * gy,
            beta * r2[2] + t3x[2] * gx + t3y[2] * gy,
        ];
        let u = [
            beta * g1[0] + g2[0] * gx + g2[1] * gy,
            beta * g1[1] + g2[1] * gx + g2[2] * gy,
        ];
        // World Q = F Ql Fᵀ with F = [e1 e2 n], Ql = [[s11 s12 v1], [s12 s22 v2], [v1 v2 qnn]].
        let c0 = comb(e1, s[0], e2, s[1], n, v[0]); // F Ql e_1
        let c1v = comb(e1, s[1], e2, s[2], n, v[1]); // F Ql e_2
        let c2 = comb(e1, v[0], e2, v[1], n, qnn); // F Ql e_3
        // Q = c0 e1ᵀ + c1 e2ᵀ + c2 nᵀ
        let qxx = c0[0] * e1.x + c1v[0] * e2.x + c2[0] * n.x;
        let qyy = c0[1] * e1.y + c1v[1] * e2.y + c2[1] * n.y;
        let qzz = c0[2] * e1.z + c1v[2] * e2.z + c2[2] * n.z;
        let qxy = c0[0] * e1.y + c1v[0] * e2.y + c2[0] * n.y;
        let qxz = c0[0] * e1.z + c1v[0] * e2.z + c2[0] * n.z;
        let qyz = c0[1] * e1.z + c1v[1] * e2.z + c2[1] * n.z;
        // w = (u × n) lifted: (u_y e1 − u_x e2)
        let w = [u[1] * e1.x - u[0] * e2.x, u[1] * e1.y - u[0] * e2.y, u[1] * e1.z - u[0] * e2.z];
        out.corner[j] = [qxx, qyy, qzz, qxy, qxz, qyz, w[0], w[1], w[2]];
    }
    out
}

/// Writes the ν-free Somigliana coordinates of point `x` for the closed triangle cage
/// (`verts`, `faces` oriented counter-clockwise seen from outside, outward normal
/// `normalize((b − a) × (c − a))`).
///
/// `vert_out.len() == 9 * verts.len()`: per vertex `i`,
/// `[Qxx, Qyy, Qzz, Qxy, Qxz, Qyz, wx, wy, wz]` with `Q_i = ∫ φ_i (n·r) r rᵀ / r⁵ dσ` and
/// `w_i = ∫ φ_i (r × n) / r³ dσ`, `r = y − x`.
/// `face_out.len() == 4 * faces.len()`: per face `k`, `[a_k, gx, gy, gz]` with
/// `a_k = ∫_k 1/r dσ` and `g_k = ∫_k r (r·n_k) / r³ dσ`.
/// Both slices are overwritten. Closed form; cost per face: one `atan2`, one `ln_1p` per
/// cage edge (its two faces share it: see [`Prepared`]),
/// seven square roots and a few hundred flops. `x` must lie strictly inside the cage for
/// the partition of unity and the reproduction to hold (the integrals themselves are
/// defined and finite everywhere off the cage).
///
/// # Panics
/// If the output slices have the wrong lengths.
///
/// ```
/// use glam::{DMat3, DVec3};
/// use somigliana_core::coords::somigliana3::{face_kn, recombine, somigliana3_point};
/// use somigliana_core::kernels::kelvin::rest_traction;
/// let verts = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
/// let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
/// let x = DVec3::new(0.2, 0.3, 0.1);
/// let (mut v, mut f) = (vec![0.0; 9 * 4], vec![0.0; 4 * 4]);
/// somigliana3_point(&verts, &faces, x, &mut v, &mut f);
/// let nu = 0.3;
/// let mut sum = DMat3::ZERO;
/// let mut y = DVec3::ZERO;
/// for i in 0..4 {
///     let t = recombine(&v[9 * i..9 * i + 9], nu);
///     sum += t;
///     y += t * verts[i];
/// }
/// for (k, fc) in faces.iter().enumerate() {
///     let (a, b, c) = (verts[fc[0]], verts[fc[1]], verts[fc[2]]);
///     let n = (b - a).cross(c - a).normalize();
///     y += face_kn(&f[4 * k..4 * k + 4], n, nu) * rest_traction(3, nu);
/// }
/// assert!((sum - DMat3::IDENTITY).to_cols_array().iter().all(|e| e.abs() < 1e-13));
/// assert!((y - x).length() < 1e-13);
/// ```
pub fn somigliana3_point(
    verts: &[DVec3],
    faces: &[[usize; 3]],
    x: DVec3,
    vert_out: &mut [f64],
    face_out: &mut [f64],
) {
    assert_eq!(vert_out.len(), VERTEX_STRIDE * verts.len(), "vert_out length");
    somigliana3_point_with(&mut Prepared::new(verts, faces), faces, x, vert_out, face_out);
}

/// Point-independent data of a cage for [`somigliana3_point_with`]: every face's geometry
/// and the cage edge of each face edge, so that the edge integrals `E10 = ∫ dl/r` and
/// `E30 = ∫ dl/r³` (one logarithm and one division), which the two faces of an edge share,
/// are computed once per point instead of twice.
#[derive(Debug, Clone)]
pub struct Prepared {
    geoms: Vec<FaceGeometry>,
    /// Per face, per edge `e` (from corner `e+1` to `e+2`).
    face_edges: Vec<[FaceEdge; 3]>,
    /// `(E10, z)` per edge for the current point, written by the edge's first face.
    memo: Vec<(f64, f64)>,
    /// The same for the current two points ([`somigliana3_points2_with`]).
    memo2: Vec<(F2, F2)>,
}

impl Prepared {
    /// Prepares the cage (`faces` counter-clockwise seen from outside).
    pub fn new(verts: &[DVec3], faces: &[[usize; 3]]) -> Prepared {
        let mut ids = std::collections::HashMap::new();
        let face_edges: Vec<[FaceEdge; 3]> = faces
            .iter()
            .map(|f| {
                std::array::from_fn(|e| {
                    let (a, b) = (f[(e + 1) % 3], f[(e + 2) % 3]);
                    let n = ids.len() as u32;
                    let id = *ids.entry((a.min(b), a.max(b))).or_insert(n);
                    FaceEdge { id, first: id == n }
                })
            })
            .collect();
        Prepared {
            geoms: faces.iter().map(|f| FaceGeometry::new(verts[f[0]], verts[f[1]], verts[f[2]])).collect(),
            face_edges,
            memo: vec![(0.0, 0.0); ids.len()],
            memo2: vec![(F2::splat(0.0), F2::splat(0.0)); ids.len()],
        }
    }
}

/// [`somigliana3_point`] with the cage prepared once ([`Prepared`]) instead of once per
/// point: face geometry computed once, and each edge's integrals once per point.
///
/// # Panics
/// If the output slices have the wrong lengths or `prep` was made for other faces.
pub fn somigliana3_point_with(
    prep: &mut Prepared,
    faces: &[[usize; 3]],
    x: DVec3,
    vert_out: &mut [f64],
    face_out: &mut [f64],
) {
    assert_eq!(prep.geoms.len(), faces.len(), "prepared for another cage");
    assert_eq!(face_out.len(), FACE_STRIDE * faces.len(), "face_out length");
    assert!(vert_out.len().is_multiple_of(VERTEX_STRIDE), "vert_out length");
    vert_out.fill(0.0);
    for (k, fc) in faces.iter().enumerate() {
        let mut edges = FaceEdges { edges: &prep.face_edges[k], memo: &mut prep.memo };
        let c = face_contribution_by(&prep.geoms[k], [x.x, x.y, x.z], &mut edges);
        for j in 0..3 {
            let o = &mut vert_out[VERTEX_STRIDE * fc[j]..VERTEX_STRIDE * fc[j] + VERTEX_STRIDE];
            for (oi, ci) in o.iter_mut().zip(&c.corner[j]) {
                *oi += ci;
            }
        }
        face_out[FACE_STRIDE * k..FACE_STRIDE * k + FACE_STRIDE]
            .copy_from_slice(&[c.a, c.g[0], c.g[1], c.g[2]]);
    }
}

/// [`somigliana3_point_with`] for two points at once, one per lane of the arithmetic
/// ([`F2`]: a SIMD vector in wasm): the outputs are bit for bit those of two calls of
/// [`somigliana3_point_with`] (the same operations in the same order in each lane).
///
/// # Panics
/// If the output slices have the wrong lengths or `prep` was made for other faces.
pub fn somigliana3_points2_with(
    prep: &mut Prepared,
    faces: &[[usize; 3]],
    x: [DVec3; 2],
    vert_out: [&mut [f64]; 2],
    face_out: [&mut [f64]; 2],
) {
    assert_eq!(prep.geoms.len(), faces.len(), "prepared for another cage");
    let [v0, v1] = vert_out;
    let [f0, f1] = face_out;
    for f in [&*f0, &*f1] {
        assert_eq!(f.len(), FACE_STRIDE * faces.len(), "face_out length");
    }
    assert!(v0.len().is_multiple_of(VERTEX_STRIDE) && v0.len() == v1.len(), "vert_out length");
    v0.fill(0.0);
    v1.fill(0.0);
    let xs = [F2::new(x[0].x, x[1].x), F2::new(x[0].y, x[1].y), F2::new(x[0].z, x[1].z)];
    for (k, fc) in faces.iter().enumerate() {
        let mut edges = FaceEdges { edges: &prep.face_edges[k], memo: &mut prep.memo2 };
        let c = face_contribution_by(&prep.geoms[k], xs, &mut edges);
        for j in 0..3 {
            let at = VERTEX_STRIDE * fc[j]..VERTEX_STRIDE * fc[j] + VERTEX_STRIDE;
            let (o0, o1) = (&mut v0[at.clone()], &mut v1[at]);
            for (i, ci) in c.corner[j].iter().enumerate() {
                let [a, b] = ci.lanes();
                o0[i] += a;
                o1[i] += b;
            }
        }
        let (a, g) = (c.a.lanes(), c.g.map(|v| v.lanes()));
        f0[FACE_STRIDE * k..FACE_STRIDE * k + FACE_STRIDE].copy_from_slice(&[a[0], g[0][0], g[1][0], g[2][0]]);
        f1[FACE_STRIDE * k..FACE_STRIDE * k + FACE_STRIDE].copy_from_slice(&[a[1], g[0][1], g[1][1], g[2][1]]);
    }
}

/// Kelvin vertex coordinate `T_i = c₁ (q_i I + W_i) + c₂ Q_i` from one vertex's 9 stored
/// numbers (`q_i = tr Q_i`, `W_i v = w_i × v`, `c₁, c₂` from
/// [`traction_factors`]`(3, ν)`).
pub fn recombine(vert: &[f64], nu: f64) -> DMat3 {
    let (c1, c2) = traction_factors(3, nu);
    let [qxx, qyy, qzz, qxy, qxz, qyz, wx, wy, wz] = [
        vert[0], vert[1], vert[2], vert[3], vert[4], vert[5], vert[6], vert[7], vert[8],
    ];
    let tr = qxx + qyy + qzz;
    let d = c1 * tr;
    // Columns of c1 (q I + W) + c2 Q, W = [[0, −wz, wy], [wz, 0, −wx], [−wy, wx, 0]].
    DMat3::from_cols(
        DVec3::new(d + c2 * qxx, c1 * wz + c2 * qxy, -c1 * wy + c2 * qxz),
        DVec3::new(-c1 * wz + c2 * qxy, d + c2 * qyy, c1 * wx + c2 * qyz),
        DVec3::new(c1 * wy + c2 * qxz, -c1 * wx + c2 * qyz, d + c2 * qzz),
    )
}

/// `K_k n_k = [(3 − 4ν) a_k n_k + g_k] / (16π(1 − ν))` (μ = 1) from one face's 4 stored
/// numbers and its rest unit normal `n`.
pub fn face_kn(face: &[f64], n: DVec3, nu: f64) -> DVec3 {
    let g = DVec3::new(face[1], face[2], face[3]);
    ((3.0 - 4.0 * nu) * face[0] * n + g) / (16.0 * PI * (1.0 - nu))
}
