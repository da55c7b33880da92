//! Deformation parameters (docs/math.md#deformation-pipeline) with their ranges and defaults.

use crate::codes::one_of;
use crate::error::Error;

/// How the normal stretch of each face responds to the deformation
/// (docs/math.md#bulging). The discriminant is the code that crosses the wasm boundary; the
/// TypeScript table (web/src/codes.generated.ts) is generated from [`Bulging::ALL`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bulging {
    /// `η = λ`.
    None = 0,
    /// From the change of the solid angle (3D) or turning angle (2D) of the vertex normals.
    SolidAngle = 1,
    /// From the signed volume (2D: area) swept between the registered rest cage and the deformed cage.
    SweptVolume = 2,
}

impl Bulging {
    /// Every mode, in code order.
    pub const ALL: [Bulging; 3] = [Bulging::None, Bulging::SolidAngle, Bulging::SweptVolume];

    /// The integer code of the wasm boundary.
    pub fn code(self) -> u32 {
        self as u32
    }

    /// From the integer code of the wasm boundary.
    pub fn from_code(c: u32) -> Result<Bulging, Error> {
        Bulging::ALL.into_iter().find(|b| b.code() == c).ok_or_else(|| Error::BadArgument {
            message: format!("unknown bulging code {c}; expected {}", one_of(Bulging::ALL.map(|b| b.code().to_string()))),
        })
    }

    /// The name, as the TypeScript `Bulging` spells it.
    pub fn name(self) -> &'static str {
        match self {
            Bulging::None => "none",
            Bulging::SolidAngle => "solid-angle",
            Bulging::SweptVolume => "swept-volume",
        }
    }
}

/// Which rotation the vertex coordinates of a point are evaluated in
/// (docs/math.md#point-rotations). The discriminant is the code that crosses the wasm
/// boundary; the TypeScript table (web/src/codes.generated.ts) is generated from
/// [`Rotations::ALL`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rotations {
    /// The paper's scheme: every vertex term in its own vertex rotation `R_i`, then the
    /// per-point solve with `M(x) = Σ R_i T_i R_iᵀ`.
    Vertex = 0,
    /// One rotation per point, the Cayley average of the vertex rotations weighted by the
    /// point's double-layer weights; no per-point solve (`M = I`).
    Point = 1,
}

impl Rotations {
    /// Every mode, in code order.
    pub const ALL: [Rotations; 2] = [Rotations::Vertex, Rotations::Point];

    /// The integer code of the wasm boundary.
    pub fn code(self) -> u32 {
        self as u32
    }

    /// From the integer code of the wasm boundary.
    pub fn from_code(c: u32) -> Result<Rotations, Error> {
        Rotations::ALL.into_iter().find(|r| r.code() == c).ok_or_else(|| Error::BadArgument {
            message: format!("unknown rotations code {c}; expected {}", one_of(Rotations::ALL.map(|r| r.code().to_string()))),
        })
    }

    /// The name, as the TypeScript `Rotations` spells it.
    pub fn name(self) -> &'static str {
        match self {
            Rotations::Vertex => "vertex",
            Rotations::Point => "point",
        }
    }
}

/// Somigliana deformation parameters. `Params::default()` is the default of docs/math.md#deformation-pipeline:
/// ν = 0.3, blend 0 (one global rotation), swept-volume bulging with σ = 0 (no bulging),
/// the paper's vertex rotations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Poisson ratio ν ∈ [0, 0.5).
    pub nu: f64,
    /// β ∈ [0, 1]: 0 = one global rotation, 1 = fully local rotations.
    pub blend: f64,
    /// Bulging mode.
    pub bulging: Bulging,
    /// Bulging strength σ ≥ 0.
    pub sigma: f64,
    /// Where the vertex rotations act (docs/math.md#point-rotations); no effect at β = 0.
    pub rotations: Rotations,
}

impl Default for Params {
    fn default() -> Self {
        Params { nu: 0.3, blend: 0.0, bulging: Bulging::SweptVolume, sigma: 0.0, rotations: Rotations::Vertex }
    }
}

impl Params {
    /// Checks every range, naming the parameter at fault.
    ///
    /// ```
    /// use somigliana_core::deform::Params;
    /// let p = Params { nu: 0.5, ..Params::default() };
    /// assert_eq!(p.validate().unwrap_err().code(), "invalid-parameter");
    /// ```
    pub fn validate(&self) -> Result<(), Error> {
        check_nu(self.nu)?;
        if !(self.blend >= 0.0 && self.blend <= 1.0) {
            return Err(Error::InvalidParameter { name: "blend", value: self.blend, range: "[0, 1]" });
        }
        if !(self.sigma >= 0.0 && self.sigma.is_finite()) {
            return Err(Error::InvalidParameter { name: "sigma", value: self.sigma, range: "a finite number ≥ 0" });
        }
        Ok(())
    }
}

/// Checks ν ∈ [0, 0.5).
pub fn check_nu(nu: f64) -> Result<(), Error> {
    if (0.0..0.5).contains(&nu) {
        Ok(())
    } else {
        Err(Error::InvalidParameter { name: "nu", value: nu, range: "[0, 0.5)" })
    }
}
