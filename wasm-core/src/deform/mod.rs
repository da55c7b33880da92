//! The deformation pipeline (docs/math.md#deformation-pipeline): similarity fit, rotations with blend, stretches,
//! bulging, traction magnitudes, the equilibrium projection, and the per-point solve
//! (the last through one pose's coefficients, [`step7::PoseCoefficients`]).
//!
//! # References
//! J. Chen, F. de Goes, M. Desbrun, *Somigliana Coordinates: an elasticity-derived approach
//! for cage deformation*, SIGGRAPH 2023 Conference Proceedings.
//! S. Umeyama, *Least-squares estimation of transformation parameters between two point
//! patterns*, IEEE TPAMI 13(4), 1991.
//! B. K. P. Horn, *Closed-form solution of absolute orientation using unit quaternions*,
//! JOSA A 4(4), 1987.

pub mod corotation;
pub mod linalg;
pub mod params;
pub mod similarity;
pub mod somigliana2;
pub mod somigliana3;
pub mod step7;

pub use params::{Bulging, Params, Rotations};
