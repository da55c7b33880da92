//! Least-squares similarity `V ≈ s R V⁰ + t` between the rest and the deformed cage
//! (docs/math.md#step-1-similarity-fit; Umeyama 1991).
//!
//! Umeyama's rotation `U D Vᵀ` (with `D` fixing the sign of the determinant) is the proper
//! rotation maximizing `tr(Rᵀ C)` for the cross-covariance `C` of the centred cages; in 3D we
//! compute it with Horn's quaternion eigenvector (the same maximizer, with no SVD), in 2D in
//! closed form. Then `s = tr(Σ D)/var(V⁰) = tr(Rᵀ C)/var(V⁰)` and `t = mean(V) − s R mean(V⁰)`.

use super::linalg::jacobi_eigen;
use glam::{DMat2, DMat3, DQuat, DVec2, DVec3};

/// A 2D similarity `x ↦ s R x + t`, `R` the rotation by `angle`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Similarity2 {
    pub scale: f64,
    pub angle: f64,
    pub translation: DVec2,
}

impl Similarity2 {
    /// The rotation matrix.
    pub fn rotation(&self) -> DMat2 {
        DMat2::from_angle(self.angle)
    }
    /// Applies the similarity to a point.
    pub fn apply(&self, x: DVec2) -> DVec2 {
        self.rotation() * x * self.scale + self.translation
    }
}

/// A 3D similarity `x ↦ s R x + t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Similarity3 {
    pub scale: f64,
    pub rotation: DQuat,
    pub translation: DVec3,
}

impl Similarity3 {
    /// The rotation matrix.
    pub fn rotation_matrix(&self) -> DMat3 {
        DMat3::from_quat(self.rotation)
    }
    /// Applies the similarity to a point.
    pub fn apply(&self, x: DVec3) -> DVec3 {
        self.rotation * x * self.scale + self.translation
    }
}

/// Umeyama fit in 2D.
///
/// ```
/// use somigliana_core::deform::similarity::fit2;
/// use glam::DVec2;
/// let rest = [DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(0.0, 1.0)];
/// let moved: Vec<DVec2> = rest.iter().map(|p| glam::DMat2::from_angle(0.4) * *p * 2.0 + DVec2::new(3.0, -1.0)).collect();
/// let s = fit2(&rest, &moved);
/// assert!((s.scale - 2.0).abs() < 1e-14 && (s.angle - 0.4).abs() < 1e-14);
/// ```
pub fn fit2(rest: &[DVec2], def: &[DVec2]) -> Similarity2 {
    let n = rest.len() as f64;
    let c0 = rest.iter().copied().sum::<DVec2>() / n;
    let c1 = def.iter().copied().sum::<DVec2>() / n;
    let (mut dot, mut cross, mut var) = (0.0, 0.0, 0.0);
    for (p, q) in rest.iter().zip(def) {
        let (a, b) = (*p - c0, *q - c1);
        dot += a.dot(b);
        cross += a.perp_dot(b);
        var += a.length_squared();
    }
    let angle = cross.atan2(dot);
    let scale = (dot * dot + cross * cross).sqrt() / var;
    let translation = c1 - DMat2::from_angle(angle) * c0 * scale;
    Similarity2 { scale, angle, translation }
}

/// Umeyama fit in 3D (rotation by Horn's quaternion method).
pub fn fit3(rest: &[DVec3], def: &[DVec3]) -> Similarity3 {
    let n = rest.len() as f64;
    let c0 = rest.iter().copied().sum::<DVec3>() / n;
    let c1 = def.iter().copied().sum::<DVec3>() / n;
    let mut s = [[0.0f64; 3]; 3];
    let mut var = 0.0;
    for (p, q) in rest.iter().zip(def) {
        let (a, b) = ((*p - c0).to_array(), (*q - c1).to_array());
        for i in 0..3 {
            for j in 0..3 {
                s[i][j] += a[i] * b[j];
            }
        }
        var += (*p - c0).length_squared();
    }
    let (sxx, sxy, sxz) = (s[0][0], s[0][1], s[0][2]);
    let (syx, syy, syz) = (s[1][0], s[1][1], s[1][2]);
    let (szx, szy, szz) = (s[2][0], s[2][1], s[2][2]);
    let nmat = [
        [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
        [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
        [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
        [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
    ];
    let (vals, vecs) = jacobi_eigen(nmat);
    let mut best = 0;
    for k in 1..4 {
        if vals[k] > vals[best] {
            best = k;
        }
    }
    let rotation = DQuat::from_xyzw(vecs[1][best], vecs[2][best], vecs[3][best], vecs[0][best]).normalize();
    // tr(Rᵀ C) with C = Σ (q − c1)(p − c0)ᵀ equals the largest eigenvalue of N.
    let scale = vals[best] / var;
    let translation = c1 - rotation * c0 * scale;
    Similarity3 { scale, rotation, translation }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit3_recovers_similarity_and_is_least_squares() {
        let rest: Vec<DVec3> = (0..12)
            .map(|i| {
                let f = i as f64;
                DVec3::new((f * 1.3).sin(), (f * 0.7).cos() * 2.0, (f * 2.1).sin() + 0.1 * f)
            })
            .collect();
        let q = DQuat::from_axis_angle(DVec3::new(0.3, -1.0, 0.5).normalize(), 2.5);
        let def: Vec<DVec3> = rest.iter().map(|p| q * *p * 1.7 + DVec3::new(1.0, 2.0, -3.0)).collect();
        let s = fit3(&rest, &def);
        assert!((s.scale - 1.7).abs() < 1e-12, "scale {}", s.scale);
        assert!(s.rotation.abs_diff_eq(q, 1e-12) || s.rotation.abs_diff_eq(-q, 1e-12));
        assert!((s.translation - DVec3::new(1.0, 2.0, -3.0)).length() < 1e-12);
        // Perturbed: the fit's residual is not beaten by small perturbations of it.
        let noisy: Vec<DVec3> = def.iter().enumerate().map(|(i, p)| *p + DVec3::splat(0.05 * ((i * 7 % 5) as f64 - 2.0))).collect();
        let f = fit3(&rest, &noisy);
        let res = |sc: f64, r: DQuat, t: DVec3| -> f64 { rest.iter().zip(&noisy).map(|(p, q)| (r * *p * sc + t - *q).length_squared()).sum() };
        let base = res(f.scale, f.rotation, f.translation);
        for k in 0..6 {
            let d = DQuat::from_axis_angle([DVec3::X, DVec3::Y, DVec3::Z][k % 3], if k < 3 { 1e-3 } else { -1e-3 });
            assert!(res(f.scale, d * f.rotation, f.translation) >= base);
            assert!(res(f.scale * (1.0 + if k < 3 { 1e-3 } else { -1e-3 }), f.rotation, f.translation) >= base);
        }
    }
}
