//! Step 7 per point: the deformed points of stored rows and one pose's coefficients
//! ([`crate::deform::step7::PoseCoefficients`]; docs/math.md#step-7-per-point).
//!
//! - [`dense`]: one dot product of the row with each coefficient column, in storage order
//!   (every method, dimension and precision);
//! - [`somigliana3`]: the two structured 3D Somigliana kernels for f32 storage;
//! - [`corotation`]: Somigliana with point rotations (docs/math.md#point-rotations);
//! - [`lanes`]: the 4-lane f32 vectors both are written with.
//!
//! Each point's outputs are summed in f64; the deformed cage's centroid is added back at the
//! end (`finish_point`), which keeps translations exact whatever the storage precision.

pub mod corotation;
pub mod dense;
pub mod lanes;
pub mod somigliana3;

use crate::deform::step7::PoseCoefficients;
use glam::{DMat2, DMat3, DVec2, DVec3};

/// Output element type of [`crate::store::Coordinates::apply_f64`] /
/// [`crate::store::Coordinates::apply_f32`].
pub trait OutScalar: Copy {
    fn from_f64(x: f64) -> Self;
}
impl OutScalar for f32 {
    fn from_f64(x: f64) -> Self {
        x as f32
    }
}
impl OutScalar for f64 {
    fn from_f64(x: f64) -> Self {
        x
    }
}

/// One point's deformed position from its outputs `acc` (the `dim` columns, then with the
/// per-point solve the `d×d` matrix `M` column-major): `M⁻¹ rhs` or `post · y`, plus the
/// deformed cage's centroid.
pub(crate) fn finish_point<O: OutScalar>(acc: &[f64], pc: &PoseCoefficients, out: &mut [O]) {
    let d = pc.dim;
    let mut x = [0.0f64; 3];
    if pc.solve {
        if d == 2 {
            let m = DMat2::from_cols_slice(&acc[2..6]);
            let rhs = DVec2::new(acc[0], acc[1]);
            let det = m.determinant();
            let p = if det.abs() > 1e-12 { m.inverse() * rhs } else { rhs };
            x[0] = p.x;
            x[1] = p.y;
        } else {
            let m = DMat3::from_cols_slice(&acc[3..12]);
            let rhs = DVec3::new(acc[0], acc[1], acc[2]);
            let det = m.determinant();
            let p = if det.abs() > 1e-12 { m.inverse() * rhs } else { rhs };
            x = p.to_array();
        }
    } else {
        // x = post · y (post column-major d×d).
        for (r, xr) in x.iter_mut().enumerate().take(d) {
            *xr = (0..d).map(|c| pc.post[c * d + r] * acc[c]).sum();
        }
    }
    for k in 0..d {
        out[k] = O::from_f64(x[k] + pc.center[k]);
    }
}
