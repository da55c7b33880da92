//! Point rotations (docs/math.md#point-rotations): the coefficients of one pose for the
//! rotation mode [`super::Rotations::Point`], applied by [`crate::apply::corotation`].
//!
//! Each point gets one rotation `P(x) = R · cay(c(x))`, where `c(x) = Σ_i q_i(x) c_i / Σ_i q_i`
//! is the average, weighted by the point's double-layer weights `q_i = tr Q_i` (which sum to
//! the full angle `2^(d−1)π` inside the cage), of the Cayley vectors `c_i` of the blended
//! vertex rotations relative to the global one, `c_i = cay(Rᵀ R_i)` (blended with β). The
//! point then goes to the global variant's formula in the frame of `P(x)`,
//!
//! `x̃ = P [Σ_i T_i Pᵀ (ṽ_i − c) + Σ_k m̄_k K_k n⁰_k] + c`,
//!
//! `m̄_k` the global variant's balanced magnitudes plus the increment of the pose's stretch
//! field (the stretch linear in position fitted to the tangential stretches `λ_k` of step 4
//! at β: its mean along every face, its variation across the faces as normal stretch, in
//! the share that the faces' rotations confirm as bending),
//! balanced in force and torque, with no per-point solve (`Σ_i P T_i Pᵀ = I`). With `P = R S` and `y_i = Rᵀ(ṽ_i − c)`,
//! `Σ_i T_i Sᵀ y_i = Σ_{a,b} S_ab Z_ab` with `Z_ab = Σ_i T_i e_b (y_i)_a`, which is linear in
//! the stored row. So the coefficients are `d` face columns (the face coefficients of the β = 0
//! form in R's frame, with the magnitudes `m̄_k`), `d(d−1)/2` Cayley columns (3D: 3, 2D: 1) and `d³` columns `Z_ab` over the
//! vertex numbers; per point the kernel forms `S` from the Cayley columns and combines.

use super::linalg::{cayley_vector, sym_pinv};
use super::somigliana2::Pose2;
use super::somigliana3::Pose3;
use super::step7::{centroid2, centroid3, DenseRows, Kernel, PoseCoefficients};
use crate::cage2::Cage2;
use crate::cage3::Cage3;
use crate::coords::{somigliana2, somigliana3};
use crate::kernels::kelvin::traction_factors;
use crate::layout::Precision;
use glam::{DMat2, DMat3, DVec2, DVec3};
use std::f64::consts::PI;

/// Columns of the point-rotation coefficients: `d` face (rhs) columns, the Cayley columns,
/// then `d³` columns `Z_ab` (index `rot + d·(d·a + b) + component`).
pub fn width(dim: usize) -> usize {
    dim + rotation_columns(dim) + dim * dim * dim
}

/// Number of Cayley columns: 3 in 3D, 1 in 2D.
pub fn rotation_columns(dim: usize) -> usize {
    if dim == 2 {
        1
    } else {
        3
    }
}

/// Half-angle tangent of a 2D relative angle, with the cosine clamped away from 0 as the 3D
/// Cayley vector clamps `w` (docs/math.md#half-turn-guard): a half-turn gives a large finite
/// number.
pub fn cayley_scalar(delta: f64) -> f64 {
    let h = 0.5 * super::linalg::wrap_angle(delta);
    h.sin() / h.cos().max(1e-9)
}

/// The relative rotation `S = cay⁻¹(t)` in 2D: the rotation by `2 atan t`, column-major.
pub fn rotation_of_scalar(t: f64) -> [f64; 4] {
    let d = 1.0 + t * t;
    let (c, s) = ((1.0 - t * t) / d, 2.0 * t / d);
    [c, s, -s, c]
}

/// The relative rotation `S = cay⁻¹(c)` in 3D (the rotation of quaternion `normalize(c, 1)`).
pub fn rotation_of_vector(c: DVec3) -> DMat3 {
    DMat3::from_quat(super::linalg::from_cayley_vector(c))
}

/// The point mode's magnitudes (docs/math.md#point-rotations): the global variant's balanced
/// magnitudes (`global`, the pose at β = 0) plus the increment of the stretches read from
/// the pose's stretch field (`stretch_field`): every face's tangential stretch becomes the
/// mean `λ̄` and its normal stretch gains the field's variation `v_k` times the bending
/// share of the face rotations (`bending_share`), so
/// `δ_k = m(η̄_k + v_k, λ̄) − m(η̄_k, s)` with step 5's `m` and the global variant's normal
/// stretches `η̄_k`, balanced in force and torque (`balance_increment`).
pub fn point_magnitudes2(cage: &Cage2, pose: &Pose2, global: &Pose2, nu: f64) -> Vec<f64> {
    let n = cage.len();
    let len0 = cage.lengths_of(&cage.verts);
    let n0 = cage.normals_of(&cage.verts);
    let mid: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let (a, b) = cage.edge(k);
            (0.5 * (cage.verts[a] + cage.verts[b])).to_array()
        })
        .collect();
    let arms = arms(&mid, &len0);
    let cons: Vec<[f64; 3]> = (0..n).map(|k| [n0[k].x, n0[k].y, arms[k][0] * n0[k].y - arms[k][1] * n0[k].x]).collect();
    let phi = pose.similarity.angle;
    let cay: Vec<[f64; 3]> = pose.edge_angle.iter().map(|a| [0.0, 0.0, cayley_scalar(a - phi)]).collect();
    let delta = increments(2, &arms, &len0, &pose.lambda, &cay, &global.lambda, nu);
    balance_increment(&cons, &len0, &delta, &global.balanced)
}

/// 3D [`point_magnitudes2`].
pub fn point_magnitudes3(cage: &Cage3, pose: &Pose3, global: &Pose3, nu: f64) -> Vec<f64> {
    let a0 = cage.areas_of(&cage.verts);
    let n0 = cage.normals_of(&cage.verts);
    let cen: Vec<[f64; 3]> = cage.faces.iter().map(|f| ((cage.verts[f[0]] + cage.verts[f[1]] + cage.verts[f[2]]) / 3.0).to_array()).collect();
    let arms = arms(&cen, &a0);
    let cons: Vec<[f64; 6]> = (0..a0.len())
        .map(|k| {
            let t = DVec3::from_array(arms[k]).cross(n0[k]);
            [n0[k].x, n0[k].y, n0[k].z, t.x, t.y, t.z]
        })
        .collect();
    let rel = pose.similarity.rotation.conjugate();
    let cay: Vec<[f64; 3]> = pose.face_rotation.iter().map(|q| cayley_vector(rel * *q).to_array()).collect();
    let delta = increments(3, &arms, &a0, &pose.lambda, &cay, &global.lambda, nu);
    balance_increment(&cons, &a0, &delta, &global.balanced)
}

/// The pose's stretch field: the stretch linear in position, `λ̄ + g · x̂`, closest in the
/// `w`-weighted least squares to the faces' tangential stretches `λ_k` at their centred and
/// scaled centroids `x̂_k` (`arms`, whose `w`-weighted mean is zero, so the level is the
/// weighted mean `λ̄` and `g = S⁺ Σ_k w_k (λ_k − λ̄) x̂_k` with `S = Σ_k w_k x̂_k x̂_kᵀ`).
/// Returns `λ̄` and each face's variation `g · x̂_k`, limited to the range of the data's own
/// variations `λ_j − λ̄` (which contains 0), so that no face's stretch leaves the range of
/// stretches the pose shows, whatever the cage.
pub fn stretch_field<const D: usize>(arms: &[[f64; D]], w: &[f64], lambda: &[f64]) -> (f64, Vec<f64>) {
    let (mean, g) = LinearFit::new(arms, w).fit(|k| lambda[k]);
    (mean, variations(arms, lambda, mean, g))
}

/// The variations `g · x̂_k` of the fit `(mean, g)` to `lambda`, each limited to the range of
/// the data's own variations `λ_j − λ̄` (which contains 0).
fn variations<const D: usize>(arms: &[[f64; D]], lambda: &[f64], mean: f64, g: [f64; D]) -> Vec<f64> {
    let (lo, hi) = lambda.iter().fold((0.0f64, 0.0f64), |(lo, hi), l| (lo.min(l - mean), hi.max(l - mean)));
    arms.iter().map(|x| (0..D).map(|i| g[i] * x[i]).sum::<f64>().max(lo).min(hi)).collect()
}

/// `δ_k = m(η̄_k + v_k, λ̄) − m(η̄_k, λ^g_k) = 2 [(1 + c) v_k + c (d − 1)(λ̄ − λ^g_k)]`,
/// `c = ν/(1 − 2ν)`, with the stretch field's mean `λ̄` and variations `v_k` of the pose's
/// tangential stretches `lambda` and the global variant's tangential stretches
/// `λ^g_k = s` (step 5 with 2μ = 2; η̄ cancels).
fn increments<const D: usize>(dim: usize, arms: &[[f64; D]], w: &[f64], lambda: &[f64], cay: &[[f64; 3]], global: &[f64], nu: f64) -> Vec<f64> {
    let c = nu / (1.0 - 2.0 * nu);
    let fit = LinearFit::new(arms, w);
    let (mean, g) = fit.fit(|k| lambda[k]);
    let var = variations(arms, lambda, mean, g);
    let share = share_of(&fit, mean, g, cay);
    var.iter().zip(global).map(|(v, g)| 2.0 * ((1.0 + c) * share * v + c * (dim - 1) as f64 * (mean - g))).collect()
}

/// The `w`-weighted least-squares fits `a + g · x̂` of values at the points `arms` (whose
/// weighted mean is zero): the weighted mean `a` and `g = S⁺ Σ_k w_k (values_k − a) x̂_k`,
/// `S⁺` formed once for all the fits of a pose.
struct LinearFit<'a, const D: usize> {
    arms: &'a [[f64; D]],
    w: &'a [f64],
    total: f64,
    si: [[f64; D]; D],
}

impl<'a, const D: usize> LinearFit<'a, D> {
    fn new(arms: &'a [[f64; D]], w: &'a [f64]) -> Self {
        let mut s = [[0.0; D]; D];
        for (x, wk) in arms.iter().zip(w) {
            for i in 0..D {
                for j in 0..D {
                    s[i][j] += wk * x[i] * x[j];
                }
            }
        }
        LinearFit { arms, w, total: w.iter().sum(), si: sym_pinv(s) }
    }

    /// The fit `(a, g)` of the values `value(k)` at the faces `k`.
    fn fit(&self, value: impl Fn(usize) -> f64) -> (f64, [f64; D]) {
        let mean = self.w.iter().enumerate().map(|(k, wk)| wk * value(k)).sum::<f64>() / self.total;
        let mut r = [0.0; D];
        for (k, (x, wk)) in self.arms.iter().zip(self.w).enumerate() {
            for i in 0..D {
                r[i] += wk * (value(k) - mean) * x[i];
            }
        }
        (mean, std::array::from_fn(|i| (0..D).map(|j| self.si[i][j] * r[j]).sum()))
    }
}

/// The share of the stretch field's variation that the pose's rotations confirm as bending
/// (docs/math.md#point-rotations): the rotation field linear in position fitted like the
/// stretch field to the faces' Cayley vectors `cay` relative to the global rotation
/// (2D: `(0, 0, tan(Δ_k/2))`), whose rotation vector `ω ≈ 2c` gives the stretch gradient of
/// bent fibres `g_b = λ̄ ∇ × ω` (2D: `λ̄ (∂_y ω, −∂_x ω)`); the share is the least-squares
/// factor `g · g_b / |g|²` of the stretch field's gradient `g` towards it, limited to
/// `[0, 1]`, and 0 where the field has no variation.
pub fn bending_share<const D: usize>(arms: &[[f64; D]], w: &[f64], lambda: &[f64], cay: &[[f64; 3]]) -> f64 {
    let fit = LinearFit::new(arms, w);
    let (mean, g) = fit.fit(|k| lambda[k]);
    share_of(&fit, mean, g, cay)
}

/// [`bending_share`] from the fit `(mean, g)` of the stretches.
fn share_of<const D: usize>(fit: &LinearFit<D>, mean: f64, g: [f64; D], cay: &[[f64; 3]]) -> f64 {
    // h[l][k] = ∂_k c_l.
    let h: [[f64; D]; 3] = std::array::from_fn(|l| fit.fit(|k| cay[k][l]).1);
    let curl: [f64; 3] = if D == 2 { [h[2][1], -h[2][0], 0.0] } else { [h[2][1] - h[1][2], h[0][2] - h[2][0], h[1][0] - h[0][1]] };
    let gg: f64 = g.iter().map(|x| x * x).sum();
    if gg <= 0.0 {
        return 0.0;
    }
    let dot: f64 = g.iter().zip(&curl).map(|(a, b)| a * 2.0 * mean * b).sum();
    let share = dot / gg;
    if share.is_nan() {
        0.0
    } else {
        share.clamp(0.0, 1.0)
    }
}

/// The face centroids' offsets from their `w`-weighted mean, over their weighted RMS length,
/// so that the torque rows are of the force rows' order whatever the cage's size.
fn arms<const D: usize>(cen: &[[f64; D]], w: &[f64]) -> Vec<[f64; D]> {
    let total: f64 = w.iter().sum();
    let mut mean = [0.0; D];
    for (c, &wk) in cen.iter().zip(w) {
        for i in 0..D {
            mean[i] += wk * c[i] / total;
        }
    }
    let spread = (cen.iter().zip(w).map(|(c, &wk)| wk * (0..D).map(|i| (c[i] - mean[i]).powi(2)).sum::<f64>()).sum::<f64>() / total).sqrt();
    let scale = if spread > 0.0 { 1.0 / spread } else { 0.0 };
    cen.iter().map(|c| std::array::from_fn(|i| (c[i] - mean[i]) * scale)).collect()
}

/// `m̄_k = m'_k + δ_k − C_k · G⁺ f` with `G = Σ w C Cᵀ`, `f = Σ w δ C`: the increment made the
/// closest one in the `w`-weighted norm with `Σ_k w_k δ'_k C_k = 0` for the rows
/// `C_k = (n⁰_k, x̂_k × n⁰_k)` (zero net force and torque), added to the global variant's
/// balanced magnitudes `m'`.
fn balance_increment<const K: usize>(cons: &[[f64; K]], w: &[f64], delta: &[f64], balanced: &[f64]) -> Vec<f64> {
    let mut g = [[0.0; K]; K];
    let mut f = [0.0; K];
    for (k, c) in cons.iter().enumerate() {
        for i in 0..K {
            f[i] += w[k] * delta[k] * c[i];
            for j in 0..K {
                g[i][j] += w[k] * c[i] * c[j];
            }
        }
    }
    let gi = sym_pinv(g);
    let y: [f64; K] = std::array::from_fn(|i| (0..K).map(|j| gi[i][j] * f[j]).sum());
    (0..w.len()).map(|k| balanced[k] + delta[k] - (0..K).map(|i| cons[k][i] * y[i]).sum::<f64>()).collect()
}

impl PoseCoefficients {
    /// 2D Somigliana coefficients with point rotations (β > 0): the vertex rotations and
    /// tangential stretches of `pose`, the normal stretches and directions of `global` (the
    /// same pose at β = 0).
    pub fn somigliana2_point(cage: &Cage2, def: &[DVec2], pose: &Pose2, global_pose: &Pose2, nu: f64, precision: Precision) -> PoseCoefficients {
        let nv = cage.len();
        let (c1, c2) = traction_factors(2, nu);
        let c = centroid2(def);
        let vs = somigliana2::VERTEX_STRIDE;
        let fs = somigliana2::FACE_STRIDE;
        let w = width(2);
        let mut f = DenseRows::with_width(w, vs * nv, [(vs, nv), (fs, nv)]);
        let phi = pose.similarity.angle;
        let global = DMat2::from_angle(phi);
        // Unit matrices of the stored numbers Qxx Qyy Qxy w: T_i = Σ_s x_s U_s (column-major).
        let units: [[f64; 4]; 4] = [[c1 + c2, 0.0, 0.0, c1], [c1, 0.0, 0.0, c1 + c2], [0.0, c2, c2, 0.0], [0.0, c1, -c1, 0.0]];
        let full = 2.0 * PI;
        for i in 0..nv {
            let y = global.transpose() * (def[i] - c);
            let ya = [y.x, y.y];
            let ci = cayley_scalar(pose.vertex_angle[i] - phi) / full;
            for (s, u) in units.iter().enumerate() {
                let mut vals = vec![0.0; w];
                if s < 2 {
                    vals[2] = ci;
                }
                for (a, &yv) in ya.iter().enumerate() {
                    for b in 0..2 {
                        for comp in 0..2 {
                            vals[3 + 2 * (2 * a + b) + comp] = yv * u[2 * b + comp];
                        }
                    }
                }
                f.set(vs * i + s, &vals);
            }
        }
        let kappa = 1.0 / (8.0 * PI * (1.0 - nu));
        let base = vs * nv;
        let mags = point_magnitudes2(cage, pose, global_pose, nu);
        for k in 0..nv {
            let m = mags[k];
            let t = global.transpose() * global_pose.direction[k];
            let l = t * (-kappa * (3.0 - 4.0 * nu) * m);
            let (gx, gy) = (DVec2::X * (kappa * m), DVec2::Y * (kappa * m));
            f.set(base + fs * k, &[l.x, l.y]);
            f.set(base + fs * k + 1, &[gx.x, gx.y]);
            f.set(base + fs * k + 2, &[gy.x, gy.y]);
        }
        let mut post = [0.0; 9];
        post[..4].copy_from_slice(&global.to_cols_array());
        finish(2, f, precision, [c.x, c.y, 0.0], post)
    }

    /// 3D Somigliana coefficients with point rotations (β > 0): the vertex rotations and
    /// tangential stretches of `pose`, the normal stretches and directions of `global` (the
    /// same pose at β = 0).
    pub fn somigliana3_point(cage: &Cage3, def: &[DVec3], pose: &Pose3, global_pose: &Pose3, nu: f64, precision: Precision) -> PoseCoefficients {
        let nv = cage.len();
        let nf = cage.faces.len();
        let (c1, c2) = traction_factors(3, nu);
        let c = centroid3(def);
        let vs = somigliana3::VERTEX_STRIDE;
        let fs = somigliana3::FACE_STRIDE;
        let w = width(3);
        let mut f = DenseRows::with_width(w, vs * nv, [(vs, nv), (fs, nf)]);
        let rot = pose.similarity.rotation;
        let global = DMat3::from_quat(rot);
        let gt = global.transpose();
        // Unit matrices of the stored numbers Qxx Qyy Qzz Qxy Qxz Qyz wx wy wz.
        let e = [DVec3::X, DVec3::Y, DVec3::Z];
        let outer = |a: DVec3, b: DVec3| DMat3::from_cols(a * b.x, a * b.y, a * b.z);
        let skew = |v: DVec3| DMat3::from_cols(v.cross(DVec3::X), v.cross(DVec3::Y), v.cross(DVec3::Z));
        let mut units = [DMat3::ZERO; 9];
        for a in 0..3 {
            units[a] = DMat3::IDENTITY * c1 + outer(e[a], e[a]) * c2;
            units[6 + a] = skew(e[a]) * c1;
        }
        for (p, &(a, b)) in [(0usize, 1usize), (0, 2), (1, 2)].iter().enumerate() {
            units[3 + p] = (outer(e[a], e[b]) + outer(e[b], e[a])) * c2;
        }
        let full = 4.0 * PI;
        for i in 0..nv {
            let y = (gt * (def[i] - c)).to_array();
            let ci = cayley_vector(rot.conjugate() * pose.vertex_rotation[i]) / full;
            for (s, u) in units.iter().enumerate() {
                let mut vals = vec![0.0; w];
                if s < 3 {
                    vals[3..6].copy_from_slice(&ci.to_array());
                }
                let cols = [u.x_axis.to_array(), u.y_axis.to_array(), u.z_axis.to_array()];
                for (a, &ya) in y.iter().enumerate() {
                    for (b, col) in cols.iter().enumerate() {
                        for comp in 0..3 {
                            vals[6 + 3 * (3 * a + b) + comp] = ya * col[comp];
                        }
                    }
                }
                f.set(vs * i + s, &vals);
            }
        }
        let kappa = 1.0 / (16.0 * PI * (1.0 - nu));
        let base = vs * nv;
        let mags = point_magnitudes3(cage, pose, global_pose, nu);
        for k in 0..nf {
            let m = mags[k];
            let t = gt * global_pose.direction[k];
            let a = t * (kappa * (3.0 - 4.0 * nu) * m);
            let g = [a, DVec3::X * (kappa * m), DVec3::Y * (kappa * m), DVec3::Z * (kappa * m)];
            for (j, gj) in g.iter().enumerate() {
                f.set(base + fs * k + j, &gj.to_array());
            }
        }
        finish(3, f, precision, c.to_array(), global.to_cols_array())
    }
}

fn finish(dim: usize, rows: DenseRows, precision: Precision, center: [f64; 3], post: [f64; 9]) -> PoseCoefficients {
    let row_len = rows.row_len();
    PoseCoefficients { dim, row_len, precision, solve: false, center, post, kernel: Kernel::PointRotation(rows.finish(precision)) }
}
