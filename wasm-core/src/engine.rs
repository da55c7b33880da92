//! The high-level entry points: per-frame coefficients for any method and dimension, and
//! a one-call deformation of stored coordinates.

use crate::deform::{params::check_nu, somigliana2::pose2, somigliana3::pose3, Params};
use crate::error::Error;
use crate::store::{AnyCage, Coordinates, Frame, Method};

/// Builds the per-frame coefficients of `method` for the deformed cage `deformed`
/// (flat, `dim` numbers per vertex, the rest cage's vertex order). Validates the
/// parameters (Somigliana only) and the pose (vertex count, finite coordinates).
pub fn build_frame(cage: &AnyCage, method: Method, deformed: &[f64], params: &Params) -> Result<Frame, Error> {
    if method == Method::Somigliana {
        params.validate()?;
    }
    Ok(match cage {
        AnyCage::D2(c) => {
            let def = c.read_pose(deformed)?;
            match method {
                Method::Somigliana => {
                    let pose = pose2(c, &def, params);
                    Frame::somigliana2(c, &def, &pose, params.nu, params.blend > 0.0)
                }
                Method::Green => Frame::green2(c, &def),
                Method::Mvc => Frame::mvc(2, deformed),
            }
        }
        AnyCage::D3(c) => {
            let def = c.read_pose(deformed)?;
            match method {
                Method::Somigliana => {
                    let pose = pose3(c, &def, params);
                    Frame::somigliana3(c, &def, &pose, params.nu, params.blend > 0.0)
                }
                Method::Green => Frame::green3(c, &def),
                Method::Mvc => Frame::mvc(3, deformed),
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
    let frame = build_frame(cage, coords.layout.method, deformed, params)?;
    coords.apply_f64(&frame, out);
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

/// Validates ν alone (for recombining coordinates at a given ν).
pub fn validate_nu(nu: f64) -> Result<(), Error> {
    check_nu(nu)
}
