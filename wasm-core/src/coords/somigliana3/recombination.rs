//! The Kelvin coordinates for a Poisson ratio ν from the ν-free stored numbers
//! (docs/math.md#nu-free-storage).

use crate::kernels::kelvin::traction_factors;
use glam::{DMat3, DVec3};
use std::f64::consts::PI;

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
