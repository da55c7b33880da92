//! The byte form of stored coordinates ([`crate::serial`]) at the wasm boundary.

use super::{js_err, RawCage, RawCoordinates};
use crate::serial;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl RawCoordinates {
    /// The coordinates as bytes (header, rows, checksum; `crate::serial` has the format).
    #[wasm_bindgen(js_name = toBytes)]
    pub fn to_bytes(&self) -> Vec<u8> {
        serial::to_bytes(&self.coords, &self.cage)
    }

    /// The method code of these coordinates.
    #[wasm_bindgen(getter)]
    pub fn method(&self) -> u32 {
        self.coords.layout.method.code()
    }

    /// Bytes per stored number (4: f32, 8: f64).
    #[wasm_bindgen(getter, js_name = precisionBytes)]
    pub fn precision_bytes(&self) -> u32 {
        self.coords.precision().bytes() as u32
    }
}

/// Coordinates read back from `toBytes` for `cage`; refuses other bytes with the codes
/// `bad-bytes`, `version-mismatch` and `cage-mismatch`.
#[wasm_bindgen(js_name = coordinatesFromBytes)]
pub fn coordinates_from_bytes(cage: &RawCage, bytes: &[u8]) -> Result<RawCoordinates, JsError> {
    let coords = serial::from_bytes(bytes, &cage.cage).map_err(js_err)?;
    Ok(RawCoordinates { coords, cage: cage.cage.clone() })
}

/// The format version and the library version that `toBytes` writes (and `coordinatesFromBytes`
/// requires), as `"<format>/<library>"`.
#[wasm_bindgen(js_name = coordinatesFormat)]
pub fn coordinates_format() -> String {
    format!("{}/{}", serial::FORMAT_VERSION, serial::library_version())
}
