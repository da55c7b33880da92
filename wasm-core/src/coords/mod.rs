//! Cage coordinates: one file per method and dimension.
//!
//! Each `*_point` function evaluates the coordinates of one interior point in f64 and
//! writes them into caller-provided slices in the layout documented in its file.

pub mod green2;
pub mod green3;
pub mod lane2;
pub mod mvc2;
pub mod mvc3;
pub mod segment;
pub mod somigliana2;
pub mod somigliana3;
