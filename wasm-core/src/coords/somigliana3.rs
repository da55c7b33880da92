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
use crate::coords::lane2::{atan2, log1p_nonneg, Lane, F2};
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
fn axpy3<T: Lane>(acc: &mut Sym2<T>, a: T, m: &Sym2<T>) {
    acc[0] += a * m[0];
    acc[1] += a * m[1];
    acc[2] += a * m[2];
}

/// `acc += a m` for a constant `a` and a point-dependent `m`.
#[inline(always)]
fn axpy3c<T: Lane>(acc: &mut Sym2<T>, a: T, m: &Sym2<T>) {
    acc[0] += m[0] * a;
    acc[1] += m[1] * a;
    acc[2] += m[2] * a;
}

/// The integrals of one edge `[l_p, l_q]`, `l_q = l_p + len`, with squared line distance
/// `d2` and endpoint distances `rp, rq`: `[E10, E30, E11, E31, E32]`
/// (`E_pk = ∫ l^k r^(−p) dl`). Each branch of the module documentation is formed with
/// selects (no cancellation in any) before its one division, so both lanes run the same
/// operations.
#[inline(always)]
fn edge_integrals<T: Lane>(lp: T, lq: T, len: T, d2: T, rp: T, rq: T) -> [T; 5] {
    let zero = T::splat(0.0);
    let before = lp.ge(zero); // foot beyond P: r + l has no cancellation
    let after = lq.le(zero); // foot beyond Q: r − l has no cancellation
    let e11 = (lp + lq) * len / (rp + rq); // r_Q − r_P
    // Foot between the ends: E10 = log((r_Q + l_Q)(r_P − l_P)/D²), as log1p of a ratio of
    // sums of non-negative terms, `z = (l_Q r_P − l_P r_Q)/D²`.
    let cross = lq * rp - lp * rq;
    let rr = rp * rq;
    let (lp2, lq2) = (lp * lp, lq * lq);
    let mid_num = lp2 * lq2 + d2 * (lp2 + lq2) + (cross - lp * lq) * (rr + d2);
    let mid_den = d2 * (rr + d2);
    let out_num = T::select(before, e11 + len, -e11 + len);
    let out_den = T::select(before, rp + lp, rq - lq);
    let outer = T::or(before, after);
    let e10 = log1p_nonneg(T::select(outer, out_num, mid_num) / T::select(outer, out_den, mid_den));
    let zn = T::select(outer, (lp + lq) * len, cross);
    let zd = T::select(outer, lq * rp + lp * rq, d2);
    let inv_rr = T::splat(1.0) / rr;
    let e30 = zn / zd * inv_rr;
    let e31 = e11 * inv_rr;
    [e10, e30, e11, e31, e10 - d2 * e30]
}

/// Integrals of one triangle for one point `x` (see the module documentation). `x` must
/// not lie on the closed triangle.
#[inline]
pub fn face_contribution(f: &FaceGeometry, x: DVec3) -> FaceContribution {
    let c = Consts::new(f);
    let r = c.p.map(|p| CornerR::new(p, [x.x, x.y, x.z]));
    face_contribution_by(&c, [&r[0], &r[1], &r[2]], &mut NoEdgeCache)
}

/// Where a face finds the integrals `[E10, E30, E11, E31, E32]` of its edges
/// ([`edge_integrals`]), which the two faces of an edge share (`E11`, `E31`, odd in `l`,
/// change sign with the edge's direction).
trait EdgeCache<T> {
    fn get(&mut self, e: usize) -> Option<[T; 5]>;
    fn put(&mut self, e: usize, v: [T; 5]);
}

struct NoEdgeCache;

impl<T> EdgeCache<T> for NoEdgeCache {
    #[inline(always)]
    fn get(&mut self, _: usize) -> Option<[T; 5]> {
        None
    }
    #[inline(always)]
    fn put(&mut self, _: usize, _: [T; 5]) {}
}

/// The edges of one face in a point's memo of [`Prepared`]: the first face of an edge (in
/// face order) computes its integrals, the later one reads them.
struct FaceEdges<'a, T> {
    edges: &'a [FaceEdge; 3],
    memo: &'a mut [[T; 5]],
}

impl<T: Lane> EdgeCache<T> for FaceEdges<'_, T> {
    #[inline(always)]
    fn get(&mut self, e: usize) -> Option<[T; 5]> {
        let FaceEdge { id, first, sign } = self.edges[e];
        (!first).then(|| {
            let [e10, e30, e11, e31, e32] = self.memo[id as usize];
            [e10, e30, e11 * sign, e31 * sign, e32]
        })
    }
    #[inline(always)]
    fn put(&mut self, e: usize, v: [T; 5]) {
        self.memo[self.edges[e].id as usize] = v;
    }
}

/// A face's edge: the undirected cage edge, whether this face comes first among its faces,
/// and `±1` as it runs along or against the edge's direction in that first face.
#[derive(Debug, Clone, Copy)]
struct FaceEdge {
    id: u32,
    first: bool,
    sign: f64,
}

#[inline(always)]
fn dot_t<T: Lane>(a: &[T; 3], b: &[T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `u a + v b + w c` for constant vectors and point-dependent weights, component `i`.
#[inline(always)]
fn comb<T: Lane>(a: &[T; 3], u: T, b: &[T; 3], v: T, c: &[T; 3], w: T) -> [T; 3] {
    [u * a[0] + v * b[0] + w * c[0], u * a[1] + v * b[1] + w * c[1], u * a[2] + v * b[2] + w * c[2]]
}

/// One face edge's constants for [`face_contribution_by`], as numbers of the lane type.
#[derive(Clone, Copy, Debug)]
struct EdgeConsts<T> {
    /// Unit direction in the face frame, its in-plane outward normal `m = (t_y, −t_x)`, length.
    t: [T; 2],
    m: [T; 2],
    len: T,
    /// `m mᵀ`, `sym(m tᵀ)`, `t tᵀ` as `[s11, s12, s22]`.
    mm: Sym2<T>,
    mt: Sym2<T>,
    tt: Sym2<T>,
}

/// `r = v − x` from a cage vertex `v` to the point(s), and `|r|`: the same for every face at
/// the vertex, so computed once per point and vertex.
#[derive(Clone, Copy, Debug)]
struct CornerR<T> {
    r: [T; 3],
    len: T,
}

impl<T: Lane> CornerR<T> {
    #[inline(always)]
    fn new(v: [T; 3], x: [T; 3]) -> CornerR<T> {
        let r = [v[0] - x[0], v[1] - x[1], v[2] - x[2]];
        CornerR { r, len: dot_t(&r, &r).sqrt() }
    }
}

/// A face's point-independent numbers ([`FaceGeometry`] and what follows from it) in the
/// lane type: for [`F2`] each is already in both lanes, so the hot loop multiplies vectors
/// it loads instead of splatting scalars.
#[derive(Clone, Copy, Debug)]
struct Consts<T> {
    p: [[T; 3]; 3],
    e1: [T; 3],
    e2: [T; 3],
    n: [T; 3],
    two_area: T,
    edge: [EdgeConsts<T>; 3],
    /// Per corner `j`: `k = len_j / 2A` and the hat function's gradient `(−t_y k, t_x k)`.
    hat: [[T; 3]; 3],
}

impl<T: Lane> Consts<T> {
    fn new(f: &FaceGeometry) -> Consts<T> {
        let v = |d: DVec3| [T::splat(d.x), T::splat(d.y), T::splat(d.z)];
        let sp = |a: [f64; 3]| a.map(T::splat);
        Consts {
            p: f.p.map(v),
            e1: v(f.e1),
            e2: v(f.e2),
            n: v(f.n),
            two_area: T::splat(f.two_area),
            edge: std::array::from_fn(|e| {
                let [tx, ty] = f.t[e];
                EdgeConsts {
                    t: [T::splat(tx), T::splat(ty)],
                    m: [T::splat(ty), T::splat(-tx)],
                    len: T::splat(f.len[e]),
                    mm: sp([ty * ty, -tx * ty, tx * tx]),
                    mt: sp([tx * ty, 0.5 * (ty * ty - tx * tx), -tx * ty]),
                    tt: sp([tx * tx, tx * ty, ty * ty]),
                }
            }),
            hat: std::array::from_fn(|j| {
                let k = f.len[j] * f.inv_two_area;
                let [tx, ty] = f.t[j];
                sp([k, -ty * k, tx * k])
            }),
        }
    }
}

/// [`face_contribution`] with the edge integrals looked up in (and added to) `cache`, for
/// one point (`T = f64`) or two (`T = F2`; the same operations in the same order per lane).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // corner and edge indices are the mathematics' own
fn face_contribution_by<T: Lane>(f: &Consts<T>, corners: [&CornerR<T>; 3], cache: &mut impl EdgeCache<T>) -> FaceContribution<T> {
    let r = corners.map(|c| c.r);
    let rl = corners.map(|c| c.len);
    let h = dot_t(&r[0], &f.n);
    // In-plane coordinates of the corners relative to the foot of x.
    let q = [
        [dot_t(&r[0], &f.e1), dot_t(&r[0], &f.e2)],
        [dot_t(&r[1], &f.e1), dot_t(&r[1], &f.e2)],
        [dot_t(&r[2], &f.e1), dot_t(&r[2], &f.e2)],
    ];
    // Signed solid angle, Van Oosterom–Strackee; det[r0 r1 r2] = 2A h.
    let den = rl[0] * rl[1] * rl[2]
        + dot_t(&r[0], &r[1]) * rl[2]
        + dot_t(&r[1], &r[2]) * rl[0]
        + dot_t(&r[2], &r[0]) * rl[1];
    let omega = atan2(h * f.two_area, den) * 2.0;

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
    // The edge and corner loops are written out (a closure called with each index): with
    // constant indices the compiler keeps their arrays in registers instead of memory.
    let mut edge =
    |e: usize| {
        let ip = (e + 1) % 3;
        let iq = (e + 2) % 3;
        let EdgeConsts { t: [tx, ty], m: [mx, my], len, mm, mt, tt } = f.edge[e];
        let s = q[ip][0] * mx + q[ip][1] * my;
        s_edge[e] = s;
        let [e10, e30, e11, e31, e32] = match cache.get(e) {
            Some(v) => v,
            None => {
                let lp = q[ip][0] * tx + q[ip][1] * ty;
                let lq = lp + len;
                let v = edge_integrals(lp, lq, len, s * s + h * h, rl[ip], rl[iq]);
                cache.put(e, v);
                v
            }
        };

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
    };
    edge(0);
    edge(1);
    edge(2);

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

    let (e1, e2, n) = (&f.e1, &f.e2, &f.n);
    let gw = comb(n, omega, e1, g1[0], e2, g1[1]);
    let mut out = FaceContribution { a: m1, g: [gw[0] * h, gw[1] * h, gw[2] * h], corner: [[zero; 9]; 3] };
    let mut corner =
    |j: usize| {
        // Hat function of corner j: φ_j = β + g·ρ, from the opposite edge j.
        let [k, gx, gy] = f.hat[j];
        let beta = s_edge[j] * k;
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
        let qxx = c0[0] * e1[0] + c1v[0] * e2[0] + c2[0] * n[0];
        let qyy = c0[1] * e1[1] + c1v[1] * e2[1] + c2[1] * n[1];
        let qzz = c0[2] * e1[2] + c1v[2] * e2[2] + c2[2] * n[2];
        let qxy = c0[0] * e1[1] + c1v[0] * e2[1] + c2[0] * n[1];
        let qxz = c0[0] * e1[2] + c1v[0] * e2[2] + c2[0] * n[2];
        let qyz = c0[1] * e1[2] + c1v[1] * e2[2] + c2[1] * n[2];
        // w = (u × n) lifted: (u_y e1 − u_x e2)
        let w = [u[1] * e1[0] - u[0] * e2[0], u[1] * e1[1] - u[0] * e2[1], u[1] * e1[2] - u[0] * e2[2]];
        out.corner[j] = [qxx, qyy, qzz, qxy, qxz, qyz, w[0], w[1], w[2]];
    };
    corner(0);
    corner(1);
    corner(2);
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
    geoms: Vec<Consts<f64>>,
    geoms2: Vec<Consts<F2>>,
    /// Per face, per edge `e` (from corner `e+1` to `e+2`).
    face_edges: Vec<[FaceEdge; 3]>,
    /// The edge integrals per edge for the current point, written by the edge's first face.
    memo: Vec<[f64; 5]>,
    /// The same for the current two points ([`somigliana3_points2_with`]).
    memo2: Vec<[F2; 5]>,
    /// The two points' vertex and face numbers, interleaved (one [`F2`] per number), so that
    /// the faces add their lanes without taking them apart.
    acc2: Vec<F2>,
    face2: Vec<F2>,
    /// The cage's vertices, and per point and vertex `v − x`, `|v − x|`, in both lane types.
    verts1: Vec<[f64; 3]>,
    verts2: Vec<[F2; 3]>,
    cr1: Vec<CornerR<f64>>,
    cr2: Vec<CornerR<F2>>,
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
                    let &mut (id, dir) = ids.entry((a.min(b), a.max(b))).or_insert((n, a < b));
                    FaceEdge { id, first: id == n, sign: if dir == (a < b) { 1.0 } else { -1.0 } }
                })
            })
            .collect();
        let zero = F2::splat(0.0);
        let geoms: Vec<FaceGeometry> = faces.iter().map(|f| FaceGeometry::new(verts[f[0]], verts[f[1]], verts[f[2]])).collect();
        Prepared {
            geoms: geoms.iter().map(Consts::new).collect(),
            geoms2: geoms.iter().map(Consts::new).collect(),
            face_edges,
            memo: vec![[0.0; 5]; ids.len()],
            memo2: vec![[zero; 5]; ids.len()],
            acc2: vec![zero; VERTEX_STRIDE * verts.len()],
            verts1: verts.iter().map(|v| [v.x, v.y, v.z]).collect(),
            verts2: verts.iter().map(|v| [F2::splat(v.x), F2::splat(v.y), F2::splat(v.z)]).collect(),
            cr1: vec![CornerR { r: [0.0; 3], len: 0.0 }; verts.len()],
            cr2: vec![CornerR { r: [zero; 3], len: zero }; verts.len()],
            face2: vec![zero; FACE_STRIDE * faces.len()],
        }
    }
}

/// The numbers of one point (`T = f64`) or two (`T = F2`) into `vert` and `face`
/// (overwritten; `vert` may be shorter than the cage's vertices only if no face uses the rest).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the two lane types' halves of `Prepared`, borrowed apart
fn accumulate<T: Lane>(
    geoms: &[Consts<T>],
    face_edges: &[[FaceEdge; 3]],
    memo: &mut [[T; 5]],
    verts: &[[T; 3]],
    cr: &mut [CornerR<T>],
    faces: &[[usize; 3]],
    x: [T; 3],
    vert: &mut [T],
    face: &mut [T],
) {
    vert.fill(T::splat(0.0));
    for (c, v) in cr.iter_mut().zip(verts) {
        *c = CornerR::new(*v, x);
    }
    for (k, ((fc, g), fe)) in faces.iter().zip(geoms).zip(face_edges).enumerate() {
        let c = face_contribution_by(g, [&cr[fc[0]], &cr[fc[1]], &cr[fc[2]]], &mut FaceEdges { edges: fe, memo });
        for j in 0..3 {
            let o = &mut vert[VERTEX_STRIDE * fc[j]..VERTEX_STRIDE * fc[j] + VERTEX_STRIDE];
            for (oi, ci) in o.iter_mut().zip(&c.corner[j]) {
                *oi += *ci;
            }
        }
        face[FACE_STRIDE * k..FACE_STRIDE * k + FACE_STRIDE].copy_from_slice(&[c.a, c.g[0], c.g[1], c.g[2]]);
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
    accumulate(&prep.geoms, &prep.face_edges, &mut prep.memo, &prep.verts1, &mut prep.cr1, faces, [x.x, x.y, x.z], vert_out, face_out);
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
    let [v0, v1] = vert_out;
    let [f0, f1] = face_out;
    for f in [&*f0, &*f1] {
        assert_eq!(f.len(), FACE_STRIDE * faces.len(), "face_out length");
    }
    assert!(v0.len() == prep.acc2.len() && v1.len() == prep.acc2.len(), "vert_out length");
    let (acc, face) = somigliana3_points2_lanes(prep, faces, x);
    for ((a, b), c) in v0.iter_mut().zip(v1.iter_mut()).zip(acc) {
        [*a, *b] = c.lanes();
    }
    for ((a, b), c) in f0.iter_mut().zip(f1.iter_mut()).zip(face) {
        [*a, *b] = c.lanes();
    }
}

/// [`somigliana3_points2_with`] leaving the numbers of the two points interleaved, lane 0
/// the first point's: `(vertex numbers, face numbers)` in the layout of
/// [`somigliana3_point`]'s outputs, valid until the next call.
///
/// # Panics
/// If `prep` was made for other faces.
pub fn somigliana3_points2_lanes<'a>(prep: &'a mut Prepared, faces: &[[usize; 3]], x: [DVec3; 2]) -> (&'a [F2], &'a [F2]) {
    assert_eq!(prep.geoms.len(), faces.len(), "prepared for another cage");
    let xs = [F2::new(x[0].x, x[1].x), F2::new(x[0].y, x[1].y), F2::new(x[0].z, x[1].z)];
    accumulate(&prep.geoms2, &prep.face_edges, &mut prep.memo2, &prep.verts2, &mut prep.cr2, faces, xs, &mut prep.acc2, &mut prep.face2);
    (&prep.acc2, &prep.face2)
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
