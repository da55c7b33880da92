//! Small dense linear algebra: symmetric eigen-decomposition (cyclic Jacobi), a
//! symmetric pseudo-inverse, and rotation helpers (Cayley-space blending through unit
//! quaternions).

use glam::{DMat3, DQuat, DVec3};

/// Eigen-decomposition of a symmetric `N×N` matrix by cyclic Jacobi rotations.
/// Returns `(eigenvalues, eigenvectors)`, eigenvector `j` in column `j` (`vecs[i][j]`).
pub fn jacobi_eigen<const N: usize>(mut a: [[f64; N]; N]) -> ([f64; N], [[f64; N]; N]) {
    let mut v = [[0.0; N]; N];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _sweep in 0..64 {
        let mut off = 0.0;
        let mut diag = 0.0;
        for i in 0..N {
            diag += a[i][i] * a[i][i];
            for j in (i + 1)..N {
                off += a[i][j] * a[i][j];
            }
        }
        if off <= 1e-30 * diag.max(f64::MIN_POSITIVE) || off == 0.0 {
            break;
        }
        for p in 0..N {
            for q in (p + 1)..N {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..N {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..N {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for row in v.iter_mut() {
                    let (vkp, vkq) = (row[p], row[q]);
                    row[p] = c * vkp - s * vkq;
                    row[q] = s * vkp + c * vkq;
                }
            }
        }
    }
    let mut vals = [0.0; N];
    for i in 0..N {
        vals[i] = a[i][i];
    }
    (vals, v)
}

/// Moore–Penrose pseudo-inverse of a symmetric positive semi-definite `N×N` matrix:
/// eigenvalues below `1e-12 ×` the largest are treated as zero.
pub fn sym_pinv<const N: usize>(a: [[f64; N]; N]) -> [[f64; N]; N] {
    let (vals, vecs) = jacobi_eigen(a);
    let top = vals.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut out = [[0.0; N]; N];
    for k in 0..N {
        if vals[k].abs() <= 1e-12 * top || top == 0.0 {
            continue;
        }
        let inv = 1.0 / vals[k];
        for i in 0..N {
            for j in 0..N {
                out[i][j] += vecs[i][k] * inv * vecs[j][k];
            }
        }
    }
    out
}

/// Unit quaternion of a rotation matrix, with `w ≥ 0` (the representative whose Cayley
/// vector `xyz / w` is finite whenever the angle is below 180°).
pub fn quat_w_positive(m: DMat3) -> DQuat {
    let q = DQuat::from_mat3(&m).normalize();
    if q.w < 0.0 {
        -q
    } else {
        q
    }
}

/// Blend in Cayley space: the rotation `cay(β · cay(Q))` for the rotation of unit
/// quaternion `q`. `cay(Q)` is the skew matrix of the vector `tan(θ/2) · axis = xyz / w`
/// (up to a fixed linear map), so the blended rotation has quaternion `∝ (w, β·xyz)`,
/// computed without the division: finite even at 180°, where the Cayley map is singular
/// (docs/math.md#half-turn-guard). At exactly 180° any β > 0 gives the full rotation.
pub fn cayley_blend(q: DQuat, beta: f64) -> DQuat {
    let q = if q.w < 0.0 { -q } else { q };
    if beta == 0.0 {
        return DQuat::IDENTITY;
    }
    DQuat::from_xyzw(beta * q.x, beta * q.y, beta * q.z, q.w).normalize()
}

/// The Cayley vector `xyz / w` of a rotation (`w ≥ 0`), with `w` clamped away from 0
/// so that a relative rotation of 180° gives a large finite vector instead of NaN.
pub fn cayley_vector(q: DQuat) -> DVec3 {
    let q = if q.w < 0.0 { -q } else { q };
    DVec3::new(q.x, q.y, q.z) / q.w.max(1e-9)
}

/// The rotation whose Cayley vector is `v` (inverse of [`cayley_vector`]).
pub fn from_cayley_vector(v: DVec3) -> DQuat {
    DQuat::from_xyzw(v.x, v.y, v.z, 1.0).normalize()
}

/// 2D analogue of [`cayley_blend`]: the angle of `cay(β · cay(rot(φ)))`,
/// i.e. `2 atan(β tan(φ/2))`, finite for every φ (φ wrapped to (−π, π]).
pub fn cayley_blend_angle(phi: f64, beta: f64) -> f64 {
    let half = 0.5 * wrap_angle(phi);
    2.0 * (beta * half.sin()).atan2(half.cos())
}

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut r = a % two_pi;
    if r > std::f64::consts::PI {
        r -= two_pi;
    } else if r <= -std::f64::consts::PI {
        r += two_pi;
    }
    r
}

/// The rotation taking unit vector `a` to unit vector `b` in 2D, as an angle.
#[inline]
pub fn angle_between2(a: glam::DVec2, b: glam::DVec2) -> f64 {
    a.perp_dot(b).atan2(a.dot(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_reconstructs_symmetric_matrix() {
        let a = [[4.0, 1.0, -2.0, 0.5], [1.0, 3.0, 0.0, 1.0], [-2.0, 0.0, 5.0, -1.0], [0.5, 1.0, -1.0, 2.0]];
        let (vals, vecs) = jacobi_eigen(a);
        for i in 0..4 {
            for j in 0..4 {
                let r: f64 = (0..4).map(|k| vecs[i][k] * vals[k] * vecs[j][k]).sum();
                assert!((r - a[i][j]).abs() < 1e-12, "entry {i},{j}: {r} vs {}", a[i][j]);
            }
        }
    }

    #[test]
    fn cayley_blend_scales_half_angle_tangent() {
        let q = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 2.0).normalize(), 1.2);
        let b = cayley_blend(q, 0.5);
        let (axis, angle) = b.to_axis_angle();
        assert!(((angle / 2.0).tan() - 0.5 * (0.6f64).tan()).abs() < 1e-13);
        assert!((axis - DVec3::new(1.0, 2.0, 2.0).normalize()).length() < 1e-12);
        // 180°: finite, and β = 1 keeps the rotation.
        let flip = DQuat::from_axis_angle(DVec3::Z, std::f64::consts::PI);
        assert!(cayley_blend(flip, 0.3).is_finite());
        assert!(cayley_blend(flip, 1.0).abs_diff_eq(flip, 1e-12) || cayley_blend(flip, 1.0).abs_diff_eq(-flip, 1e-12));
        assert!((cayley_blend_angle(std::f64::consts::PI, 0.0)).abs() < 1e-15);
        assert!((cayley_blend_angle(1.0, 0.5) - 2.0 * (0.5 * (0.5f64).tan()).atan()).abs() < 1e-15);
    }
}
