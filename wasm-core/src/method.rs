//! The three deformation methods, and their codes at the wasm boundary.

use crate::codes::one_of;
use crate::error::Error;

/// The deformer. The discriminant is the code that crosses the wasm boundary; the
/// TypeScript table (web/src/codes.generated.ts) is generated from [`Method::ALL`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Somigliana = 0,
    Green = 1,
    Mvc = 2,
}

impl Method {
    /// Every method, in code order.
    pub const ALL: [Method; 3] = [Method::Somigliana, Method::Green, Method::Mvc];

    /// The integer code of the wasm boundary.
    pub fn code(self) -> u32 {
        self as u32
    }

    /// From the integer code of the wasm boundary.
    pub fn from_code(c: u32) -> Result<Method, Error> {
        Method::ALL.into_iter().find(|m| m.code() == c).ok_or_else(|| Error::BadArgument {
            message: format!("unknown method code {c}; expected {}", one_of(Method::ALL.map(|m| m.code().to_string()))),
        })
    }

    /// Lower-case name, as the TypeScript `Method` spells it.
    pub fn name(self) -> &'static str {
        match self {
            Method::Somigliana => "somigliana",
            Method::Green => "green",
            Method::Mvc => "mvc",
        }
    }

    /// Is the method defined only strictly inside the cage?
    pub fn inside_only(self) -> bool {
        !matches!(self, Method::Mvc)
    }
}
