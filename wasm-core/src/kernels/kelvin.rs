//! The Kelvin state: displacement and traction kernels of linear elasticity (docs/math.md#kelvin-kernels),
//! evaluated pointwise. Used by the quadrature oracles in the tests; the production
//! coordinates never call these (they use the ν-free closed forms).
//!
//! Conventions: `r = y − x` (boundary point minus interior point), `n` the outward unit
//! normal at `y`, shear modulus μ = 1. The traction kernel's sign makes the vertex
//! coordinates a partition of unity inside the cage.
//!
//! # References
//! J. Chen, F. de Goes, M. Desbrun, *Somigliana Coordinates: an elasticity-derived approach
//! for cage deformation*, SIGGRAPH 2023 Conference Proceedings.

use glam::{DMat2, DMat3, DVec2, DVec3};
use std::f64::consts::PI;

/// 3D displacement kernel `K(r) = 1/(16πμ(1−ν)) [ (3−4ν)/r I + r rᵀ/r³ ]`.
pub fn displacement3(r: DVec3, nu: f64) -> DMat3 {
    let l = r.length();
    let c = 1.0 / (16.0 * PI * (1.0 - nu));
    let rr = DMat3::from_cols(r * r.x, r * r.y, r * r.z);
    (DMat3::IDENTITY * ((3.0 - 4.0 * nu) / l) + rr * (1.0 / (l * l * l))) * c
}

/// 3D traction kernel `T(r, n)` (docs/math.md#kelvin-kernels).
pub fn traction3(r: DVec3, n: DVec3, nu: f64) -> DMat3 {
    let l = r.length();
    let nr = n.dot(r);
    let c1 = (1.0 - 2.0 * nu) / (8.0 * PI * (1.0 - nu) * l * l * l);
    let c2 = 3.0 / (8.0 * PI * (1.0 - nu)) * nr / l.powi(5);
    // n rᵀ − r nᵀ: column j is n r_j − r n_j.
    let anti = DMat3::from_cols(n * r.x - r * n.x, n * r.y - r * n.y, n * r.z - r * n.z);
    let rr = DMat3::from_cols(r * r.x, r * r.y, r * r.z);
    (DMat3::IDENTITY * nr + anti) * c1 + rr * c2
}

/// 2D (plane strain) displacement kernel `K(r) = 1/(8πμ(1−ν)) [ −(3−4ν) log r I + r rᵀ/r² ]`.
pub fn displacement2(r: DVec2, nu: f64) -> DMat2 {
    let l2 = r.length_squared();
    let c = 1.0 / (8.0 * PI * (1.0 - nu));
    let rr = DMat2::from_cols(r * r.x, r * r.y);
    (DMat2::IDENTITY * (-(3.0 - 4.0 * nu) * 0.5 * l2.ln()) + rr * (1.0 / l2)) * c
}

/// 2D traction kernel `T(r, n)` (docs/math.md#kelvin-kernels).
pub fn traction2(r: DVec2, n: DVec2, nu: f64) -> DMat2 {
    let l2 = r.length_squared();
    let nr = n.dot(r);
    let c1 = (1.0 - 2.0 * nu) / (4.0 * PI * (1.0 - nu) * l2);
    let c2 = 2.0 / (4.0 * PI * (1.0 - nu)) * nr / (l2 * l2);
    let anti = DMat2::from_cols(n * r.x - r * n.x, n * r.y - r * n.y);
    let rr = DMat2::from_cols(r * r.x, r * r.y);
    (DMat2::IDENTITY * nr + anti) * c1 + rr * c2
}

/// `c₁, c₂` of the ν-free recombination `T_i = c₁ (q_i I + W_i) + c₂ Q_i` (docs/math.md#nu-free-storage).
pub fn traction_factors(dim: usize, nu: f64) -> (f64, f64) {
    if dim == 3 {
        ((1.0 - 2.0 * nu) / (8.0 * PI * (1.0 - nu)), 3.0 / (8.0 * PI * (1.0 - nu)))
    } else {
        ((1.0 - 2.0 * nu) / (4.0 * PI * (1.0 - nu)), 2.0 / (4.0 * PI * (1.0 - nu)))
    }
}

/// Rest traction magnitude `c_d = 2μ(1 + dν/(1−2ν))` of the identity map (docs/math.md#nu-free-storage).
pub fn rest_traction(dim: usize, nu: f64) -> f64 {
    2.0 * (1.0 + dim as f64 * nu / (1.0 - 2.0 * nu))
}
