//! 2D Green coordinates in closed form.
//!
//! `x = Σ_i φ_i(x) v_i + Σ_k ψ_k(x) n_k` inside the cage, with
//! `φ_i = ∫ φ_i(y) ∂G/∂n_y dσ = (1/2π) ∫ φ_i (n·r)/r² dσ` and `ψ_k = −∫_k G dσ`,
//! `G = log(r)/(2π)`, `r = y − x`. The deformation is `x̃ = Σ φ_i ṽ_i + Σ ψ_k s_k ñ_k`
//! with `s_k = L_k/L⁰_k` and `ñ_k` the deformed unit normal. `φ_i` equals the trace part
//! `q_i/(2π)` of the Somigliana coordinates (docs/math.md#coordinates).
//!
//! Storage per point: `V` numbers `φ`, then `V` numbers `ψ` (one per edge).
//!
//! # References
//! Y. Lipman, D. Levin, D. Cohen-Or, *Green Coordinates*, ACM Transactions on Graphics
//! 27(3), SIGGRAPH 2008.

use super::segment::SegmentMoments;
use crate::cage2::Cage2;
use glam::DVec2;
use std::f64::consts::PI;

/// Writes `φ` (`V` numbers) and `ψ` (`V` numbers, one per edge) of `x`, overwriting them.
///
/// ```
/// use somigliana_core::{cage2::Cage2, coords::green2::green2_point};
/// use glam::DVec2;
/// let cage = Cage2::new(&[0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0]).unwrap();
/// let (mut phi, mut psi) = (vec![0.0; 4], vec![0.0; 4]);
/// green2_point(&cage, DVec2::new(0.5, 0.5), &mut phi, &mut psi);
/// assert!(phi.iter().all(|p| (p - 0.25).abs() < 1e-14)); // symmetric point
/// ```
pub fn green2_point(cage: &Cage2, x: DVec2, phi_out: &mut [f64], psi_out: &mut [f64]) {
    let nv = cage.len();
    assert_eq!(phi_out.len(), nv);
    assert_eq!(psi_out.len(), nv);
    phi_out.fill(0.0);
    let c = 1.0 / (2.0 * PI);
    for k in 0..nv {
        let (ia, ib) = cage.edge(k);
        let s = SegmentMoments::new(cage.verts[ia], cage.verts[ib], x);
        let hl = s.h * s.lambda;
        phi_out[ia] += c * (s.u1 * s.theta - hl) / s.len;
        phi_out[ib] += c * (hl - s.u0 * s.theta) / s.len;
        psi_out[k] = -c * s.log_integral();
    }
}

/// Green's stretch factor of an edge, `s_k = L_k / L⁰_k`.
#[inline]
pub fn green2_stretch(rest: (DVec2, DVec2), deformed: (DVec2, DVec2)) -> f64 {
    (deformed.1 - deformed.0).length() / (rest.1 - rest.0).length()
}
