//! The shape of one point's row of stored coordinates, and where each number sits in it.
//!
//! Each point owns one contiguous row of `row_len` numbers. In *logical* order (the order of
//! [`crate::store::Coordinates::row`], the wasm `readRow` and every test) the row holds
//! `vertex_stride` numbers for every cage vertex (in vertex order), then `face_stride`
//! numbers for every face (2D: edge) in face order. Strides (ν-free,
//! docs/math.md#nu-free-storage):
//!
//! | method | 2D vertex | 2D edge | 3D vertex | 3D face |
//! |---|---|---|---|---|
//! | Somigliana | `Qxx Qyy Qxy w` | `l gx gy` | `Qxx Qyy Qzz Qxy Qxz Qyz wx wy wz` | `a gx gy gz` |
//! | Green | `φ` | `ψ` | `φ` | `ψ` |
//! | MVC | `φ` | — | `φ` | — |
//!
//! In *storage* each of the two sections is grouped by four elements, component-major inside
//! a group (`Qxx₀ Qxx₁ Qxx₂ Qxx₃ Qyy₀ … wz₃`, then the next four vertices), and the
//! `count % 4` leftover elements of a section follow with their numbers together ([`slot`],
//! [`row_order`]), so that four vertices (faces) fill the four lanes of a SIMD vector. One
//! number per element (Green, MVC) makes this the logical order. Nothing is padded: a row is
//! exactly `row_len` numbers (docs/math.md#storage-order).

use crate::cage::AnyCage;
use crate::coords::{somigliana2, somigliana3};
use crate::method::Method;

/// Storage precision of the coordinates (they are always computed in f64).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    F32,
    F64,
}

impl Precision {
    /// Bytes per stored number.
    pub fn bytes(self) -> u64 {
        match self {
            Precision::F32 => 4,
            Precision::F64 => 8,
        }
    }
}

/// The shape of one point's row of stored coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub dim: usize,
    pub method: Method,
    pub vertices: usize,
    /// Faces (2D: edges).
    pub faces: usize,
}

impl Layout {
    /// Layout for a method on a cage.
    pub fn new(cage: &AnyCage, method: Method) -> Layout {
        Layout { dim: cage.dim(), method, vertices: cage.vertex_count(), faces: cage.face_count() }
    }
    /// Stored numbers per (point, vertex).
    pub fn vertex_stride(&self) -> usize {
        match (self.method, self.dim) {
            (Method::Somigliana, 2) => somigliana2::VERTEX_STRIDE,
            (Method::Somigliana, _) => somigliana3::VERTEX_STRIDE,
            _ => 1,
        }
    }
    /// Stored numbers per (point, face).
    pub fn face_stride(&self) -> usize {
        match (self.method, self.dim) {
            (Method::Somigliana, 2) => somigliana2::FACE_STRIDE,
            (Method::Somigliana, _) => somigliana3::FACE_STRIDE,
            (Method::Green, _) => 1,
            (Method::Mvc, _) => 0,
        }
    }
    /// Stored numbers per point.
    pub fn row_len(&self) -> usize {
        self.vertex_stride() * self.vertices + self.face_stride() * self.faces
    }
    /// (stride, count) of the vertex numbers and of the face numbers of a row.
    pub fn sections(&self) -> [(usize, usize); 2] {
        [(self.vertex_stride(), self.vertices), (self.face_stride(), self.faces)]
    }
    /// Bytes needed for `points` points.
    pub fn estimate_bytes(&self, points: usize, precision: Precision) -> u64 {
        points as u64 * self.row_len() as u64 * precision.bytes()
    }
}

/// Position within its section of number `comp` of element `e` (of `count` elements with
/// `stride` numbers each): elements are grouped by four, component-major inside a group
/// (`[x₀ x₁ x₂ x₃ y₀ y₁ y₂ y₃ …]`), and the `count % 4` leftover elements follow with their
/// numbers together. With one number per element this is the identity.
pub fn slot(e: usize, comp: usize, count: usize, stride: usize) -> usize {
    let grouped = count / 4 * 4;
    if e < grouped {
        (e / 4) * 4 * stride + comp * 4 + e % 4
    } else {
        grouped * stride + (e - grouped) * stride + comp
    }
}

/// Stored position of every number of a row given in logical order (vertex by vertex, then
/// face by face, see the module docs); `sections` are (stride, count) of vertices and faces.
pub fn row_order(sections: [(usize, usize); 2]) -> Vec<u32> {
    let mut order = Vec::with_capacity(sections[0].0 * sections[0].1 + sections[1].0 * sections[1].1);
    let mut base = 0;
    for (stride, count) in sections {
        for e in 0..count {
            for comp in 0..stride {
                order.push((base + slot(e, comp, count, stride)) as u32);
            }
        }
        base += stride * count;
    }
    order
}
