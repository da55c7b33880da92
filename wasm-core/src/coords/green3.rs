//! 3D Green coordinates in closed form.
//!
//! For a closed triangle cage (faces counter-clockwise seen from outside, outward unit
//! normals `n_k`) and a point `x` strictly inside, Green's third identity applied to the
//! identity map gives
//!
//! `x = Σ_i φ_i(x) v_i + Σ_k ψ_k(x) n_k`, with `Σ_i φ_i(x) = 1`,
//!
//! where, with `G(y) = −1/(4π |y − x|)` and the hat function `Γ_i` of vertex `i`,
//!
//! - `φ_i(x) = ∫ Γ_i(y) ∂G/∂n_y dσ = (1/4π) Σ_{t∋i} ∫_t Γ_i(y) (n·r)/r³ dσ`,
//! - `ψ_k(x) = −∫_k G dσ = (1/4π) ∫_k 1/r dσ`, with `r = y − x`.
//!
//! Deformation (done by the caller): `x̃ = Σ φ_i ṽ_i + Σ ψ_k s_k ñ_k` with `ñ_k` the deformed
//! unit normal and `s_k = ‖F_k‖_F / √2` ([`green3_stretch`]).
//!
//! # Closed form per triangle
//! Let `h = n·(a − x)` (positive when `x` is behind the face), `Ω` the signed solid angle of
//! the triangle seen from `x` (Van Oosterom–Strackee, one `atan2`), and for each edge `e`
//! (from `P` to `Q`, length `L`) its single-layer line integral
//! `E_e = ∫_e 1/r dl = log((r_P + r_Q + L)/(r_P + r_Q − L))`, evaluated without cancellation
//! as `log(1 + L (r_P + r_Q + L) / τ)` with `τ = r_P r_Q + r_P·r_Q`, and
//! `τ = |r_P × r_Q|² / (r_P r_Q − r_P·r_Q)` when `r_P·r_Q < 0` (one logarithm per edge).
//! With `M_e = e × n` (the outward in-plane edge normal, of length `L`),
//! `σ_e = M_e·r_P` (so that the barycentric coordinate of the foot of `x` is
//! `Γ_j(x) = σ_j / 2A` for the edge `j` opposite corner `j`) and `W = Σ_e M_e E_e / L_e`
//! (= `∮ m/r dl`, the in-plane divergence theorem applied to `∇(1/r)`):
//!
//! - `∫_t 1/r dσ = Σ_e σ_e E_e / L_e − h Ω` (from `div_ρ(ρ/r) = 1/r + h²/r³`),
//! - `∫_t Γ_j (n·r)/r³ dσ = (σ_j Ω + h M_j·W) / 2A` (from `Γ_j = Γ_j(x) + g_j·ρ`,
//!   `g_j = −M_j/2A`, `∫ ρ/r³ = −W`).
//!
//! The three hat-weighted double layers sum to `Ω` exactly, so partition of unity is as
//! accurate as the solid angles. Every term stays finite for points off the cage, including
//! points above edges or vertices and points in the plane of a face outside it (`h = 0`);
//! only points on the cage itself are singular.
//!
//! # Accuracy
//! Measured by the tests (f64): partition of unity and linear reproduction (relative to the
//! cage diameter) within `2e-14` at random interior points and at `1e-2 … 1e-6` of the face
//! size from a face, and within `3e-13` at `1e-4` of the face size above edges and vertices
//! and in the planes of faces outside them; single triangles agree with brute-force
//! quadrature to `4e-11` relative. Within a distance `δ` of an edge the solid angle changes by
//! `O(1)`, and its computed value carries an error of about `1e-16 · size/δ` (the
//! sensitivity to rounding of the inputs); that is what limits the accuracy next to edges.
//!
//! # References
//! - Y. Lipman, D. Levin, D. Cohen-Or, *Green Coordinates*, ACM Transactions on Graphics
//!   27(3) (SIGGRAPH 2008).
//! - A. van Oosterom, J. Strackee, *The solid angle of a plane triangle*, IEEE Trans. Biomed.
//!   Eng. BME-30(2), 1983.

use glam::DVec3;
use std::f64::consts::PI;

const INV_4PI: f64 = 0.25 / PI;

/// `∫_e 1/r dl` over the segment from `x + rp` to `x + rq` (length `len`, distances
/// `lp = |rp|`, `lq = |rq|`), without cancellation near the segment or far from it.
#[inline(always)]
fn edge_single_layer(rp: DVec3, rq: DVec3, lp: f64, lq: f64, len: f64) -> f64 {
    let dot = rp.dot(rq);
    // τ = lp lq + rp·rq = ((lp + lq)² − L²)/2, written so that nothing cancels.
    let tau = if dot >= 0.0 { lp * lq + dot } else { rp.cross(rq).length_squared() / (lp * lq - dot) };
    (1.0 + len * (lp + lq + len) / tau).ln()
}

/// Green coordinate contributions of one triangle `(a, b, c)` (counter-clockwise seen from
/// outside) at `x`: `([φ_a, φ_b, φ_c], ψ)` with
/// `φ_j = (1/4π) ∫_t Γ_j (n·r)/r³ dσ` and `ψ = (1/4π) ∫_t 1/r dσ`.
///
/// ```
/// use glam::DVec3;
/// use somigliana_core::coords::green3::green3_triangle;
/// // Seen from far behind its centre along the normal, a triangle of area A covers a solid
/// // angle of about A/d², shared equally by its corners, and ψ ≈ A/(4π d).
/// let (a, b, c) = (DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.0), DVec3::ZERO);
/// let x = DVec3::new(1.0 / 3.0, 1.0 / 3.0, 1000.0); // in front of the face: φ < 0
/// let (phi, psi) = green3_triangle(a, b, c, x);
/// let expect = -0.5 / 1.0e6 / (4.0 * std::f64::consts::PI);
/// for p in phi { assert!((p / (expect / 3.0) - 1.0).abs() < 1e-5); }
/// assert!((psi / (0.5 / 1000.0 / (4.0 * std::f64::consts::PI)) - 1.0).abs() < 1e-5);
/// ```
#[inline]
pub fn green3_triangle(a: DVec3, b: DVec3, c: DVec3, x: DVec3) -> ([f64; 3], f64) {
    let r = [a - x, b - x, c - x];
    let l = [r[0].length(), r[1].length(), r[2].length()];
    // Edge j is opposite corner j and runs from corner j+1 to corner j+2.
    let e = [c - b, a - c, b - a];
    let nn = e[2].cross(c - a);
    let a2 = nn.length(); // twice the area
    let inv_a2 = 1.0 / a2;
    let n = nn * inv_a2;
    let h = n.dot(r[0]);
    let den = l[0] * l[1] * l[2] + r[0].dot(r[1]) * l[2] + r[1].dot(r[2]) * l[0] + r[2].dot(r[0]) * l[1];
    let omega = 2.0 * (a2 * h).atan2(den);

    let mut w = DVec3::ZERO;
    let mut single = -h * omega;
    let mut m = [DVec3::ZERO; 3];
    let mut sigma = [0.0; 3];
    for j in 0..3 {
        let (p, q) = ((j + 1) % 3, (j + 2) % 3);
        let len = e[j].length();
        let k = edge_single_layer(r[p], r[q], l[p], l[q], len) * len.recip();
        m[j] = e[j].cross(n);
        sigma[j] = m[j].dot(r[p]);
        w += m[j] * k;
        single += sigma[j] * k;
    }
    let s = INV_4PI * inv_a2;
    let phi = [
        (sigma[0] * omega + h * m[0].dot(w)) * s,
        (sigma[1] * omega + h * m[1].dot(w)) * s,
        (sigma[2] * omega + h * m[2].dot(w)) * s,
    ];
    (phi, single * INV_4PI)
}

/// Green coordinates of the point `x` for the cage `(verts, faces)`.
///
/// Layout: `phi_out[i]` is the vertex coordinate `φ_i` (`phi_out.len() == verts.len()`),
/// `psi_out[k]` the face coordinate `ψ_k` (`psi_out.len() == faces.len()`); both are
/// overwritten. Faces must be counter-clockwise seen from outside (as stored by
/// [`crate::cage3::Cage3`]). For `x` strictly inside, `Σ φ_i = 1` and
/// `x = Σ φ_i v_i + Σ ψ_k n_k`. Cost: one `atan2` per face and one logarithm per face edge.
///
/// # Panics
/// If the output slices have the wrong lengths.
///
/// ```
/// use glam::DVec3;
/// use somigliana_core::cage3::Cage3;
/// use somigliana_core::coords::green3::green3_point;
/// let pos = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
/// let tet = Cage3::new(&pos, &[0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]).unwrap();
/// let x = DVec3::new(0.2, 0.3, 0.1);
/// let (mut phi, mut psi) = (vec![0.0; 4], vec![0.0; 4]);
/// green3_point(&tet.verts, &tet.faces, x, &mut phi, &mut psi);
/// let normals = tet.normals_of(&tet.verts);
/// let mut y = DVec3::ZERO;
/// for i in 0..4 { y += phi[i] * tet.verts[i] + psi[i] * normals[i]; }
/// assert!((phi.iter().sum::<f64>() - 1.0).abs() < 1e-14);
/// assert!((y - x).length() < 1e-14);
/// ```
pub fn green3_point(verts: &[DVec3], faces: &[[usize; 3]], x: DVec3, phi_out: &mut [f64], psi_out: &mut [f64]) {
    assert_eq!(phi_out.len(), verts.len(), "green3_point: phi_out must have one entry per vertex");
    assert_eq!(psi_out.len(), faces.len(), "green3_point: psi_out must have one entry per face");
    phi_out.fill(0.0);
    for (k, f) in faces.iter().enumerate() {
        let (phi, psi) = green3_triangle(verts[f[0]], verts[f[1]], verts[f[2]], x);
        phi_out[f[0]] += phi[0];
        phi_out[f[1]] += phi[1];
        phi_out[f[2]] += phi[2];
        psi_out[k] = psi;
    }
}

/// Green coordinates' face stretch `s = ‖F‖_F / √2`, where `F` is the 2×2 tangential
/// deformation gradient mapping the `rest` triangle onto the `deformed` one: the RMS of its
/// two singular values, `√((σ₁² + σ₂²)/2)`. It is 1 for a rotation and `s` for a
/// similarity of scale `s`.
///
/// Computed frame-free from the edge Gram matrices: `‖F‖² = tr(G⁻¹ G̃)` with
/// `G = [[e₁·e₁, e₁·e₂], [e₁·e₂, e₂·e₂]]` of the rest edges `e₁ = b − a`, `e₂ = c − a`
/// (and `G̃` of the deformed ones), `det G = |e₁ × e₂|²`.
///
/// ```
/// use glam::DVec3;
/// use somigliana_core::coords::green3::green3_stretch;
/// let rest = [DVec3::ZERO, DVec3::X, DVec3::Y];
/// // A shear (1, k; 0, 1) has ‖F‖² = 2 + k².
/// let k = 0.5;
/// let sheared = [DVec3::ZERO, DVec3::X, DVec3::new(k, 1.0, 0.0)];
/// assert!((green3_stretch(rest, sheared) - (1.0 + k * k / 2.0).sqrt()).abs() < 1e-15);
/// ```
pub fn green3_stretch(rest: [DVec3; 3], deformed: [DVec3; 3]) -> f64 {
    let (e1, e2) = (rest[1] - rest[0], rest[2] - rest[0]);
    let (d1, d2) = (deformed[1] - deformed[0], deformed[2] - deformed[0]);
    let det = e1.cross(e2).length_squared();
    let f2 = (e2.dot(e2) * d1.dot(d1) - 2.0 * e1.dot(e2) * d1.dot(d2) + e1.dot(e1) * d2.dot(d2)) / det;
    (0.5 * f2).sqrt()
}
