//! Typed errors of the engine.
//!
//! Every fallible entry point returns [`Error`]; the wasm boundary turns it into a
//! JavaScript error whose `code` is [`Error::code`] and whose message is the
//! [`std::fmt::Display`] text, which always names the element at fault.

use std::fmt;

/// What is wrong with a cage. Indices are 0-based, as in the flat input arrays.
#[derive(Debug, Clone, PartialEq)]
pub enum CageError {
    /// The flat coordinate array's length is not a multiple of the dimension, or the
    /// face index array's length is not a multiple of 3.
    BadLength { what: &'static str, len: usize, multiple: usize },
    /// A 2D cage needs at least 3 vertices, a 3D cage at least 4 vertices and 4 faces.
    TooFewVertices { count: usize, min: usize },
    /// 3D: fewer than 4 faces.
    TooFewFaces { count: usize },
    /// A coordinate is NaN or infinite.
    NonFinite { vertex: usize },
    /// 2D: an edge of (numerically) zero length.
    ZeroLengthEdge { a: usize, b: usize },
    /// 2D: two non-adjacent edges intersect (or adjacent edges overlap).
    SelfIntersection { edge_a: (usize, usize), edge_b: (usize, usize) },
    /// 3D: a face refers to a vertex that does not exist.
    IndexOutOfRange { face: usize, index: u64, vertex_count: usize },
    /// 3D: a face uses the same vertex twice, or has zero area.
    DegenerateFace { face: usize },
    /// 3D: edges used by one face only (the cage is not closed). Lists up to 8.
    OpenEdges { edges: Vec<(usize, usize)>, count: usize },
    /// 3D: an edge shared by more than two faces.
    NonManifoldEdge { a: usize, b: usize, faces: usize },
    /// 3D: two neighbouring faces traverse their shared edge in the same direction.
    InconsistentOrientation { face_a: usize, face_b: usize },
    /// 3D: two vertices at the same position.
    DuplicateVertex { a: usize, b: usize },
    /// 3D: a vertex used by no face.
    UnusedVertex { vertex: usize },
    /// 3D: faces that cross, touch, or (neighbours) fold onto each other. Lists up to 8 pairs.
    FacesIntersect { pairs: Vec<(usize, usize)>, count: usize },
    /// 3D: the cage encloses no volume (or is not a single closed surface).
    ZeroVolume,
    /// A deformed cage must have the rest cage's vertex count.
    VertexCountMismatch { expected: usize, got: usize },
}

/// Defines [`CageError::code`] and [`CageError::CODES`] from one table, so that the list
/// the TypeScript codes are generated from (crate::codes) cannot miss one: the match is
/// exhaustive.
macro_rules! cage_codes {
    ($($($variant:ident)|+ => $code:literal,)*) => {
        impl CageError {
            /// Every code [`CageError::code`] returns, once each, in declaration order.
            pub const CODES: &'static [&'static str] = &[$($code),*];

            /// Stable machine-readable code, the TypeScript `CageError.code`.
            pub fn code(&self) -> &'static str {
                match self {
                    $($(CageError::$variant { .. })|+ => $code,)*
                }
            }
        }
    };
}

cage_codes! {
    BadLength => "bad-length",
    TooFewVertices => "too-few-vertices",
    TooFewFaces => "too-few-faces",
    NonFinite => "non-finite",
    ZeroLengthEdge => "zero-length-edge",
    SelfIntersection | FacesIntersect => "self-intersection",
    IndexOutOfRange => "index-out-of-range",
    DegenerateFace => "degenerate-face",
    OpenEdges => "open-edges",
    NonManifoldEdge => "non-manifold-edge",
    InconsistentOrientation => "inconsistent-orientation",
    DuplicateVertex => "duplicate-vertex",
    UnusedVertex => "unused-vertex",
    ZeroVolume => "zero-volume",
    VertexCountMismatch => "vertex-count-mismatch",
}

impl fmt::Display for CageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CageError::BadLength { what, len, multiple } => {
                write!(f, "{what} has length {len}, which is not a multiple of {multiple}")
            }
            CageError::TooFewVertices { count, min } => {
                write!(f, "cage has {count} vertices; at least {min} are needed")
            }
            CageError::TooFewFaces { count } => {
                write!(f, "cage has {count} faces; a closed triangle cage needs at least 4")
            }
            CageError::NonFinite { vertex } => {
                write!(f, "cage vertex {vertex} has a non-finite coordinate (NaN or infinity)")
            }
            CageError::ZeroLengthEdge { a, b } => write!(f, "cage edge {a}–{b} has zero length"),
            CageError::SelfIntersection { edge_a, edge_b } => write!(
                f,
                "cage edges {}–{} and {}–{} intersect (the polygon is not simple)",
                edge_a.0, edge_a.1, edge_b.0, edge_b.1
            ),
            CageError::IndexOutOfRange { face, index, vertex_count } => write!(
                f,
                "cage face {face} refers to vertex {index}, but the cage has {vertex_count} vertices"
            ),
            CageError::DegenerateFace { face } => {
                write!(f, "cage face {face} is degenerate (repeated vertex or zero area)")
            }
            CageError::OpenEdges { edges, count } => {
                let list: Vec<String> = edges.iter().map(|(a, b)| format!("{a}–{b}")).collect();
                write!(
                    f,
                    "cage is not closed: {count} edge(s) belong to a single face ({}{})",
                    list.join(", "),
                    if *count > edges.len() { ", …" } else { "" }
                )
            }
            CageError::NonManifoldEdge { a, b, faces } => {
                write!(f, "cage edge {a}–{b} is shared by {faces} faces (non-manifold)")
            }
            CageError::InconsistentOrientation { face_a, face_b } => write!(
                f,
                "cage faces {face_a} and {face_b} have inconsistent orientation across their shared edge"
            ),
            CageError::DuplicateVertex { a, b } => {
                write!(f, "cage vertices {a} and {b} are at the same position")
            }
            CageError::UnusedVertex { vertex } => {
                write!(f, "cage vertex {vertex} is not used by any face")
            }
            CageError::FacesIntersect { pairs, count } => {
                let list: Vec<String> = pairs.iter().map(|(a, b)| format!("{a} and {b}")).collect();
                write!(
                    f,
                    "cage faces intersect: {count} pair(s) of faces cross, touch or fold onto each other (faces {}{})",
                    list.join(", "),
                    if *count > pairs.len() { ", …" } else { "" }
                )
            }
            CageError::ZeroVolume => write!(f, "cage encloses no volume"),
            CageError::VertexCountMismatch { expected, got } => write!(
                f,
                "deformed cage has {got} vertices; the rest cage has {expected}"
            ),
        }
    }
}

impl std::error::Error for CageError {}

/// Any failure of the engine.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// The cage (rest or deformed) is invalid.
    Cage(CageError),
    /// Points outside (or on) the cage given to a method that is defined only inside.
    PointsOutside { count: usize, total: usize, first: Vec<usize> },
    /// A point has a NaN or infinite coordinate, or the point array has a bad length.
    BadPoints { message: String },
    /// A parameter out of its range.
    InvalidParameter { name: &'static str, value: f64, range: &'static str },
    /// The coordinates would need more memory than allowed.
    MemoryLimit { estimate: u64, limit: u64 },
    /// The caller cancelled the computation.
    Cancelled,
    /// A buffer passed in has the wrong length, or an unknown option was given.
    BadArgument { message: String },
    /// Bytes that are not stored coordinates, or truncated or corrupted ones ([`crate::serial`]).
    BadBytes { message: String },
    /// Stored coordinates of another byte format or library version ([`crate::serial`]).
    VersionMismatch { message: String },
    /// Stored coordinates of another cage ([`crate::serial`]).
    CageMismatch { message: String },
}

impl Error {
    /// Stable machine-readable code (cage errors use their own codes).
    pub fn code(&self) -> &'static str {
        match self {
            Error::Cage(c) => c.code(),
            Error::PointsOutside { .. } => "points-outside",
            Error::BadPoints { .. } => "bad-points",
            Error::InvalidParameter { .. } => "invalid-parameter",
            Error::MemoryLimit { .. } => "memory-limit",
            Error::Cancelled => "cancelled",
            Error::BadArgument { .. } => "bad-argument",
            Error::BadBytes { .. } => "bad-bytes",
            Error::VersionMismatch { .. } => "version-mismatch",
            Error::CageMismatch { .. } => "cage-mismatch",
        }
    }
}

/// Formats a byte count as MB with one decimal.
pub fn format_mb(bytes: u64) -> String {
    format!("{:.1} MB", bytes as f64 / 1.0e6)
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Cage(c) => c.fmt(f),
            Error::PointsOutside { count, total, first } => {
                let list: Vec<String> = first.iter().map(|i| i.to_string()).collect();
                write!(
                    f,
                    "{count} of {total} points lie outside or on the cage (first: {}{}); \
                     this method is defined only strictly inside the cage",
                    list.join(", "),
                    if *count > first.len() { ", …" } else { "" }
                )
            }
            Error::BadPoints { message } => f.write_str(message),
            Error::InvalidParameter { name, value, range } => {
                write!(f, "parameter {name} = {value} is out of range; expected {range}")
            }
            Error::MemoryLimit { estimate, limit } => write!(
                f,
                "the coordinates would need about {} but the memory limit is {}; \
                 use fewer points (or shard them) or raise the limit",
                format_mb(*estimate),
                format_mb(*limit)
            ),
            Error::Cancelled => write!(f, "computation cancelled"),
            Error::BadArgument { message } | Error::BadBytes { message } | Error::VersionMismatch { message } | Error::CageMismatch { message } => f.write_str(message),
        }
    }
}

impl std::error::Error for Error {}

impl From<CageError> for Error {
    fn from(e: CageError) -> Self {
        Error::Cage(e)
    }
}
