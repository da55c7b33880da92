//! Validated 3D cages: every `CageError` variant through `Cage3::new` (messages naming the
//! element), flipping of inside-out cages, geometry queries, winding number and `contains`.

#![allow(clippy::needless_range_loop)]

use glam::DVec3;
use somigliana_core::cage3::Cage3;
use somigliana_core::error::CageError;

// ---------------------------------------------------------------- helpers

mod common;
use common::flat3;
use common::shapes3::*;

/// The unit cube's vertices and faces (counter-clockwise seen from outside).
fn cube_parts() -> (Vec<DVec3>, Vec<[usize; 3]>) {
    let c = cube(DVec3::ZERO, DVec3::ONE);
    (c.verts, c.faces)
}

fn err(v: &[DVec3], f: &[[usize; 3]]) -> CageError {
    Cage3::new(&flat3(v), &indices(f)).expect_err("cage must be rejected")
}

// ---------------------------------------------------------------- errors

#[test]
fn bad_lengths() {
    let (v, f) = cube_parts();
    let mut pos = flat3(&v);
    pos.push(0.5);
    let e = Cage3::new(&pos, &indices(&f)).unwrap_err();
    assert_eq!(e, CageError::BadLength { what: "3D cage positions", len: 25, multiple: 3 });
    assert!(e.to_string().contains("length 25"), "{e}");
    let mut faces = indices(&f);
    faces.pop();
    let e = Cage3::new(&flat3(&v), &faces).unwrap_err();
    assert_eq!(e, CageError::BadLength { what: "3D cage faces", len: 35, multiple: 3 });
    assert!(e.to_string().contains("faces has length 35"), "{e}");
}

#[test]
fn too_few_vertices_and_faces() {
    let v = [DVec3::ZERO, DVec3::X, DVec3::Y];
    let e = err(&v, &[[0, 1, 2], [0, 2, 1], [0, 1, 2], [0, 2, 1]]);
    assert_eq!(e, CageError::TooFewVertices { count: 3, min: 4 });
    assert!(e.to_string().contains("3 vertices"), "{e}");
    let v = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
    let e = err(&v, &[[0, 2, 1], [0, 1, 3], [0, 3, 2]]);
    assert_eq!(e, CageError::TooFewFaces { count: 3 });
    assert!(e.to_string().contains("3 faces"), "{e}");
    assert_eq!(e.code(), "too-few-faces");
}

#[test]
fn non_finite_vertex() {
    let (mut v, f) = cube_parts();
    v[5].y = f64::NAN;
    let e = err(&v, &f);
    assert_eq!(e, CageError::NonFinite { vertex: 5 });
    assert!(e.to_string().contains("vertex 5"), "{e}");
    v[5].y = 0.0;
    v[6].z = f64::INFINITY;
    assert_eq!(err(&v, &f), CageError::NonFinite { vertex: 6 });
}

#[test]
fn index_out_of_range() {
    let (v, mut f) = cube_parts();
    f[7][2] = 99;
    let e = err(&v, &f);
    assert_eq!(e, CageError::IndexOutOfRange { face: 7, index: 99, vertex_count: 8 });
    assert!(e.to_string().contains("face 7 refers to vertex 99"), "{e}");
}

#[test]
fn degenerate_faces() {
    // A repeated index.
    let (v, mut f) = cube_parts();
    f[4] = [0, 1, 0];
    let e = err(&v, &f);
    assert_eq!(e, CageError::DegenerateFace { face: 4 });
    assert!(e.to_string().contains("face 4"), "{e}");
    // Zero area: three collinear vertices (vertex 8 is the midpoint of edge 0–1).
    let (mut v, mut f) = cube_parts();
    v.push(0.5 * (v[0] + v[1]));
    f[9] = [0, 8, 1];
    assert_eq!(err(&v, &f), CageError::DegenerateFace { face: 9 });
    // Area just above the threshold passes this check (and fails later for another reason).
    let (mut v, mut f) = cube_parts();
    v.push(0.5 * (v[0] + v[1]) + DVec3::new(0.0, 1e-9, 0.0));
    f[9] = [0, 8, 1];
    assert!(!matches!(Cage3::new(&flat3(&v), &indices(&f)).err(), Some(CageError::DegenerateFace { .. })));
}

#[test]
fn duplicate_vertex() {
    let (mut v, mut f) = cube_parts();
    v.push(v[3] + DVec3::splat(1e-14));
    // Faces 1 and 7 now use the copy.
    for t in [1, 7] {
        for i in f[t].iter_mut() {
            if *i == 3 {
                *i = 8;
            }
        }
    }
    let e = err(&v, &f);
    assert_eq!(e, CageError::DuplicateVertex { a: 3, b: 8 });
    assert!(e.to_string().contains("vertices 3 and 8"), "{e}");
    // Large cage: the hash grid finds a duplicate among thousands of vertices.
    let big = icosphere(4);
    let mut v = big.verts.clone();
    let mut f = big.faces.clone();
    let n = v.len();
    v.push(v[1234]);
    f[0] = [f[0][0], f[0][1], n];
    let t0 = std::time::Instant::now();
    assert_eq!(err(&v, &f), CageError::DuplicateVertex { a: 1234, b: n });
    assert!(t0.elapsed().as_secs_f64() < 1.0);
    // Close but not within 1e-12 × diameter: no duplicate reported.
    let (mut v, f) = cube_parts();
    v[3] = v[2] + DVec3::new(1e-9, 0.0, 0.0);
    assert!(!matches!(Cage3::new(&flat3(&v), &indices(&f)).err(), Some(CageError::DuplicateVertex { .. })));
}

#[test]
fn unused_vertex() {
    let (mut v, f) = cube_parts();
    v.push(DVec3::new(5.0, 5.0, 5.0));
    let e = err(&v, &f);
    assert_eq!(e, CageError::UnusedVertex { vertex: 8 });
    assert!(e.to_string().contains("vertex 8"), "{e}");
}

#[test]
fn non_manifold_edge() {
    let (mut v, mut f) = cube_parts();
    // A fin on edge 0–1: a third face on that edge.
    v.push(DVec3::new(0.5, -1.0, -1.0));
    f.push([0, 1, 8]);
    let e = err(&v, &f);
    assert_eq!(e, CageError::NonManifoldEdge { a: 0, b: 1, faces: 3 });
    assert!(e.to_string().contains("edge 0–1 is shared by 3 faces"), "{e}");
}

#[test]
fn open_edges() {
    let (v, mut f) = cube_parts();
    let removed = f.remove(5); // [1, 5, 4]
    let e = err(&v, &f);
    match &e {
        CageError::OpenEdges { edges, count } => {
            assert_eq!(*count, 3);
            let mut got: Vec<(usize, usize)> = edges.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
            got.sort();
            let mut expect: Vec<(usize, usize)> = (0..3).map(|s| (removed[s].min(removed[(s + 1) % 3]), removed[s].max(removed[(s + 1) % 3]))).collect();
            expect.sort();
            assert_eq!(got, expect);
        }
        other => panic!("expected open edges, got {other:?}"),
    }
    assert!(e.to_string().contains("3 edge(s)") && e.to_string().contains("1–4"), "{e}");
    // Many open edges: 8 listed, all counted.
    let big = icosphere(2);
    let f: Vec<[usize; 3]> = big.faces.iter().step_by(2).cloned().collect();
    let verts_used: std::collections::HashSet<usize> = f.iter().flatten().cloned().collect();
    assert_eq!(verts_used.len(), big.len());
    match err(&big.verts, &f) {
        CageError::OpenEdges { edges, count } => {
            assert_eq!(edges.len(), 8);
            assert!(count > 8);
        }
        other => panic!("expected open edges, got {other:?}"),
    }
}

#[test]
fn inconsistent_orientation() {
    for k in [0, 5, 11] {
        let (v, mut f) = cube_parts();
        f[k].swap(1, 2);
        let e = err(&v, &f);
        match e {
            CageError::InconsistentOrientation { face_a, face_b } => {
                assert!(face_a == k || face_b == k, "reversed face {k}, reported {face_a} and {face_b}");
                assert_ne!(face_a, face_b);
            }
            ref other => panic!("expected inconsistent orientation, got {other:?}"),
        }
        assert!(e.to_string().contains(&k.to_string()), "{e}");
    }
    // Half the faces of an icosphere reversed: still reported, with a genuinely conflicting pair.
    let s = icosphere(1);
    let mut f = s.faces.clone();
    for t in f.iter_mut().skip(3).step_by(2) {
        t.swap(1, 2);
    }
    match err(&s.verts, &f) {
        CageError::InconsistentOrientation { face_a, face_b } => {
            let (x, y) = (f[face_a], f[face_b]);
            let same = (0..3).any(|i| (0..3).any(|j| x[i] == y[j] && x[(i + 1) % 3] == y[(j + 1) % 3]));
            assert!(same, "faces {face_a} {x:?} and {face_b} {y:?} do not conflict");
        }
        other => panic!("expected inconsistent orientation, got {other:?}"),
    }
}

#[test]
fn zero_volume() {
    // A flat closed "pillow": a square triangulated along one diagonal on top and along the
    // other underneath: closed, manifold, consistently oriented, no volume.
    let v = [DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0), DVec3::new(1.0, 1.0, 0.0), DVec3::new(0.0, 1.0, 0.0)];
    let f = [[0, 1, 2], [0, 2, 3], [1, 0, 3], [1, 3, 2]];
    let e = err(&v, &f);
    assert_eq!(e, CageError::ZeroVolume);
    assert_eq!(e.code(), "zero-volume");
    assert!(e.to_string().contains("no volume"));
}

#[test]
fn read_pose_checks() {
    let c = cube(DVec3::ZERO, DVec3::ONE);
    let pose: Vec<f64> = flat3(&c.verts).iter().map(|x| 2.0 * x).collect();
    let v = c.read_pose(&pose).unwrap();
    assert_eq!(v[7], DVec3::splat(2.0));
    assert!((c.volume_of(&v) - 8.0).abs() < 1e-12);
    let e = c.read_pose(&pose[..21]).unwrap_err();
    assert_eq!(e, CageError::VertexCountMismatch { expected: 8, got: 7 });
    assert!(e.to_string().contains("7 vertices") && e.to_string().contains("has 8"), "{e}");
    assert!(matches!(c.read_pose(&pose[..20]).unwrap_err(), CageError::BadLength { len: 20, .. }));
    let mut bad = pose.clone();
    bad[3 * 4 + 1] = f64::NEG_INFINITY;
    assert_eq!(c.read_pose(&bad).unwrap_err(), CageError::NonFinite { vertex: 4 });
}

/// The checks come in the documented order: a cage with several faults reports the first.
#[test]
fn check_order() {
    let (mut v, mut f) = cube_parts();
    v.push(v[0]); // duplicate of 0, unused
    f[2].swap(1, 2); // inconsistent
    assert_eq!(err(&v, &f), CageError::DuplicateVertex { a: 0, b: 8 });
    v[8] = DVec3::splat(3.0); // now only unused
    assert_eq!(err(&v, &f), CageError::UnusedVertex { vertex: 8 });
    v.pop();
    f.remove(0); // open and inconsistent: open is reported first
    assert!(matches!(err(&v, &f), CageError::OpenEdges { .. }));
    f.push([0, 0, 1]); // degenerate comes before open
    assert_eq!(err(&v, &f), CageError::DegenerateFace { face: 11 });
}

// ---------------------------------------------------------------- flipping

fn reversed(c: &Cage3) -> (Vec<DVec3>, Vec<[usize; 3]>) {
    (c.verts.clone(), c.faces.iter().map(|&[a, b, c]| [a, c, b]).collect())
}

fn assert_outward(c: &Cage3, name: &str) {
    assert!(c.volume_of(&c.verts) > 0.0, "{name}: volume not positive");
    let normals = c.normals_of(&c.verts);
    let areas = c.areas_of(&c.verts);
    // Σ A n = 0 for a closed cage, and ⅓ Σ A (n·centroid) is the volume.
    let s: DVec3 = normals.iter().zip(&areas).map(|(n, a)| *n * *a).sum();
    assert!(s.length() < 1e-12, "{name}: Σ A n = {s:?}");
    let vol: f64 = c.faces.iter().zip(normals.iter().zip(&areas)).map(|(f, (n, a))| {
        let cen = (c.verts[f[0]] + c.verts[f[1]] + c.verts[f[2]]) / 3.0;
        a * n.dot(cen) / 3.0
    }).sum();
    assert!((vol - c.volume_of(&c.verts)).abs() < 1e-12, "{name}: divergence-theorem volume {vol}");
}

#[test]
fn inside_out_cube_and_icosphere_are_flipped() {
    let cube = cube(DVec3::new(-1.0, 0.0, 2.0), DVec3::new(1.0, 3.0, 2.5));
    assert!(!cube.reoriented);
    assert!((cube.volume_of(&cube.verts) - 3.0).abs() < 1e-12);
    assert_outward(&cube, "cube");
    let (v, f) = reversed(&cube);
    let inv = Cage3::new(&flat3(&v), &indices(&f)).unwrap();
    assert!(inv.reoriented);
    assert_eq!(inv.faces, cube.faces);
    assert_outward(&inv, "inside-out cube");

    let s = icosphere(2);
    assert!(!s.reoriented);
    assert_outward(&s, "icosphere");
    for n in s.normals_of(&s.verts).iter().zip(&s.faces) {
        let cen = (s.verts[n.1[0]] + s.verts[n.1[1]] + s.verts[n.1[2]]) / 3.0;
        assert!(n.0.dot(cen) > 0.9);
    }
    let (v, f) = reversed(&s);
    let inv = Cage3::new(&flat3(&v), &indices(&f)).unwrap();
    assert!(inv.reoriented);
    assert_outward(&inv, "inside-out icosphere");
    assert!((inv.volume_of(&inv.verts) - s.volume_of(&s.verts)).abs() < 1e-12);
    // volume of an icosphere(2) is a bit below 4π/3
    let vol = s.volume_of(&s.verts);
    assert!(vol < 4.0 * std::f64::consts::PI / 3.0 && vol > 3.9);
}

#[test]
fn two_components() {
    // Two disjoint cubes are accepted, and so is a hollow shell (a small inside-out cube
    // inside a big one): each component is consistently oriented and the total volume is
    // positive, so nothing is flipped.
    let a = cube(DVec3::ZERO, DVec3::ONE);
    let b = cube(DVec3::splat(3.0), DVec3::splat(4.0));
    let mut v = a.verts.clone();
    v.extend(&b.verts);
    let mut f = a.faces.clone();
    f.extend(b.faces.iter().map(|t| t.map(|i| i + 8)));
    let c = Cage3::new(&flat3(&v), &indices(&f)).unwrap();
    assert!(!c.reoriented);
    assert!((c.volume_of(&c.verts) - 2.0).abs() < 1e-12);
    assert!(c.contains(DVec3::splat(0.5)) && c.contains(DVec3::splat(3.5)) && !c.contains(DVec3::splat(2.0)));
    let inner = cube(DVec3::splat(0.25), DVec3::splat(0.75));
    let mut v = a.verts.clone();
    v.extend(&inner.verts);
    let mut f = a.faces.clone();
    f.extend(inner.faces.iter().map(|&[p, q, r]| [p + 8, r + 8, q + 8]));
    let shell = Cage3::new(&flat3(&v), &indices(&f)).unwrap();
    assert!(!shell.reoriented);
    assert!((shell.volume_of(&shell.verts) - (1.0 - 0.125)).abs() < 1e-12);
    assert!(shell.contains(DVec3::splat(0.1)) && !shell.contains(DVec3::splat(0.5)));
}

// ---------------------------------------------------------------- queries

#[test]
fn counts_and_vertex_faces() {
    let c = icosphere(1);
    assert_eq!((c.len(), c.face_count(), c.is_empty()), (42, 80, false));
    let vf = c.vertex_faces();
    assert_eq!(vf.len(), 42);
    assert_eq!(vf.iter().map(|l| l.len()).sum::<usize>(), 240);
    for (i, list) in vf.iter().enumerate() {
        assert!(list.len() == 5 || list.len() == 6);
        for &k in list {
            assert!(c.faces[k].contains(&i));
        }
    }
    assert!((c.diameter - (c.verts.iter().fold(DVec3::splat(-9.0), |m, p| m.max(*p)) - c.verts.iter().fold(DVec3::splat(9.0), |m, p| m.min(*p))).length()).abs() < 1e-15);
    let a = c.areas_of(&c.verts);
    assert!(a.iter().all(|x| *x > 0.0));
}

/// Boundary, non-finite and inside-out cases; random points are in prop_cage.rs
/// (`winding_number_and_contains`).
#[test]
fn winding_number_and_contains_special_points() {
    let l = l_block(1);
    let s = icosphere(2);
    // On the boundary: not contained. Non-finite: not contained.
    assert!(!l.contains(DVec3::new(1.0, 1.5, 0.5)));
    assert!(!l.contains(DVec3::new(0.5, 0.5, 0.0)));
    assert!(!l.contains(DVec3::new(1.0, 1.0, 0.5))); // reflex edge
    assert!(l.contains(DVec3::new(1.0 - 1e-9, 1.0 - 1e-9, 0.5)));
    assert!(!l.contains(DVec3::new(f64::NAN, 0.5, 0.5)));
    // An inside-out input is flipped, so its winding number is +1 inside too.
    let (v, f) = reversed(&s);
    let inv = Cage3::new(&flat3(&v), &indices(&f)).unwrap();
    assert!((inv.winding_number(DVec3::new(0.1, -0.2, 0.3)) - 1.0).abs() < 1e-12);
}

// Random points for boundary_distance and farther_than: prop_cage.rs.

/// The prepared inside test of bulk point checks answers as `contains` point by point: random
/// points in and around the cages, points just inside and just outside faces, on faces, edges
/// and vertices, and non-finite points.
#[test]
fn inside_test_answers_as_contains() {
    let mut rng = SplitMix64(0x1b1d);
    for cage in [cube(DVec3::ZERO, DVec3::ONE), icosphere(2), l_block(2)] {
        let (lo, hi) = common::bounds3(&cage.verts);
        let pad = (hi - lo) * 0.2;
        let mut pts: Vec<DVec3> = (0..400).map(|_| rng.vec_in(lo - pad, hi + pad)).collect();
        for delta in [1e-3, 1e-9, 1e-13, 0.0, -1e-13, -1e-9, -1e-3] {
            for _ in 0..40 {
                let k = rng.index(cage.face_count());
                let [a, b, c] = cage.faces[k].map(|i| cage.verts[i]);
                let [u, v, w] = rng.bary();
                let n = (b - a).cross(c - a).normalize();
                pts.push(a * u + b * v + c * w - n * (delta * face_size(&cage, k)));
            }
        }
        pts.extend(cage.verts.iter().copied());
        pts.extend([DVec3::NAN, DVec3::INFINITY, DVec3::new(0.5, f64::NEG_INFINITY, 0.5)]);
        let mut t = cage.inside_test();
        let (mut inside, mut outside) = (0, 0);
        for x in pts {
            let want = cage.contains(x);
            assert_eq!(t.contains(x), want, "{x:?}");
            if want { inside += 1 } else { outside += 1 }
        }
        assert!(inside > 100 && outside > 100, "{inside} inside, {outside} outside");
    }
}
