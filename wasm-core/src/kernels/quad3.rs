//! Adaptive quadrature over triangles, the test oracle of the closed-form 3D coordinates
//! ([`crate::coords::somigliana3`]).
//!
//! The oracle integrates the defining integrands directly (no reduction, no potentials),
//! so that it is independent of the closed form it checks. A triangle is split 4-way at
//! its edge midpoints while it is close to `x` relative to its size
//! (`|x − centroid| < κ · diameter`); a piece that is far enough gets a tensor
//! Gauss–Legendre rule on the collapsed square (Duffy map)
//! `y(u, v) = (1 − u) a + u (1 − v) b + u v c`, `dA = 2 A u du dv`.
//! Pieces that need splitting shrink geometrically towards the foot of `x`, so a point at
//! distance δ from the triangle costs `O(log(size/δ))` levels; every leaf sees the
//! integrand's singularity at least `κ` diameters away, where the rule converges
//! exponentially. The default rule ([`QuadOptions::for_tol`]) reaches about 1e-13
//! relative accuracy on the Kelvin-type kernels (`r^-1 … r^-3` times polynomials).
//!
//! Conventions as in docs/math.md#kelvin-kernels: `r = y − x`, outward normal `n = normalize((b − a) × (c − a))`.
//!
//! # References
//! J. Chen, F. de Goes, M. Desbrun, *Somigliana Coordinates: an elasticity-derived approach
//! for cage deformation*, SIGGRAPH 2023 Conference Proceedings.
//! M. G. Duffy, *Quadrature over a pyramid or cube of integrands with a singularity at a
//! vertex*, SIAM J. Numer. Anal. 19(6), 1982.

use super::gauss::gauss_legendre01;
use glam::DVec3;

/// Parameters of the adaptive triangle quadrature.
#[derive(Clone, Copy, Debug)]
pub struct QuadOptions {
    /// A piece is integrated by the rule once `|x − centroid| ≥ kappa · diameter`.
    pub kappa: f64,
    /// Gauss–Legendre points per direction of the collapsed-square rule.
    pub order: usize,
    /// Safety cap on the subdivision depth.
    pub max_depth: u32,
}

impl QuadOptions {
    /// Options that aim at relative accuracy `tol` (from 1e-4 down to about 1e-13).
    pub fn for_tol(tol: f64) -> Self {
        let digits = (-tol.max(1e-16).log10()).clamp(2.0, 16.0);
        // Empirically about 1.1 digits per Gauss point at κ = 1.5 for these kernels.
        let order = (digits * 0.9).ceil() as usize + 2;
        QuadOptions { kappa: 1.5, order, max_depth: 48 }
    }
}

/// A rule on the reference triangle: barycentric coordinates and weights that sum to 1
/// (multiply by the area).
#[derive(Clone, Debug)]
pub struct TriangleRule {
    pub points: Vec<([f64; 3], f64)>,
}

impl TriangleRule {
    /// Collapsed-square tensor Gauss–Legendre rule with `n × n` points.
    pub fn collapsed(n: usize) -> Self {
        let (x, w) = gauss_legendre01(n);
        let mut points = Vec::with_capacity(n * n);
        for (u, wu) in x.iter().zip(&w) {
            for (v, wv) in x.iter().zip(&w) {
                let b = [1.0 - u, u * (1.0 - v), u * v];
                points.push((b, 2.0 * u * wu * wv));
            }
        }
        TriangleRule { points }
    }
}

/// Integrates `f(y, λ)` over the triangle `tri` (λ: barycentric coordinates of `y` in
/// `tri`, so hat functions are exact), splitting adaptively around the point `x`.
pub fn integrate_triangle<const N: usize>(
    tri: [DVec3; 3],
    x: DVec3,
    f: &mut dyn FnMut(DVec3, [f64; 3]) -> [f64; N],
    rule: &TriangleRule,
    opts: &QuadOptions,
) -> [f64; N] {
    let area = 0.5 * (tri[1] - tri[0]).cross(tri[2] - tri[0]).length();
    let mut acc = [0.0; N];
    let bary = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    recurse(tri, bary, x, area, 0, f, rule, opts, &mut acc);
    acc
}

#[allow(clippy::too_many_arguments)]
fn recurse<const N: usize>(
    p: [DVec3; 3],
    b: [[f64; 3]; 3],
    x: DVec3,
    area: f64,
    depth: u32,
    f: &mut dyn FnMut(DVec3, [f64; 3]) -> [f64; N],
    rule: &TriangleRule,
    opts: &QuadOptions,
    acc: &mut [f64; N],
) {
    let diam = (p[1] - p[0])
        .length()
        .max((p[2] - p[1]).length())
        .max((p[0] - p[2]).length());
    let centroid = (p[0] + p[1] + p[2]) / 3.0;
    if depth >= opts.max_depth || (x - centroid).length() >= opts.kappa * diam {
        for (l, w) in &rule.points {
            let y = p[0] * l[0] + p[1] * l[1] + p[2] * l[2];
            let mut lam = [0.0; 3];
            for (k, lk) in lam.iter_mut().enumerate() {
                *lk = b[0][k] * l[0] + b[1][k] * l[1] + b[2][k] * l[2];
            }
            let v = f(y, lam);
            for j in 0..N {
                acc[j] += w * area * v[j];
            }
        }
        return;
    }
    let mid = |i: usize, j: usize| (p[i] + p[j]) * 0.5;
    let midb = |i: usize, j: usize| {
        [0.5 * (b[i][0] + b[j][0]), 0.5 * (b[i][1] + b[j][1]), 0.5 * (b[i][2] + b[j][2])]
    };
    let (m01, m12, m20) = (mid(0, 1), mid(1, 2), mid(2, 0));
    let (b01, b12, b20) = (midb(0, 1), midb(1, 2), midb(2, 0));
    let a4 = 0.25 * area;
    let kids = [
        ([p[0], m01, m20], [b[0], b01, b20]),
        ([m01, p[1], m12], [b01, b[1], b12]),
        ([m20, m12, p[2]], [b20, b12, b[2]]),
        ([m12, m20, m01], [b12, b20, b01]),
    ];
    for (kp, kb) in kids {
        recurse(kp, kb, x, a4, depth + 1, f, rule, opts, acc);
    }
}

/// Quadrature oracle of [`crate::coords::somigliana3::somigliana3_point`]: the same
/// outputs, in the same layout, integrated from the definitions
/// `Q_i = ∫ φ_i (n·r) r rᵀ / r⁵`, `w_i = ∫ φ_i (r × n) / r³`, `a_k = ∫_k 1/r`,
/// `g_k = ∫_k r (r·n_k) / r³`, with relative accuracy about `tol`.
pub fn somigliana3_point_quad(
    verts: &[DVec3],
    faces: &[[usize; 3]],
    x: DVec3,
    vert_out: &mut [f64],
    face_out: &mut [f64],
    tol: f64,
) {
    assert_eq!(vert_out.len(), 9 * verts.len());
    assert_eq!(face_out.len(), 4 * faces.len());
    vert_out.fill(0.0);
    let opts = QuadOptions::for_tol(tol);
    let rule = TriangleRule::collapsed(opts.order);
    for (k, f) in faces.iter().enumerate() {
        let tri = [verts[f[0]], verts[f[1]], verts[f[2]]];
        let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
        let mut integrand = |y: DVec3, lam: [f64; 3]| -> [f64; 31] {
            let r = y - x;
            let r2 = r.length_squared();
            let rl = r2.sqrt();
            let inv3 = 1.0 / (r2 * rl);
            let nr = n.dot(r);
            let c5 = nr * inv3 / r2;
            let q = [r.x * r.x, r.y * r.y, r.z * r.z, r.x * r.y, r.x * r.z, r.y * r.z];
            let w = r.cross(n) * inv3;
            let mut out = [0.0; 31];
            for j in 0..3 {
                for c in 0..6 {
                    out[9 * j + c] = lam[j] * c5 * q[c];
                }
                out[9 * j + 6] = lam[j] * w.x;
                out[9 * j + 7] = lam[j] * w.y;
                out[9 * j + 8] = lam[j] * w.z;
            }
            out[27] = 1.0 / rl;
            let g = r * (nr * inv3);
            out[28] = g.x;
            out[29] = g.y;
            out[30] = g.z;
            out
        };
        let v = integrate_triangle(tri, x, &mut integrand, &rule, &opts);
        for j in 0..3 {
            for c in 0..9 {
                vert_out[9 * f[j] + c] += v[9 * j + c];
            }
        }
        face_out[4 * k..4 * k + 4].copy_from_slice(&v[27..31]);
    }
}
