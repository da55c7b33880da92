//! # somigliana-core
//!
//! Cage coordinates and cage deformation in 2D and 3D, in f64, free of any wasm
//! binding (the binding lives in [`wasm`]).
//!
//! | method | dimension | module | reference |
//! |---|---|---|---|
//! | Somigliana coordinates | 2D, 3D | [`coords::somigliana2`], [`coords::somigliana3`] | J. Chen, F. de Goes, M. Desbrun, *Somigliana Coordinates: an elasticity-derived approach for cage deformation*, SIGGRAPH 2023 |
//! | Green coordinates | 2D, 3D | [`coords::green2`], [`coords::green3`] | Y. Lipman, D. Levin, D. Cohen-Or, *Green Coordinates*, ACM TOG 27(3), 2008 |
//! | Mean value coordinates | 2D | [`coords::mvc2`] | M. S. Floater, *Mean value coordinates*, CAGD 20(1), 2003 |
//! | Mean value coordinates | 3D | [`coords::mvc3`] | T. Ju, S. Schaefer, J. Warren, *Mean value coordinates for closed triangular meshes*, SIGGRAPH 2005 |
//!
//! Data flow: a validated cage ([`cage2::Cage2`], [`cage3::Cage3`]) and interior points give
//! per-point coordinates ([`store::Coordinates`], f32, ν-free layout of spec §3); a deformed
//! cage and parameters give per-frame coefficients ([`deform`]), and each deformed point is
//! a small dot product of its stored coordinates with those coefficients.

// Index loops mirror the formulas (sums over vertices, faces and matrix entries); the
// iterator rewrites clippy suggests make them harder to check against the paper.
#![allow(clippy::needless_range_loop)]

pub mod cage2;
pub mod cage3;
pub mod coords;
pub mod deform;
pub mod engine;
pub mod error;
pub mod kernels;
pub mod store;
pub mod wasm;

pub use error::{CageError, Error};
