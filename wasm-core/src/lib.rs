//! # somigliana-core
//!
//! Cage coordinates and cage deformation in 2D and 3D, in f64. The wasm-bindgen boundary
//! (the module `wasm`) is compiled only with the `wasm` feature; without it this is a plain
//! Rust library.
//!
//! | method | dimension | module | reference |
//! |---|---|---|---|
//! | Somigliana coordinates | 2D, 3D | [`coords::somigliana2`], [`coords::somigliana3`] | J. Chen, F. de Goes, M. Desbrun, *Somigliana Coordinates: an elasticity-derived approach for cage deformation*, SIGGRAPH 2023 |
//! | Green coordinates | 2D, 3D | [`coords::green2`], [`coords::green3`] | Y. Lipman, D. Levin, D. Cohen-Or, *Green Coordinates*, ACM TOG 27(3), 2008 |
//! | Mean value coordinates | 2D | [`coords::mvc2`] | M. S. Floater, *Mean value coordinates*, CAGD 20(1), 2003 |
//! | Mean value coordinates | 3D | [`coords::mvc3`] | T. Ju, S. Schaefer, J. Warren, *Mean value coordinates for closed triangular meshes*, SIGGRAPH 2005 |
//!
//! Data flow: a validated cage ([`cage::AnyCage`] of a [`cage2::Cage2`] or [`cage3::Cage3`])
//! and interior points give per-point coordinates ([`mod@precompute`] → [`store::Coordinates`],
//! f32 by default, ν-free layout of [`layout`]); a deformed cage and parameters give one
//! pose's coefficients ([`deform`] steps 1–6, then [`deform::step7`]), and each deformed
//! point is a small product of its stored row with those coefficients ([`apply`]).

// Index loops mirror the formulas (sums over vertices, faces and matrix entries); the
// iterator rewrites clippy suggests make them harder to check against the paper.
#![allow(clippy::needless_range_loop)]

pub mod apply;
pub mod cage;
pub mod cage2;
pub mod cage3;
pub mod cagegen;
pub mod codes;
pub mod coords;
pub mod deform;
pub mod engine;
pub mod error;
pub mod intersect3;
pub mod kernels;
pub mod layout;
pub mod method;
pub mod precompute;
pub mod serial;
pub mod store;
#[cfg(feature = "wasm")]
pub mod wasm;

pub use cage::AnyCage;
pub use error::{CageError, Error};
pub use layout::Precision;
pub use method::Method;
pub use precompute::{precompute, PrecomputeOptions};
