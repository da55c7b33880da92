//! Closed-form 3D Somigliana coordinates of triangle cages, in the ν-free layout of
//! docs/math.md#nu-free-storage.
//!
//! # Conventions
//!
//! `x` is the interior point, `y` a point of the cage, **`r = y − x`**, `n` the outward
//! unit normal `normalize((b − a) × (c − a))` of face `(a, b, c)` (faces counter-clockwise
//! seen from outside), `φ_i` the piecewise-linear hat function of vertex `i`.
//!
//! Output layout, per point (the caller's slices are overwritten):
//! - per vertex `i`, [`VERTEX_STRIDE`] = 9 numbers `[Qxx, Qyy, Qzz, Qxy, Qxz, Qyz, wx, wy, wz]`
//!   with `Q_i = ∫ φ_i (n·r) r rᵀ / r⁵ dσ` and `w_i = ∫ φ_i (r × n) / r³ dσ`;
//! - per face `k`, [`FACE_STRIDE`] = 4 numbers `[a_k, gx, gy, gz]` with
//!   `a_k = ∫_k 1/r dσ` and `g_k = ∫_k r (r·n_k) / r³ dσ`.
//!
//! The Kelvin coordinates follow for any Poisson ratio ν without recomputation:
//! `T_i = c₁ (q_i I + W_i) + c₂ Q_i` ([`recombine`]; `q_i = tr Q_i`, `W_i v = w_i × v`) and
//! `K_k n_k = [(3 − 4ν) a_k n_k + g_k] / (16π(1 − ν))` ([`face_kn`]).
//!
//! # Derivation (docs/math.md#closed-form-in-3d, "in-plane moments" route; docs/math.md#edge-integrals)
//!
//! For one triangle write `r = h n + ρ`, `h = n·(y − x)` (constant on the face, > 0 when
//! `x` lies behind it) and `ρ` the in-plane offset from the foot `p` of `x`. A hat function
//! is affine, `φ_j = β_j + g_j·ρ` (`β_j = φ_j(p)`, `g_j = ∇φ_j`), so every output is a
//! combination of the moments `∫ ρ^α / r^(2m+1)` (|α| ≤ 3, m ≤ 2), and only these enter,
//! pre-multiplied by the power of `h` they carry in the integrands:
//!
//! - `Ω = h ∫ r⁻³` (signed solid angle, Van Oosterom–Strackee, the one `atan2`),
//! - `∫ r⁻¹ = Σ_e s_e E10_e − h Ω`, from `div(ρ/r) = 1/r + h²/r³`,
//! - `∫ ρ/r³ = −Σ_e m_e E10_e`, from `∇(1/r) = −ρ/r³`,
//! - `∫ ρρᵀ/r³ = I ∫r⁻¹ − Σ_e m_e (s_e m_e E10 + t_e E11)ᵀ`,
//! - `h³ ∫ r⁻⁵ = (h Σ_e s_e E30_e + Ω)/3`, from `div(ρ/r³) = −1/r³ + 3h²/r⁵`,
//! - `h² ∫ ρ/r⁵ = −h²/3 Σ_e m_e E30_e`,
//! - `h ∫ ρρᵀ/r⁵ = [Ω I − h Σ_e m_e (s_e m_e E30 + t_e E31)ᵀ]/3`,
//! - `h ∫ (g·ρ) ρρᵀ/r⁵ = h/3 [g G1ᵀ + G1 gᵀ − Σ_e (g·m_e) ∫_e ρρᵀ/r³ dl]`, `G1 = ∫ ρ/r³`,
//!
//! each one the in-plane divergence theorem `∫_t div f = Σ_e ∫_e f·m_e dl` applied to the
//! identity named (`m_e`, `t_e`: outward normal and direction of edge `e` in the plane,
//! `s_e = (P_e − x)·m_e`). On edge `e` with `l` the coordinate along `t_e` from the foot of
//! `x` on its line, `D² = s_e² + h²` and `r² = l² + D²`, the edge integrals
//! `E_pk = ∫ l^k r^(−p) dl` are elementary. They are evaluated without cancellation:
//! with endpoints `l_P < l_Q = l_P + L`, `z = L (l_P + l_Q) / (l_Q r_P + l_P r_Q)` when the
//! foot lies beyond an end of the edge and `z = (l_Q r_P − l_P r_Q)/D²` when it lies
//! between them; then `E30 = z/(r_P r_Q)`, `E11 = L (l_P + l_Q)/(r_P + r_Q)`,
//! `E31 = E11/(r_P r_Q)`, `E32 = E10 − D² E30` and `E10 = log1p(…)` in the branch's
//! cancellation-free form (the one logarithm per edge). No term divides by `h` or by `D`
//! except through these bounded combinations, so points near the face planes, on the
//! lines carrying edges (`D = 0`, off the segment) and near edges and vertices are stable.
//! The moments are assembled in the face's frame `(e₁, e₂, n)` and rotated to the world
//! frame once per corner.
//!
//! # References
//! - J. Chen, F. de Goes, M. Desbrun, *Somigliana Coordinates: an elasticity-derived
//!   approach for cage deformation*, SIGGRAPH 2023 Conference Proceedings.
//! - J.-M. Thiery, É. Michel, J. Chen, *Biharmonic Coordinates and their Derivatives for
//!   Triangular 3D Cages*, SIGGRAPH 2024 (Sec. 4.3: closed-form 3D Somigliana coordinates).
//! - A. van Oosterom, J. Strackee, *The solid angle of a plane triangle*, IEEE Trans.
//!   Biomed. Eng. 30(2), 1983.

mod cage;
mod edge;
mod face;
mod geometry;
mod recombination;

pub use cage::{somigliana3_point, somigliana3_point_with, somigliana3_points2_lanes, somigliana3_points2_with, Prepared};
pub use face::{face_contribution, FaceContribution};
pub use geometry::FaceGeometry;
pub use recombination::{face_kn, recombine};

/// Numbers stored per (point, cage vertex): `[Qxx, Qyy, Qzz, Qxy, Qxz, Qyz, wx, wy, wz]`.
pub const VERTEX_STRIDE: usize = 9;
/// Numbers stored per (point, cage face): `[a_k, gx, gy, gz]`.
pub const FACE_STRIDE: usize = 4;
