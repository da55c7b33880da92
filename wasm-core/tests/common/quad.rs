//! Brute-force quadrature over a triangle: the oracle the 3D coordinate tests compare with.

use glam::DVec3;
use somigliana_core::kernels::gauss::gauss_legendre01;

/// `Σ f(y, w)` over quadrature points y with weights w of the triangle `p`, for an integrand
/// that is singular at or near `x`: by recursive 4-way subdivision, a piece is split while x
/// is closer to it than 5 times its diameter (at most 40 levels), and every leaf gets a
/// 10 × 10 Gauss–Legendre rule in collapsed (Duffy) coordinates. `f` returns its N terms
/// already multiplied by w.
pub fn triangle<const N: usize>(p: [DVec3; 3], x: DVec3, f: &dyn Fn(DVec3, f64) -> [f64; N]) -> [f64; N] {
    const ETA: f64 = 5.0;
    const ORDER: usize = 10;
    let rule = gauss_legendre01(ORDER);
    let leaf = |p: [DVec3; 3], acc: &mut [f64; N]| {
        let jac = (p[1] - p[0]).cross(p[2] - p[0]).length();
        let mut s = [0.0; N];
        for (u, wu) in rule.0.iter().zip(&rule.1) {
            for (t, wt) in rule.0.iter().zip(&rule.1) {
                let y = p[0] + ((p[1] - p[0]) * (1.0 - t) + (p[2] - p[0]) * *t) * *u;
                for (sj, fj) in s.iter_mut().zip(f(y, wu * wt * u * jac)) {
                    *sj += fj;
                }
            }
        }
        for (a, sj) in acc.iter_mut().zip(s) {
            *a += sj;
        }
    };
    fn rec<const N: usize>(p: [DVec3; 3], x: DVec3, depth: u32, leaf: &dyn Fn([DVec3; 3], &mut [f64; N]), acc: &mut [f64; N]) {
        let cen = (p[0] + p[1] + p[2]) / 3.0;
        let rad = p.iter().map(|q| (*q - cen).length()).fold(0.0, f64::max);
        if depth > 0 && (x - cen).length() - rad < ETA * 2.0 * rad {
            let m = [0.5 * (p[0] + p[1]), 0.5 * (p[1] + p[2]), 0.5 * (p[2] + p[0])];
            for q in [[p[0], m[0], m[2]], [m[0], p[1], m[1]], [m[2], m[1], p[2]], [m[0], m[1], m[2]]] {
                rec(q, x, depth - 1, leaf, acc);
            }
        } else {
            leaf(p, acc);
        }
    }
    let mut acc = [0.0; N];
    rec(p, x, 40, &leaf, &mut acc);
    acc
}
