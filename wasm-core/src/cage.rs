//! A validated cage of either dimension.
//!
//! In 2D the cage is a polygon and its *faces* are its edges: face `k` is the edge
//! `(v_k, v_{k+1})`, so a 2D cage has as many faces as vertices and every per-face quantity
//! (stored coordinates, normals, tractions) is per edge.

use crate::cage2::Cage2;
use crate::cage3::Cage3;
use glam::{DVec2, DVec3};

/// A validated cage of either dimension.
#[derive(Debug, Clone)]
pub enum AnyCage {
    D2(Cage2),
    D3(Cage3),
}

impl AnyCage {
    /// 2 or 3.
    pub fn dim(&self) -> usize {
        match self {
            AnyCage::D2(_) => 2,
            AnyCage::D3(_) => 3,
        }
    }
    /// Vertex count.
    pub fn vertex_count(&self) -> usize {
        match self {
            AnyCage::D2(c) => c.len(),
            AnyCage::D3(c) => c.len(),
        }
    }
    /// Face count (2D: edge count, equal to the vertex count).
    pub fn face_count(&self) -> usize {
        match self {
            AnyCage::D2(c) => c.len(),
            AnyCage::D3(c) => c.faces.len(),
        }
    }
    /// `true` when the input had the opposite orientation and the cage is used reversed
    /// ([`Cage2::reoriented`], [`Cage3::reoriented`]).
    pub fn reoriented(&self) -> bool {
        match self {
            AnyCage::D2(c) => c.reoriented,
            AnyCage::D3(c) => c.reoriented,
        }
    }
    /// Is the flat point `p` (length 2 or 3) strictly inside?
    pub fn contains(&self, p: &[f64]) -> bool {
        match self {
            AnyCage::D2(c) => c.contains(DVec2::new(p[0], p[1])),
            AnyCage::D3(c) => c.contains(DVec3::new(p[0], p[1], p[2])),
        }
    }
}
