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
//! `m̄_k` balanced magnitudes from the pose's tangential stretches `λ_k` (step 4 at β) and the
//! global variant's normal stretches `η̄_k` (step 4 and bulging at β = 0), with no
//! per-point solve (`Σ_i P T_i Pᵀ = I`). With `P = R S` and `y_i = Rᵀ(ṽ_i − c)`,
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

/// The point mode's magnitudes (docs/math.md#point-rotations): step 5 with the tangential
/// stretches of `pose` (at β) and the normal stretches of `global` (at β = 0, with its
/// bulging), balanced as in step 6 along the global variant's directions `R n⁰_k`.
pub fn point_magnitudes2(cage: &Cage2, pose: &Pose2, global: &Pose2, nu: f64) -> Vec<f64> {
    let rest_len = cage.lengths_of(&cage.verts);
    let m: Vec<f64> = (0..cage.len()).map(|k| 2.0 * (global.eta[k] + nu / (1.0 - 2.0 * nu) * (global.eta[k] + pose.lambda[k]))).collect();
    let mut g = [[0.0; 2]; 2];
    let mut f = DVec2::ZERO;
    for (k, &t) in global.direction.iter().enumerate() {
        let a = rest_len[k];
        f += t * (a * m[k]);
        g[0][0] += a * t.x * t.x;
        g[0][1] += a * t.x * t.y;
        g[1][1] += a * t.y * t.y;
    }
    g[1][0] = g[0][1];
    let gi = sym_pinv(g);
    let corr = DVec2::new(gi[0][0] * f.x + gi[0][1] * f.y, gi[1][0] * f.x + gi[1][1] * f.y);
    global.direction.iter().zip(&m).map(|(t, mk)| mk - t.dot(corr)).collect()
}

/// 3D [`point_magnitudes2`]: `m_k = 2(η̄_k + ν/(1 − 2ν)(η̄_k + 2λ_k))`, balanced.
pub fn point_magnitudes3(cage: &Cage3, pose: &Pose3, global: &Pose3, nu: f64) -> Vec<f64> {
    let a0 = cage.areas_of(&cage.verts);
    let m: Vec<f64> = (0..cage.faces.len()).map(|k| 2.0 * (global.eta[k] + nu / (1.0 - 2.0 * nu) * (global.eta[k] + 2.0 * pose.lambda[k]))).collect();
    let mut g = [[0.0; 3]; 3];
    let mut f = DVec3::ZERO;
    for (k, t) in global.direction.iter().enumerate() {
        f += *t * (a0[k] * m[k]);
        let ta = t.to_array();
        for i in 0..3 {
            for j in 0..3 {
                g[i][j] += a0[k] * ta[i] * ta[j];
            }
        }
    }
    let gi = sym_pinv(g);
    let fa = f.to_array();
    let corr = DVec3::from_array([0, 1, 2].map(|i| gi[i][0] * fa[0] + gi[i][1] * fa[1] + gi[i][2] * fa[2]));
    global.direction.iter().zip(&m).map(|(t, mk)| mk - t.dot(corr)).collect()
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
