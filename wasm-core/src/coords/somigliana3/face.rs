//! The integrals of one triangle for one point or two (docs/math.md#closed-form-in-3d): the
//! in-plane moments from the solid angle and the edge integrals, lifted to each corner's
//! `Q`, `w` and the face's `a`, `g` in the world frame.

use super::edge::{edge_integrals, EdgeCache, NoEdgeCache};
use super::geometry::{dot_t, Consts, CornerR, EdgeConsts, FaceGeometry, Sym2};
use crate::coords::lane2::{atan2, Lane};
use glam::DVec3;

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

/// `acc += a m`.
#[inline(always)]
fn axpy3<T: Lane>(acc: &mut Sym2<T>, a: T, m: &Sym2<T>) {
    acc[0] += a * m[0];
    acc[1] += a * m[1];
    acc[2] += a * m[2];
}

/// `u a + v b + w c` for constant vectors and point-dependent weights, component `i`.
#[inline(always)]
fn comb<T: Lane>(a: &[T; 3], u: T, b: &[T; 3], v: T, c: &[T; 3], w: T) -> [T; 3] {
    [u * a[0] + v * b[0] + w * c[0], u * a[1] + v * b[1] + w * c[1], u * a[2] + v * b[2] + w * c[2]]
}

/// Integrals of one triangle for one point `x` (see the module documentation). `x` must
/// not lie on the closed triangle.
#[inline]
pub fn face_contribution(f: &FaceGeometry, x: DVec3) -> FaceContribution {
    let c = Consts::new(f);
    let r = c.p.map(|p| CornerR::new(p, [x.x, x.y, x.z]));
    face_contribution_by(&c, [&r[0], &r[1], &r[2]], &mut NoEdgeCache)
}

/// [`face_contribution`] with the edge integrals looked up in (and added to) `cache`, for
/// one point (`T = f64`) or two (`T = F2`; the same operations in the same order per lane).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // corner and edge indices are the mathematics' own
pub(super) fn face_contribution_by<T: Lane>(f: &Consts<T>, corners: [&CornerR<T>; 3], cache: &mut impl EdgeCache<T>) -> FaceContribution<T> {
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
        axpy3(&mut r3x, mx, &me);
        axpy3(&mut r3y, my, &me);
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
