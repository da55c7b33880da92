//! Stored coordinates as bytes, to keep them across sessions (a file, a browser's IndexedDB)
//! and read them back for the same cage without recomputing.
//!
//! Format (little-endian throughout; [`HEADER`] bytes of header, the rows, an 8-byte checksum):
//!
//! | offset | bytes | field |
//! |---|---|---|
//! | 0 | 8 | magic `SOMICOOR` |
//! | 8 | 4 | format version ([`FORMAT_VERSION`]) |
//! | 12 | 16 | library version (the crate's, UTF-8, zero-padded) |
//! | 28 | 4 | method code, dimension, bytes per number (4 or 8), 0 |
//! | 32 | 16 | cage vertices, cage faces (2D: edges), numbers per row, 0 (u32 each) |
//! | 48 | 16 | index of the first point, number of points (u64 each) |
//! | 64 | 8 | [`cage_hash`] of the cage the coordinates belong to |
//! | 72 | 8 | bytes of rows that follow |
//! | 80 | … | the rows, exactly as stored ([`crate::layout`]'s storage order) |
//! | end − 8 | 8 | [`xxh64`] of every byte before it |
//!
//! Reading checks, in order: the magic, the format version and the library version (the first 28
//! bytes keep this meaning in every version, so that a reader always says which version a buffer
//! is), the length and the checksum, then the layout, and last the cage (its shape and hash).
//! A different library version is refused even when the format is the same: the stored numbers
//! are the result of the library's arithmetic, which a later version may change.
//!
//! The checksum is XXH64 (Y. Collet's xxHash, 64-bit variant), written out here: it reads
//! 32 bytes per round in four independent multiply lanes, so that checking a buffer of hundreds
//! of megabytes costs a small fraction of recomputing it (byte-serial FNV-1a or table CRC32 are
//! several times slower per byte), and its 64 bits make an accidental match of two cages'
//! hashes negligible (CRC32's 32 bits would not, over many cached entries).

use crate::cage::AnyCage;
use crate::error::Error;
use crate::layout::{Layout, Precision};
use crate::method::Method;
use crate::store::{Coordinates, Data};

/// The leading bytes of every buffer.
pub const MAGIC: [u8; 8] = *b"SOMICOOR";
/// The version of the byte format written by [`to_bytes`].
pub const FORMAT_VERSION: u32 = 1;
/// Bytes before the rows.
pub const HEADER: usize = 80;
/// Bytes of the library version field.
const VERSION_FIELD: usize = 16;

/// The library version written into (and required of) every buffer.
pub fn library_version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

const P1: u64 = 0x9E37_79B1_85EB_CA87;
const P2: u64 = 0xC2B2_AE3D_27D4_EB4F;
const P3: u64 = 0x1656_67B1_9E37_79F9;
const P4: u64 = 0x85EB_CA77_C2B2_AE63;
const P5: u64 = 0x27D4_EB2F_1656_67C5;

fn read_u64(b: &[u8], at: usize) -> u64 {
    u64::from_le_bytes(b[at..at + 8].try_into().unwrap())
}

fn read_u32(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(b[at..at + 4].try_into().unwrap())
}

fn round(acc: u64, input: u64) -> u64 {
    acc.wrapping_add(input.wrapping_mul(P2)).rotate_left(31).wrapping_mul(P1)
}

fn merge(acc: u64, v: u64) -> u64 {
    (acc ^ round(0, v)).wrapping_mul(P1).wrapping_add(P4)
}

/// XXH64 of `data` with `seed` (the reference algorithm; the tests check its published values).
pub fn xxh64(data: &[u8], seed: u64) -> u64 {
    let len = data.len();
    let mut i = 0;
    let mut h = if len >= 32 {
        let mut v = [seed.wrapping_add(P1).wrapping_add(P2), seed.wrapping_add(P2), seed, seed.wrapping_sub(P1)];
        while i + 32 <= len {
            for (k, lane) in v.iter_mut().enumerate() {
                *lane = round(*lane, read_u64(data, i + 8 * k));
            }
            i += 32;
        }
        let mut h = v[0].rotate_left(1).wrapping_add(v[1].rotate_left(7)).wrapping_add(v[2].rotate_left(12)).wrapping_add(v[3].rotate_left(18));
        for lane in v {
            h = merge(h, lane);
        }
        h
    } else {
        seed.wrapping_add(P5)
    };
    h = h.wrapping_add(len as u64);
    while i + 8 <= len {
        h ^= round(0, read_u64(data, i));
        h = h.rotate_left(27).wrapping_mul(P1).wrapping_add(P4);
        i += 8;
    }
    if i + 4 <= len {
        h ^= (read_u32(data, i) as u64).wrapping_mul(P1);
        h = h.rotate_left(23).wrapping_mul(P2).wrapping_add(P3);
        i += 4;
    }
    for &b in &data[i..] {
        h ^= (b as u64).wrapping_mul(P5);
        h = h.rotate_left(11).wrapping_mul(P1);
    }
    h ^= h >> 33;
    h = h.wrapping_mul(P2);
    h ^= h >> 29;
    h = h.wrapping_mul(P3);
    h ^ (h >> 32)
}

/// A hash of the validated cage: its dimension, vertex positions (f64 bits) and oriented faces
/// (2D: the edges follow from the vertex order), as used.
pub fn cage_hash(cage: &AnyCage) -> u64 {
    let mut b = Vec::new();
    b.push(cage.dim() as u8);
    match cage {
        AnyCage::D2(c) => {
            for v in &c.verts {
                b.extend_from_slice(&v.x.to_le_bytes());
                b.extend_from_slice(&v.y.to_le_bytes());
            }
        }
        AnyCage::D3(c) => {
            for v in &c.verts {
                for x in v.to_array() {
                    b.extend_from_slice(&x.to_le_bytes());
                }
            }
            for f in &c.faces {
                for i in f {
                    b.extend_from_slice(&(*i as u32).to_le_bytes());
                }
            }
        }
    }
    xxh64(&b, 0)
}

/// The bytes of `coords`, which belong to `cage` (see the module docs for the format).
pub fn to_bytes(coords: &Coordinates, cage: &AnyCage) -> Vec<u8> {
    let l = coords.layout;
    let data_bytes = coords.bytes() as usize;
    let mut b = Vec::with_capacity(HEADER + data_bytes + 8);
    b.extend_from_slice(&MAGIC);
    b.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    b.extend_from_slice(&version_field());
    b.extend_from_slice(&[l.method.code() as u8, l.dim as u8, coords.precision().bytes() as u8, 0]);
    for x in [l.vertices as u32, l.faces as u32, l.row_len() as u32, 0] {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b.extend_from_slice(&(coords.start as u64).to_le_bytes());
    b.extend_from_slice(&(coords.count as u64).to_le_bytes());
    b.extend_from_slice(&cage_hash(cage).to_le_bytes());
    b.extend_from_slice(&(data_bytes as u64).to_le_bytes());
    debug_assert_eq!(b.len(), HEADER);
    match &coords.data {
        Data::F32(v) => v.iter().for_each(|x| b.extend_from_slice(&x.to_le_bytes())),
        Data::F64(v) => v.iter().for_each(|x| b.extend_from_slice(&x.to_le_bytes())),
    }
    let sum = xxh64(&b, 0);
    b.extend_from_slice(&sum.to_le_bytes());
    b
}

fn bad(message: String) -> Error {
    Error::BadBytes { message }
}

/// The library version field of this library: its version, zero-padded.
fn version_field() -> [u8; VERSION_FIELD] {
    let mut field = [0u8; VERSION_FIELD];
    let v = library_version().as_bytes();
    let n = v.len().min(VERSION_FIELD);
    field[..n].copy_from_slice(&v[..n]);
    field
}

/// The library version a buffer was written by, when its field reads as one (for messages).
fn version_of(bytes: &[u8]) -> String {
    let field = &bytes[12..12 + VERSION_FIELD];
    let end = field.iter().position(|&c| c == 0).unwrap_or(VERSION_FIELD);
    let printable = end > 0 && field[..end].iter().all(|c| c.is_ascii_graphic()) && field[end..].iter().all(|&c| c == 0);
    if printable {
        String::from_utf8_lossy(&field[..end]).into_owned()
    } else {
        "an unreadable version".to_string()
    }
}

/// Reads coordinates written by [`to_bytes`] for `cage`. Refuses, without panicking, anything
/// else: [`Error::BadBytes`] (not such a buffer, truncated, corrupted), [`Error::VersionMismatch`]
/// (another format or library version), [`Error::CageMismatch`] (written for another cage).
pub fn from_bytes(bytes: &[u8], cage: &AnyCage) -> Result<Coordinates, Error> {
    if bytes.len() < 8 || bytes[..8] != MAGIC {
        return Err(bad(format!("the {} bytes are not stored coordinates (they do not begin with the magic 'SOMICOOR')", bytes.len())));
    }
    if bytes.len() < 12 + VERSION_FIELD {
        return Err(bad(format!("the buffer is truncated: {} bytes, shorter than the {HEADER}-byte header", bytes.len())));
    }
    let format = read_u32(bytes, 8);
    if format != FORMAT_VERSION {
        return Err(Error::VersionMismatch {
            message: format!("the buffer has byte format version {format}; this library reads version {FORMAT_VERSION} (recompute the coordinates)"),
        });
    }
    if bytes[12..12 + VERSION_FIELD] != version_field() {
        return Err(Error::VersionMismatch {
            message: format!("the buffer was written by library version {}; this is version {} (recompute the coordinates)", version_of(bytes), library_version()),
        });
    }
    if bytes.len() < HEADER + 8 {
        return Err(bad(format!("the buffer is truncated: {} bytes, shorter than the {HEADER}-byte header and checksum", bytes.len())));
    }
    let data_len = read_u64(bytes, 72);
    let expected = (HEADER as u64 + 8).checked_add(data_len);
    if expected != Some(bytes.len() as u64) {
        return Err(bad(format!("the buffer is truncated or has extra bytes: {} bytes, but its header announces {} bytes of rows ({} in all)", bytes.len(), data_len, data_len.saturating_add(HEADER as u64 + 8))));
    }
    let body = bytes.len() - 8;
    if xxh64(&bytes[..body], 0) != read_u64(bytes, body) {
        return Err(bad("the buffer is corrupted: its checksum does not match its contents".into()));
    }
    // The checksum matched: what follows can only fail for a buffer made by something else.
    let (method, dim, prec, pad) = (bytes[28], bytes[29], bytes[30], bytes[31]);
    let method = Method::from_code(method as u32).map_err(|_| bad(format!("the buffer names an unknown method code {method}")))?;
    let precision = match prec {
        4 => Precision::F32,
        8 => Precision::F64,
        _ => return Err(bad(format!("the buffer has {prec} bytes per number; expected 4 or 8"))),
    };
    if !(dim == 2 || dim == 3) || pad != 0 || read_u32(bytes, 44) != 0 {
        return Err(bad(format!("the buffer's layout is invalid (dimension {dim})")));
    }
    let (vertices, faces, row_len) = (read_u32(bytes, 32) as usize, read_u32(bytes, 36) as usize, read_u32(bytes, 40) as u64);
    let (start, count) = (read_u64(bytes, 48), read_u64(bytes, 56));
    let layout = Layout { dim: dim as usize, method, vertices, faces };
    if layout.row_len() as u64 != row_len {
        return Err(bad(format!("the buffer's rows have {row_len} numbers; {} with {vertices} vertices and {faces} faces", layout.row_len())));
    }
    if count.checked_mul(row_len).and_then(|n| n.checked_mul(precision.bytes())) != Some(data_len) || start.checked_add(count).is_none_or(|e| e > u32::MAX as u64) {
        return Err(bad(format!("the buffer's {data_len} bytes of rows do not hold {count} points of {row_len} numbers")));
    }
    let mine = Layout::new(cage, method);
    if (mine.dim, mine.vertices, mine.faces) != (layout.dim, vertices, faces) {
        return Err(Error::CageMismatch {
            message: format!(
                "the coordinates are for a {dim}D cage of {vertices} vertices and {faces} faces; this cage is {}D with {} vertices and {} faces",
                mine.dim, mine.vertices, mine.faces
            ),
        });
    }
    if read_u64(bytes, 64) != cage_hash(cage) {
        return Err(Error::CageMismatch { message: "the coordinates are for another cage (same size, other positions or faces)".into() });
    }
    let rows = &bytes[HEADER..body];
    let data = match precision {
        Precision::F32 => Data::F32(rows.chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect()),
        Precision::F64 => Data::F64(rows.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect()),
    };
    Ok(Coordinates { layout, start: start as usize, count: count as usize, data })
}

#[cfg(test)]
mod tests {
    use super::xxh64;

    #[test]
    fn xxh64_matches_the_reference_values() {
        // Published XXH64 values (seed 0) of the empty string, "a" and "abc".
        assert_eq!(xxh64(b"", 0), 0xEF46_DB37_51D8_E999);
        assert_eq!(xxh64(b"a", 0), 0xD24E_C4F1_A98C_6E5B);
        assert_eq!(xxh64(b"abc", 0), 0x44BC_2CF5_AD77_0999);
        // Longer inputs (the four-lane rounds, then 8-, 4- and 1-byte tails), checked against
        // the reference implementation (the Python xxhash package).
        assert_eq!(xxh64(b"Nobody inspects the spammish repetition", 0), 0xFBCE_A83C_8A37_8BF1);
        assert_eq!(xxh64(&(0..100u8).collect::<Vec<_>>(), 0), 0x6AC1_E580_3216_6597);
        assert_eq!(xxh64(&(0..64u8).collect::<Vec<_>>(), 7), 0x3C65_D180_9A38_A9BF);
    }
}
