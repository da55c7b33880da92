//! Self-intersection of 3D cages: crafted crossing, touching and folded cases are rejected with
//! `self-intersection` naming the faces; disjoint and nested closed parts stay valid; 5 120
//! faces are checked. (The sort and sweep against a test of every pair, and the triangle test
//! against a sampled distance, on random input: prop_cage.rs.)

mod common;

use common::shapes3::{cube, icosphere, merged};
use glam::DVec3;
use somigliana_core::cage3::Cage3;
use somigliana_core::intersect3::faces_intersect;
use somigliana_core::CageError;

fn boxed(lo: [f64; 3], hi: [f64; 3]) -> Cage3 {
    cube(DVec3::from(lo), DVec3::from(hi))
}

/// The faces named by a `self-intersection` error, or a panic naming what came instead.
fn intersecting(pos: &[f64], idx: &[u32]) -> (Vec<(usize, usize)>, usize) {
    match Cage3::new(pos, idx) {
        Err(CageError::FacesIntersect { pairs, count }) => (pairs, count),
        other => panic!("expected a self-intersection error, got {other:?}"),
    }
}

#[test]
fn overlapping_parts_are_rejected_naming_the_faces() {
    // Two unit cubes overlapping in [0.5, 1]³: their side faces cross.
    let (pos, idx) = merged(&[boxed([0.0; 3], [1.0; 3]), boxed([0.5; 3], [1.5; 3])]);
    let err = Cage3::new(&pos, &idx).unwrap_err();
    assert_eq!(err.code(), "self-intersection");
    let text = err.to_string();
    assert!(text.contains("faces") && text.contains(" and "), "{text}");
    let (pairs, count) = intersecting(&pos, &idx);
    assert!(count >= pairs.len() && !pairs.is_empty());
    // Every named pair has one face of each cube (faces 0–11 and 12–23), and really meets.
    let tris: Vec<[usize; 3]> = idx.chunks(3).map(|f| [f[0] as usize, f[1] as usize, f[2] as usize]).collect();
    let verts: Vec<DVec3> = pos.chunks(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect();
    for &(f, g) in &pairs {
        assert!(f < 12 && g >= 12, "pair ({f}, {g}) is not one face of each part");
        assert!(faces_intersect(&verts, tris[f], tris[g], 1e-12));
    }
}

#[test]
fn touching_parts_are_rejected() {
    // A smaller box resting on the face x = 1 of the unit cube: coplanar contact, no shared vertex.
    let (pos, idx) = merged(&[boxed([0.0; 3], [1.0; 3]), boxed([1.0, 0.25, 0.25], [2.0, 0.75, 0.75])]);
    let (pairs, _) = intersecting(&pos, &idx);
    assert!(pairs.iter().all(|&(f, g)| f < 12 && g >= 12));
    // A box touching along one edge only.
    let (pos, idx) = merged(&[boxed([0.0; 3], [1.0; 3]), boxed([1.0, 1.0, 0.2], [2.0, 2.0, 0.8])]);
    intersecting(&pos, &idx);
    // A gap of 1e-3 of the size: valid.
    let (pos, idx) = merged(&[boxed([0.0; 3], [1.0; 3]), boxed([1.002, 0.25, 0.25], [2.0, 0.75, 0.75])]);
    let cage = Cage3::new(&pos, &idx).expect("parts 1e-3 apart are valid");
    assert_eq!(cage.faces.len(), 24);
}

#[test]
fn disjoint_and_nested_parts_stay_valid() {
    let (pos, idx) = merged(&[boxed([0.0; 3], [1.0; 3]), boxed([3.0, 0.0, 0.0], [4.0, 1.0, 1.0])]);
    assert!(Cage3::new(&pos, &idx).is_ok(), "two disjoint cubes");
    // A cube inside a larger one (a shell): no face meets another.
    let (pos, idx) = merged(&[boxed([0.0; 3], [3.0; 3]), boxed([1.0; 3], [2.0; 3])]);
    assert!(Cage3::new(&pos, &idx).is_ok(), "nested cubes");
    // An icosphere inside a cube.
    let mut ico = icosphere(1);
    for p in &mut ico.verts {
        *p = *p * 0.5 + DVec3::splat(1.5);
    }
    let (pos, idx) = merged(&[boxed([0.0; 3], [3.0; 3]), ico]);
    assert!(Cage3::new(&pos, &idx).is_ok(), "icosphere in a cube");
}

#[test]
fn a_vertex_pushed_through_the_opposite_side_is_rejected() {
    // The corner (1, 1, 1) of the unit cube dragged through to (−0.5, 0.5, 0.5): the faces
    // around it now cross the face x = 0 (connectivity and orientation stay valid).
    let c = boxed([0.0; 3], [1.0; 3]);
    let (mut pos, idx) = merged(&[c]);
    let k = (0..8).find(|&i| pos[3 * i..3 * i + 3] == [1.0, 1.0, 1.0]).unwrap();
    pos[3 * k..3 * k + 3].copy_from_slice(&[-0.5, 0.5, 0.5]);
    let (pairs, _) = intersecting(&pos, &idx);
    assert!(!pairs.is_empty());
}

#[test]
fn folded_neighbours_are_rejected_and_flat_neighbours_are_not() {
    let v = [DVec3::ZERO, DVec3::X, DVec3::new(0.5, 1.0, 0.0), DVec3::new(0.3, 0.5, 0.0), DVec3::new(0.5, -1.0, 0.0), DVec3::new(0.5, 0.5, 0.5)];
    let f = [0, 1, 2];
    // (1, 0, b) shares the edge 0–1, traversed the other way.
    assert!(faces_intersect(&v, f, [1, 0, 3], 1e-12), "apex on the same side, coplanar: folded");
    assert!(!faces_intersect(&v, f, [1, 0, 4], 1e-12), "coplanar, other side: a flat pair");
    assert!(!faces_intersect(&v, f, [1, 0, 5], 1e-12), "a dihedral angle: meet along the edge only");
    // Sharing one vertex: a fan around vertex 0 that overlaps, and one that does not.
    let w = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1.0, 1.0, 0.0), DVec3::new(2.0, 1.0, 0.0), DVec3::new(-1.0, -1.0, 0.0), DVec3::new(-1.0, 0.0, 0.0)];
    assert!(faces_intersect(&w, [0, 1, 2], [0, 3, 4], 1e-12), "the wedge 27–45° lies in the wedge 0–90° near the vertex");
    assert!(faces_intersect(&w, [0, 1, 3], [0, 4, 2], 1e-12), "wedges 0–45° and 27–90° overlap at a shared vertex");
    assert!(!faces_intersect(&w, [0, 1, 2], [0, 5, 6], 1e-12), "opposite wedges at a shared vertex");
}

// The sort and sweep against a test of every pair, and the triangle test against a sampled
// distance, on random boxes and triangles: prop_cage.rs.

#[test]
fn five_thousand_faces_are_checked() {
    // An icosphere with 5 120 faces is valid, and one face pushed through another is found.
    let ico = icosphere(4);
    assert_eq!(ico.faces.len(), 5120);
    let (mut pos, idx) = merged(&[ico]);
    assert!(Cage3::new(&pos, &idx).is_ok());
    // Vertex 0 pulled through the sphere to its antipode's far side.
    for x in pos.iter_mut().take(3) {
        *x *= -1.2;
    }
    let (pairs, _) = intersecting(&pos, &idx);
    assert!(!pairs.is_empty());
}
