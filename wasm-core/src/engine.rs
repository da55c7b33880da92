//! The high-level entry points: one pose's coefficients for any method and dimension, and
//! a one-call deformation of stored coordinates.

use crate::cage::AnyCage;
use crate::deform::step7::PoseCoefficients;
use crate::deform::{somigliana2::pose2, somigliana3::pose3, Params, Rotations};
use crate::error::Error;
use crate::layout::Precision;
use crate::method::Method;
use crate::store::Coordinates;

/// Builds the coefficients of `method` for the deformed cage `deformed` (flat, `dim`
/// numbers per vertex, the rest cage's vertex order), for coordinates stored in
/// `precision`. Validates the parameters (Somigliana only) and the pose (vertex count,
/// finite coordinates). With point rotations and β > 0 the coefficients are those of
/// docs/math.md#point-rotations; at β = 0 both rotation modes are the global variant.
pub fn build_coefficients(
    cage: &AnyCage,
    method: Method,
    precision: Precision,
    deformed: &[f64],
    params: &Params,
) -> Result<PoseCoefficients, Error> {
    if method == Method::Somigliana {
        params.validate()?;
    }
    Ok(match cage {
        AnyCage::D2(c) => {
            let def = c.read_pose(deformed)?;
            match method {
                Method::Somigliana => {
                    let pose = pose2(c, &def, params);
                    if params.rotations == Rotations::Point && params.blend > 0.0 {
                        let global = pose2(c, &def, &Params { blend: 0.0, ..*params });
                        PoseCoefficients::somigliana2_point(c, &def, &pose, &global, params.nu, precision)
                    } else {
                        PoseCoefficients::somigliana2(c, &def, &pose, params.nu, params.blend > 0.0, precision)
                    }
                }
                Method::Green => PoseCoefficients::green2(c, &def, precision),
                Method::Mvc => PoseCoefficients::mvc(2, deformed, precision),
            }
        }
        AnyCage::D3(c) => {
            let def = c.read_pose(deformed)?;
            match method {
                Method::Somigliana => {
                    let pose = pose3(c, &def, params);
                    if params.rotations == Rotations::Point && params.blend > 0.0 {
                        let global = pose3(c, &def, &Params { blend: 0.0, ..*params });
                        PoseCoefficients::somigliana3_point(c, &def, &pose, &global, params.nu, precision)
                    } else {
                        PoseCoefficients::somigliana3(c, &def, &pose, params.nu, params.blend > 0.0, precision)
                    }
                }
                Method::Green => PoseCoefficients::green3(c, &def, precision),
                Method::Mvc => PoseCoefficients::mvc(3, deformed, precision),
            }
        }
    })
}

/// Deforms every point of `coords` for the deformed cage, writing `dim` numbers per point.
pub fn deform_f64(
    cage: &AnyCage,
    coords: &Coordinates,
    deformed: &[f64],
    params: &Params,
    out: &mut [f64],
) -> Result<(), Error> {
    check_output(coords, out.len())?;
    let pc = build_coefficients(cage, coords.layout.method, coords.precision(), deformed, params)?;
    coords.apply_f64(&pc, out);
    Ok(())
}

/// Checks that an output buffer fits the coordinates.
pub fn check_output(coords: &Coordinates, len: usize) -> Result<(), Error> {
    let need = coords.layout.dim * coords.count;
    if len != need {
        return Err(Error::BadArgument {
            message: format!(
                "output buffer has length {len}; {} points × {} coordinates need {need}",
                coords.count, coords.layout.dim
            ),
        });
    }
    Ok(())
}
