//! Self-intersection of 3D cages: crafted crossing, touching and folded cases are rejected with
//! `self-intersection` naming the faces; disjoint and nested closed parts stay valid; the sort
//! and sweep finds exactly the pairs that a test of every pair finds; and the triangle test
//! agrees with an independent sampled distance on random triangle pairs.

mod common;

use common::shapes3::{cube, icosphere};
use common::Rng;
use glam::DVec3;
use somigliana_core::cage3::Cage3;
use somigliana_core::intersect3::{face_intersections, faces_intersect, point_triangle_distance};
use somigliana_core::CageError;

/// Positions and faces of several cages as one cage input (indices offset per part).
fn merged(parts: &[Cage3]) -> (Vec<f64>, Vec<u32>) {
    let (mut pos, mut idx) = (Vec::new(), Vec::new());
    for c in parts {
        let base = (pos.len() / 3) as u32;
        pos.extend(c.verts.iter().flat_map(|p| p.to_array()));
        idx.extend(c.faces.iter().flat_map(|f| f.map(|i| i as u32 + base)));
    }
    (pos, idx)
}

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

#[test]
fn sort_and_sweep_finds_every_pair_that_brute_force_finds() {
    let mut rng = Rng(0x5eed_1234);
    for round in 0..40 {
        // Cubes at random places (many overlap) and one icosphere.
        let mut parts: Vec<Cage3> = (0..4)
            .map(|_| {
                let lo = [rng.range(0.0, 2.0), rng.range(0.0, 2.0), rng.range(0.0, 2.0)];
                let s = rng.range(0.3, 1.0);
                boxed(lo, [lo[0] + s, lo[1] + s, lo[2] + s])
            })
            .collect();
        let mut ico = icosphere(1);
        let at = DVec3::new(rng.range(0.0, 3.0), rng.range(0.0, 3.0), rng.range(0.0, 3.0));
        for p in &mut ico.verts {
            *p = *p * 0.6 + at;
        }
        parts.push(ico);
        let (pos, idx) = merged(&parts);
        let verts: Vec<DVec3> = pos.chunks(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect();
        let tris: Vec<[usize; 3]> = idx.chunks(3).map(|f| [f[0] as usize, f[1] as usize, f[2] as usize]).collect();
        let tol = 1e-9;
        let mut brute = Vec::new();
        for f in 0..tris.len() {
            for g in f + 1..tris.len() {
                if faces_intersect(&verts, tris[f], tris[g], tol) {
                    brute.push((f, g));
                }
            }
        }
        let (pairs, count) = face_intersections(&verts, &tris, tol, usize::MAX);
        assert_eq!(pairs, brute, "round {round} (seed 0x5eed_1234)");
        assert_eq!(count, brute.len());
        // The parts alone are valid: every pair is between two parts.
        let part_of = |f: usize| if f < 48 { f / 12 } else { 4 };
        assert!(pairs.iter().all(|&(f, g)| part_of(f) != part_of(g)), "round {round}");
    }
}

/// Distance between two triangles by dense sampling of one against the exact point distance to
/// the other: an upper bound within the sampling step, independent of the edge tests.
fn sampled_distance(a: [DVec3; 3], b: [DVec3; 3], n: usize) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..=n {
        for j in 0..=n - i {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            let p = a[0] + (a[1] - a[0]) * u + (a[2] - a[0]) * v;
            best = best.min(point_triangle_distance(p, b));
        }
    }
    best
}

/// A certificate that two triangles cross: a chord between two sample points of `a` on opposite
/// sides of `b`'s plane passes through `b` with a margin (barycentric coordinates ≥ 1e-6).
fn certainly_crossing(a: [DVec3; 3], b: [DVec3; 3], n: usize) -> bool {
    let nb = (b[1] - b[0]).cross(b[2] - b[0]);
    let pts: Vec<DVec3> = (0..=n)
        .flat_map(|i| (0..=n - i).map(move |j| (i, j)))
        .map(|(i, j)| a[0] + (a[1] - a[0]) * (i as f64 / n as f64) + (a[2] - a[0]) * (j as f64 / n as f64))
        .collect();
    for p in &pts {
        for q in &pts {
            let (dp, dq) = (nb.dot(*p - b[0]), nb.dot(*q - b[0]));
            if dp > 0.0 && dq < 0.0 {
                let x = *p + (*q - *p) * (dp / (dp - dq));
                // Barycentric coordinates of x in b by areas.
                let area = |u: DVec3, v: DVec3, w: DVec3| (v - u).cross(w - u).dot(nb);
                let total = area(b[0], b[1], b[2]);
                let l = [area(x, b[1], b[2]) / total, area(b[0], x, b[2]) / total, area(b[0], b[1], x) / total];
                if l.iter().all(|&c| c >= 1e-6) {
                    return true;
                }
            }
        }
    }
    false
}

#[test]
fn triangle_test_agrees_with_sampled_distance() {
    let mut rng = Rng(0xfeed);
    let (mut crossing, mut apart) = (0, 0);
    for case in 0..3000 {
        let mut tri = || {
            let c = DVec3::new(rng.range(0.0, 1.0), rng.range(0.0, 1.0), rng.range(0.0, 1.0));
            [c + rng.unit() * 0.4, c + rng.unit() * 0.4, c + rng.unit() * 0.4]
        };
        let (a, b) = (tri(), tri());
        let v = [a[0], a[1], a[2], b[0], b[1], b[2]];
        let got = faces_intersect(&v, [0, 1, 2], [3, 4, 5], 1e-12);
        // Sampling both ways: the true distance is within one sampling step (≤ 0.8/60 of an
        // edge) of the smaller sampled figure. Decide only the clear cases.
        let d = sampled_distance(a, b, 60).min(sampled_distance(b, a, 60));
        if d > 0.03 {
            assert!(!got, "case {case} (seed 0xfeed): triangles {d:.3} apart reported as meeting");
            apart += 1;
        } else if certainly_crossing(a, b, 12) || certainly_crossing(b, a, 12) {
            assert!(got, "case {case} (seed 0xfeed): crossing triangles not reported");
            crossing += 1;
        }
    }
    assert!(crossing > 100 && apart > 100, "too few decided cases: {crossing} crossing, {apart} apart");
}

#[test]
fn five_thousand_faces_are_checked() {
    // An icosphere with 5 120 faces is valid, and one face pushed through another is found.
    let ico = icosphere(4);
    assert_eq!(ico.faces.len(), 5120);
    let (mut pos, idx) = merged(&[ico]);
    assert!(Cage3::new(&pos, &idx).is_ok());
    // Vertex 0 pulled through the sphere to its antipode's far side.
    for k in 0..3 {
        pos[k] *= -1.2;
    }
    let (pairs, _) = intersecting(&pos, &idx);
    assert!(!pairs.is_empty());
}
