//! Every code that crosses the wasm boundary, defined once here in Rust: the method,
//! bulging and rotation codes ([`Method::code`], [`Bulging::code`], [`Rotations::code`])
//! and the cage error codes ([`CageError::CODES`]). scripts/build.mjs writes web/src/codes.generated.ts from
//! [`json`] (through the wasm export `boundaryCodes`), and tests/codes.test.ts fails when
//! that file no longer matches.

use crate::deform::{Bulging, Rotations};
use crate::error::CageError;
use crate::method::Method;

/// `"a, b or c"`.
pub(crate) fn one_of<const N: usize>(items: [String; N]) -> String {
    match items.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// The codes as one JSON object:
/// `{"method":{"somigliana":0,…},"bulging":{"none":0,…},"rotations":{"vertex":0,…},"cageErrors":["bad-length",…]}`.
pub fn json() -> String {
    let table = |pairs: Vec<(&str, u32)>| pairs.iter().map(|(k, v)| format!("\"{k}\":{v}")).collect::<Vec<_>>().join(",");
    let methods = table(Method::ALL.iter().map(|m| (m.name(), m.code())).collect());
    let bulging = table(Bulging::ALL.iter().map(|b| (b.name(), b.code())).collect());
    let rotations = table(Rotations::ALL.iter().map(|r| (r.name(), r.code())).collect());
    let cage: Vec<String> = CageError::CODES.iter().map(|c| format!("\"{c}\"")).collect();
    format!("{{\"method\":{{{methods}}},\"bulging\":{{{bulging}}},\"rotations\":{{{rotations}}},\"cageErrors\":[{}]}}", cage.join(","))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_and_are_unique() {
        for m in Method::ALL {
            assert_eq!(Method::from_code(m.code()), Ok(m));
        }
        for b in Bulging::ALL {
            assert_eq!(Bulging::from_code(b.code()), Ok(b));
        }
        for r in Rotations::ALL {
            assert_eq!(Rotations::from_code(r.code()), Ok(r));
        }
        assert_eq!(Rotations::from_code(2).unwrap_err().to_string(), "unknown rotations code 2; expected 0 or 1");
        assert_eq!(Method::from_code(3).unwrap_err().to_string(), "unknown method code 3; expected 0, 1 or 2");
        assert_eq!(Bulging::from_code(7).unwrap_err().to_string(), "unknown bulging code 7; expected 0, 1 or 2");
        let mut codes = CageError::CODES.to_vec();
        codes.sort();
        codes.dedup();
        assert_eq!(codes.len(), CageError::CODES.len(), "a cage error code is listed twice");
        assert!(CageError::CODES.contains(&CageError::ZeroVolume.code()));
    }

    #[test]
    fn json_lists_every_code() {
        let j = json();
        assert!(j.starts_with("{\"method\":{\"somigliana\":0,\"green\":1,\"mvc\":2},\"bulging\":{\"none\":0,\"solid-angle\":1,\"swept-volume\":2},\"rotations\":{\"vertex\":0,\"point\":1},\"cageErrors\":[\"bad-length\","), "{j}");
        assert_eq!(j.matches("\",\"").count() + 1, CageError::CODES.len(), "{j}");
        assert!(j.ends_with("\"]}"), "{j}");
    }
}
