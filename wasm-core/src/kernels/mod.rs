//! Kelvin kernels (docs/math.md#kelvin-kernels) and quadrature rules.
//!
//! Quadrature is used only as a test oracle and for exact low-degree integrals
//! (the bilinear side patches of the swept volume); the production coordinates are
//! closed forms.

pub mod gauss;
pub mod kelvin;
pub mod quad3;
