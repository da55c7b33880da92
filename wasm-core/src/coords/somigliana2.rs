//! 2D Somigliana coordinates in closed form, in the ν-free layout of docs/math.md#nu-free-storage
//! (derivation: docs/math.md#closed-form-in-2d).
//!
//! For a point x strictly inside a counter-clockwise polygon cage, with `r = y − x` and
//! `n` the outward edge normal, the vertex coordinate of the plane-strain Kelvin state is
//! `T_i = c₁ (q_i I + W_i) + c₂ Q_i` (`c₁ = (1−2ν)/(4π(1−ν))`, `c₂ = 2/(4π(1−ν))`) with the
//! ν-independent integrals
//!
//! - `Q_i = ∫ φ_i (n·r) r rᵀ / r⁴ dσ` (symmetric; `q_i = tr Q_i`),
//! - `w_i = ∫ φ_i (r_x n_y − r_y n_x) / r² dσ`, `W_i = w_i [[0, −1], [1, 0]]`,
//!
//! and the face (edge) coordinate enters the deformation only through
//! `K_k n_k = 1/(8π(1−ν)) [ −(3−4ν) l_k n_k + g_k ]` with `l_k = ∫_k log r dσ` and
//! `g_k = ∫_k r (r·n_k)/r² dσ`.
//!
//! Writing `r = u t + h n` along an edge (see [`super::segment`]) and the hat functions as
//! `φ_a = (u₁ − u)/L`, `φ_b = (u − u₀)/L`, every integral is a combination of the
//! elementary moments `θ = ∫h/r²`, `λ = ∫u/r²`, `∫u²/r² = L − hθ`, `P₀ = ∫h³/r⁴`,
//! `P₁ = ∫h²u/r⁴`, `∫hu²/r⁴ = θ − P₀`, `∫u³/r⁴ = λ − P₁`, and `∫log r`. No quadrature.
//!
//! Storage per (point, vertex): `[Qxx, Qyy, Qxy, w]`; per (point, edge): `[l, gx, gy]`.
//! Edge k is the cage's edge k (between input vertices k and k+1), oriented by
//! [`Cage2::edge`].
//!
//! # References
//! J. Chen, F. de Goes, M. Desbrun, *Somigliana Coordinates: an elasticity-derived approach
//! for cage deformation*, SIGGRAPH 2023 Conference Proceedings.

use super::segment::SegmentMoments;
use crate::cage2::Cage2;
use crate::kernels::kelvin::traction_factors;
use glam::{DMat2, DVec2};
use std::f64::consts::PI;

/// Numbers stored per (point, vertex).
pub const VERTEX_STRIDE: usize = 4;
/// Numbers stored per (point, edge).
pub const FACE_STRIDE: usize = 3;

/// Writes the ν-free coordinates of `x` into `vert_out` (`4 × V`) and `face_out` (`3 × V`),
/// overwriting them. `x` must be strictly inside the cage (not checked here).
///
/// ```
/// use somigliana_core::{cage2::Cage2, coords::somigliana2::*};
/// use glam::DVec2;
/// let cage = Cage2::new(&[0.0, 0.0, 2.0, 0.0, 2.0, 1.0, 0.0, 1.0]).unwrap();
/// let (mut v, mut f) = (vec![0.0; 16], vec![0.0; 12]);
/// somigliana2_point(&cage, DVec2::new(0.3, 0.2), &mut v, &mut f);
/// // Partition of unity: Σ T_i = I for any ν.
/// let sum = (0..4).map(|i| recombine(&v[4 * i..4 * i + 4], 0.3)).fold(glam::DMat2::ZERO, |a, b| a + b);
/// assert!((sum - glam::DMat2::IDENTITY).abs_diff_eq(glam::DMat2::ZERO, 1e-13));
/// ```
pub fn somigliana2_point(cage: &Cage2, x: DVec2, vert_out: &mut [f64], face_out: &mut [f64]) {
    let nv = cage.len();
    assert_eq!(vert_out.len(), VERTEX_STRIDE * nv);
    assert_eq!(face_out.len(), FACE_STRIDE * nv);
    vert_out.fill(0.0);
    for k in 0..nv {
        let (ia, ib) = cage.edge(k);
        let s = SegmentMoments::new(cage.verts[ia], cage.verts[ib], x);
        let (h, u0, u1, il) = (s.h, s.u0, s.u1, 1.0 / s.len);
        let (p0, p1) = (s.p0(), s.p1());
        let p2 = s.theta - p0; // ∫ h u²/r⁴
        let p3h = h * (s.lambda - p1); // h ∫ u³/r⁴
        let m2 = s.m2();
        // Components in the edge frame (t, n), for the hats of b and a.
        let tt_b = il * (p3h - u0 * p2);
        let tt_a = il * (u1 * p2 - p3h);
        let tn_b = il * (h * p2 - u0 * p1);
        let tn_a = il * (u1 * p1 - h * p2);
        let nn_b = il * (h * p1 - u0 * p0);
        let nn_a = il * (u1 * p0 - h * p1);
        let w_b = -il * (m2 - u0 * s.lambda);
        let w_a = -il * (u1 * s.lambda - m2);
        let (t, n) = (s.t, s.n);
        let add = |out: &mut [f64], tt: f64, tn: f64, nn: f64, w: f64| {
            out[0] += tt * t.x * t.x + 2.0 * tn * t.x * n.x + nn * n.x * n.x;
            out[1] += tt * t.y * t.y + 2.0 * tn * t.y * n.y + nn * n.y * n.y;
            out[2] += tt * t.x * t.y + tn * (t.x * n.y + n.x * t.y) + nn * n.x * n.y;
            out[3] += w;
        };
        add(&mut vert_out[VERTEX_STRIDE * ia..VERTEX_STRIDE * ia + 4], tt_a, tn_a, nn_a, w_a);
        add(&mut vert_out[VERTEX_STRIDE * ib..VERTEX_STRIDE * ib + 4], tt_b, tn_b, nn_b, w_b);
        let g = t * (h * s.lambda) + n * (h * s.theta);
        face_out[FACE_STRIDE * k] = s.log_integral();
        face_out[FACE_STRIDE * k + 1] = g.x;
        face_out[FACE_STRIDE * k + 2] = g.y;
    }
}

/// The full 2×2 vertex coordinate `T_i = c₁ (q_i I + W_i) + c₂ Q_i` from its 4 stored numbers.
pub fn recombine(vert: &[f64], nu: f64) -> DMat2 {
    let (c1, c2) = traction_factors(2, nu);
    let q = vert[0] + vert[1];
    let w = vert[3];
    // Columns: (c1 q + c2 Qxx, c1 w + c2 Qxy), (−c1 w + c2 Qxy, c1 q + c2 Qyy).
    DMat2::from_cols(
        DVec2::new(c1 * q + c2 * vert[0], c1 * w + c2 * vert[2]),
        DVec2::new(-c1 * w + c2 * vert[2], c1 * q + c2 * vert[1]),
    )
}

/// `K_k n_k = 1/(8π(1−ν)) [ −(3−4ν) l_k n_k + g_k ]` from the 3 stored numbers of edge k
/// and its rest normal `n` (μ = 1).
pub fn face_kn(face: &[f64], n: DVec2, nu: f64) -> DVec2 {
    let c = 1.0 / (8.0 * PI * (1.0 - nu));
    (n * (-(3.0 - 4.0 * nu) * face[0]) + DVec2::new(face[1], face[2])) * c
}
