//! Property tests of the cage validators (`Cage2::new`, `Cage3::new`) and of the 3D cage
//! queries (winding number, `contains`, boundary distance, `farther_than`).
//!
//! - No input panics: random, degenerate, duplicate, NaN/infinite, huge and wrong-length
//!   arrays give `Ok` or a typed `CageError` whose code is one of the known codes, and the
//!   error tells the truth about the element it names.
//! - Valid convex and star-shaped polygons and meshes are accepted; the reversed orientation
//!   is accepted and reported (`reversed`, `flipped`).
//! - Single mutations of a valid mesh give the error that names them.
//! - Self-intersection: the sort and sweep over face boxes finds exactly the pairs a test of
//!   every pair finds on random overlapping boxes and an icosphere (and `Cage3::new` rejects
//!   the union exactly then); the triangle test agrees with an independent sampled distance on
//!   random triangle pairs (decided only where the sampling is conclusive).
//!
//! Seeds: see `prop_support` (fixed, `PROPTEST_RNG_SEED` overrides, printed on failure).

mod common;
mod prop_support;

use common::shapes3::{cube, icosphere, l_block, l_block_inside, merged};
use glam::{DMat3, DVec2, DVec3};
use proptest::prelude::*;
use prop_support::check;
use prop_support::geometry::{flat2, flat3, idx, octahedron, rotation};
use somigliana_core::cage2::{twice_signed_area, Cage2};
use somigliana_core::cage3::Cage3;
use somigliana_core::error::CageError;
use somigliana_core::intersect3::{face_intersections, faces_intersect, point_triangle_distance};
use std::cell::Cell;
use std::f64::consts::PI;

const CODES_2D: [&str; 5] = ["bad-length", "too-few-vertices", "non-finite", "zero-length-edge", "self-intersection"];
const CODES_3D: [&str; 13] = [
    "bad-length",
    "too-few-vertices",
    "too-few-faces",
    "non-finite",
    "index-out-of-range",
    "degenerate-face",
    "open-edges",
    "non-manifold-edge",
    "inconsistent-orientation",
    "duplicate-vertex",
    "unused-vertex",
    "self-intersection",
    "zero-volume",
];

// ---------------------------------------------------------------- strategies

/// A coordinate as malformed input has them: mostly small numbers on a coarse grid (so that
/// duplicates, collinear and coincident points are frequent), sometimes arbitrary, huge,
/// tiny, zero, NaN or infinite.
fn coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => (-4i32..=4).prop_map(|k| k as f64 * 0.5),
        4 => -10.0f64..10.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => prop_oneof![Just(1e308), Just(-1e308), Just(f64::MAX), Just(5e-324), Just(-0.0), Just(1e-300)],
        1 => any::<f64>(),
    ]
}

/// A face index as malformed input has them: mostly in range of a small cage, sometimes
/// just past it, huge or `u32::MAX`.
fn face_index(nv: u32) -> impl Strategy<Value = u32> {
    prop_oneof![
        12 => 0..nv.max(1),
        1 => Just(nv),
        1 => Just(u32::MAX),
        1 => any::<u32>(),
    ]
}

/// A similarity `x ↦ s R x + t` of the plane: (scale, angle, translation).
fn similarity2() -> impl Strategy<Value = (f64, f64, DVec2)> {
    (0.05f64..20.0, -PI..PI, -50.0f64..50.0, -50.0f64..50.0).prop_map(|(s, a, x, y)| (s, a, DVec2::new(x, y)))
}

/// A random convex polygon, counter-clockwise: points on an ellipse at sorted angles with
/// gaps of at least a tenth of the even spacing, then a similarity.
fn convex_polygon() -> impl Strategy<Value = Vec<DVec2>> {
    (3usize..16)
        .prop_flat_map(|n| (prop::collection::vec(0.1f64..1.0, n), 0.2f64..1.0, similarity2()))
        .prop_map(|(gaps, aspect, (s, a, t))| {
            let total: f64 = gaps.iter().sum();
            let mut angle = 0.0f64;
            let rot = glam::DMat2::from_angle(a);
            gaps.iter()
                .map(|g| {
                    let p = DVec2::new(angle.cos(), aspect * angle.sin());
                    angle += 2.0 * PI * g / total;
                    rot * p * s + t
                })
                .collect()
        })
}

/// A random star-shaped polygon (counter-clockwise around the origin, radii in [0.3, 1.5]),
/// then a similarity.
fn star_polygon() -> impl Strategy<Value = Vec<DVec2>> {
    (3usize..16)
        .prop_flat_map(|n| (prop::collection::vec((0.3f64..1.5, -0.4f64..0.4), n), similarity2()))
        .prop_map(|(rj, (s, a, t))| {
            let n = rj.len() as f64;
            let rot = glam::DMat2::from_angle(a);
            rj.iter()
                .enumerate()
                .map(|(k, (r, j))| {
                    let ang = 2.0 * PI * (k as f64 + j) / n;
                    rot * DVec2::new(r * ang.cos(), r * ang.sin()) * s + t
                })
                .collect()
        })
}

/// A valid closed mesh: a convex one (a regular octahedron, a box, an icosphere) under a random
/// invertible affine map with positive determinant, or a star-shaped one (an icosphere with
/// random radii per vertex), as (name, vertices, faces counter-clockwise from outside).
fn valid_mesh() -> impl Strategy<Value = (String, Vec<DVec3>, Vec<[usize; 3]>)> {
    let affine = (rotation(), rotation(), (0.2f64..3.0, 0.2f64..3.0, 0.2f64..3.0), (-20.0f64..20.0, -20.0f64..20.0, -20.0f64..20.0))
        .prop_map(|(q1, q2, (a, b, c), (x, y, z))| (DMat3::from_quat(q1) * DMat3::from_diagonal(DVec3::new(a, b, c)) * DMat3::from_quat(q2), DVec3::new(x, y, z)));
    let base = prop_oneof![Just(0usize), Just(1), Just(2), Just(3)];
    (base, affine, prop::collection::vec(0.7f64..1.3, 42)).prop_map(|(which, (m, t), radii)| {
        let (name, v, f) = match which {
            0 => ("octahedron", octahedron().0, octahedron().1),
            1 => {
                let c = cube(DVec3::ZERO, DVec3::ONE);
                ("box", c.verts, c.faces)
            }
            2 => {
                let c = icosphere(1);
                ("icosphere", c.verts, c.faces)
            }
            _ => {
                let c = icosphere(1);
                let v = c.verts.iter().zip(&radii).map(|(p, r)| *p * *r).collect();
                ("star-shaped icosphere", v, c.faces)
            }
        };
        let v = v.iter().map(|p| m * *p + t).collect();
        (name.to_string(), v, f)
    })
}

/// Checks that a 2D error names elements that exist and are what it says.
fn truthful2(pos: &[f64], e: &CageError) -> Result<(), TestCaseError> {
    let n = pos.len() / 2;
    let msg = e.to_string();
    prop_assert!(!msg.is_empty());
    match e {
        CageError::BadLength { len, multiple, .. } => prop_assert!(*len == pos.len() && !pos.len().is_multiple_of(*multiple)),
        CageError::TooFewVertices { count, min } => prop_assert!(*count == n && n < *min),
        CageError::NonFinite { vertex } => {
            prop_assert!(*vertex < n && !(pos[2 * vertex].is_finite() && pos[2 * vertex + 1].is_finite()), "{msg}");
            prop_assert!(msg.contains(&vertex.to_string()));
        }
        CageError::ZeroLengthEdge { a, b } => prop_assert!(*a < n && *b < n && *b == (a + 1) % n, "{msg}"),
        CageError::SelfIntersection { edge_a, edge_b } => {
            prop_assert!(edge_a.0 < n && edge_b.0 < n && edge_a.1 == (edge_a.0 + 1) % n && edge_b.1 == (edge_b.0 + 1) % n, "{msg}")
        }
        other => prop_assert!(false, "2D validator returned a 3D-only error {other:?}"),
    }
    Ok(())
}

/// Checks that a 3D error names elements that exist and are what it says.
fn truthful3(pos: &[f64], faces: &[u32], e: &CageError) -> Result<(), TestCaseError> {
    let (nv, nf) = (pos.len() / 3, faces.len() / 3);
    let msg = e.to_string();
    prop_assert!(!msg.is_empty());
    match e {
        CageError::BadLength { len, multiple, .. } => prop_assert!((*len == pos.len() || *len == faces.len()) && !len.is_multiple_of(*multiple)),
        CageError::TooFewVertices { count, .. } => prop_assert!(*count == nv && nv < 4),
        CageError::TooFewFaces { count } => prop_assert!(*count == nf && nf < 4),
        CageError::NonFinite { vertex } => prop_assert!(*vertex < nv && pos[3 * vertex..3 * vertex + 3].iter().any(|x| !x.is_finite()), "{msg}"),
        CageError::IndexOutOfRange { face, index, vertex_count } => {
            prop_assert!(*face < nf && *vertex_count == nv && *index >= nv as u64, "{msg}");
            prop_assert!(faces[3 * face..3 * face + 3].iter().any(|i| *i as u64 == *index), "{msg}");
        }
        CageError::DegenerateFace { face } => prop_assert!(*face < nf, "{msg}"),
        CageError::DuplicateVertex { a, b } => prop_assert!(a < b && *b < nv, "{msg}"),
        CageError::UnusedVertex { vertex } => prop_assert!(*vertex < nv && !faces.contains(&(*vertex as u32)), "{msg}"),
        CageError::NonManifoldEdge { a, b, faces: k } => prop_assert!(a < b && *b < nv && *k > 2, "{msg}"),
        CageError::OpenEdges { edges, count } => prop_assert!(!edges.is_empty() && edges.len() <= 8 && *count >= edges.len(), "{msg}"),
        CageError::InconsistentOrientation { face_a, face_b } => prop_assert!(face_a < face_b && *face_b < nf, "{msg}"),
        CageError::ZeroVolume => {}
        CageError::VertexCountMismatch { .. } | CageError::ZeroLengthEdge { .. } => prop_assert!(false, "3D validator returned {e:?}"),
        // Faces that cross or touch (the 3D form of self-intersection): the message names them.
        _ => prop_assert!(e.code() == "self-intersection" && msg.contains("face"), "{msg}"),
    }
    Ok(())
}

// ---------------------------------------------------------------- 2D

#[test]
fn cage2_never_panics_and_errors_are_typed_and_truthful() {
    let input = prop::collection::vec(coordinate(), 0..24);
    check("Cage2::new on arbitrary arrays", 1500, input, |pos| {
        match Cage2::new(&pos) {
            Ok(c) => {
                prop_assert_eq!(c.len(), pos.len() / 2);
                prop_assert!(pos.iter().all(|x| x.is_finite()));
                prop_assert_eq!(c.reoriented, twice_signed_area(&c.verts) < 0.0);
                prop_assert!(c.diameter.is_finite() || pos.iter().any(|x| x.abs() > 1e300));
            }
            Err(e) => {
                prop_assert!(CODES_2D.contains(&e.code()), "unknown code {}", e.code());
                truthful2(&pos, &e)?;
            }
        }
        Ok(())
    });
}

#[test]
fn cage2_accepts_convex_and_star_polygons_and_reports_reversal() {
    let poly = prop_oneof![convex_polygon(), star_polygon()];
    check("valid polygons accepted, either orientation", 600, (poly, any::<bool>()), |(mut v, reverse)| {
        if reverse {
            v.reverse();
        }
        let c = Cage2::new(&flat2(&v)).map_err(|e| TestCaseError::fail(format!("rejected: {e}")))?;
        prop_assert_eq!(c.reoriented, reverse);
        let n = c.len();
        for k in 0..n {
            let want = if reverse { ((k + 1) % n, k) } else { (k, (k + 1) % n) };
            prop_assert_eq!(c.edge(k), want);
        }
        // Through `edge`, the polygon is counter-clockwise either way.
        let area: f64 = (0..n).map(|k| {
            let (a, b) = c.edge(k);
            c.verts[a].perp_dot(c.verts[b])
        }).sum();
        prop_assert!(area > 0.0);
        Ok(())
    });
}

#[test]
fn cage2_rejects_convex_polygons_with_two_swapped_neighbours() {
    // Swapping neighbours i, i+1 of a convex polygon (n ≥ 4) makes the chords
    // v_{i−1} v_{i+1} and v_i v_{i+2} edges, which cross.
    let input = convex_polygon().prop_filter("n ≥ 4", |v| v.len() >= 4).prop_flat_map(|v| {
        let n = v.len();
        (Just(v), 0..n)
    });
    check("swapped neighbours self-intersect", 300, input, |(mut v, i)| {
        let n = v.len();
        v.swap(i, (i + 1) % n);
        let e = Cage2::new(&flat2(&v)).err();
        prop_assert!(matches!(e, Some(CageError::SelfIntersection { .. })), "got {e:?}");
        Ok(())
    });
}

// ---------------------------------------------------------------- 3D

#[test]
fn cage3_never_panics_and_errors_are_typed_and_truthful() {
    let input = (0usize..10, 0usize..12, 0usize..3, 0usize..3).prop_flat_map(|(nv, nf, extra_p, extra_f)| {
        let np = 3 * nv + if extra_p == 2 { 1 } else { 0 };
        let ni = 3 * nf + if extra_f == 2 { 2 } else { 0 };
        (prop::collection::vec(coordinate(), np), prop::collection::vec(face_index(nv as u32), ni))
    });
    check("Cage3::new on arbitrary arrays", 1500, input, |(pos, faces)| {
        match Cage3::new(&pos, &faces) {
            Ok(c) => {
                prop_assert_eq!((c.len(), c.face_count()), (pos.len() / 3, faces.len() / 3));
                prop_assert!(c.volume_of(&c.verts) > 0.0);
            }
            Err(e) => {
                prop_assert!(CODES_3D.contains(&e.code()), "unknown code {}", e.code());
                truthful3(&pos, &faces, &e)?;
            }
        }
        Ok(())
    });
}

/// Malformed meshes close to valid ones: a valid mesh with random indices replaced and
/// random coordinates overwritten (the arbitrary arrays above rarely come near a closed mesh).
#[test]
fn cage3_near_valid_meshes_never_panic() {
    let input = (valid_mesh(), prop::collection::vec((any::<prop::sample::Index>(), face_index(12)), 0..4), prop::collection::vec((any::<prop::sample::Index>(), coordinate()), 0..3));
    check("Cage3::new on corrupted meshes", 600, input, |((_, v, f), index_edits, coord_edits)| {
        let (mut pos, mut faces) = (flat3(&v), idx(&f));
        for (i, x) in &index_edits {
            let k = i.index(faces.len());
            faces[k] = *x;
        }
        for (i, x) in &coord_edits {
            let k = i.index(pos.len());
            pos[k] = *x;
        }
        if let Err(e) = Cage3::new(&pos, &faces) {
            prop_assert!(CODES_3D.contains(&e.code()), "unknown code {}", e.code());
            truthful3(&pos, &faces, &e)?;
        }
        Ok(())
    });
}

#[test]
fn cage3_accepts_valid_meshes_and_reports_inside_out_ones() {
    check("valid meshes accepted, either orientation", 300, (valid_mesh(), any::<bool>()), |((name, v, mut f), inside_out)| {
        if inside_out {
            for t in &mut f {
                t.swap(1, 2);
            }
        }
        let c = Cage3::new(&flat3(&v), &idx(&f)).map_err(|e| TestCaseError::fail(format!("{name} rejected: {e}")))?;
        prop_assert_eq!(c.reoriented, inside_out, "{}", name);
        prop_assert!(c.volume_of(&c.verts) > 0.0);
        // Stored faces are the input's, with the orientation made outward.
        for (k, t) in f.iter().enumerate() {
            let want = if inside_out { [t[0], t[2], t[1]] } else { *t };
            prop_assert_eq!(c.faces[k], want);
        }
        let centroid = v.iter().sum::<DVec3>() / v.len() as f64;
        prop_assert!(c.contains(centroid), "{} does not contain its vertex centroid", name);
        prop_assert!((c.winding_number(centroid) - 1.0).abs() < 1e-9);
        Ok(())
    });
}

#[derive(Debug, Clone)]
enum Mutation {
    ReverseOneFace(prop::sample::Index),
    DuplicateFace(prop::sample::Index),
    RemoveFace(prop::sample::Index),
    NonFiniteVertex(prop::sample::Index, f64),
    IndexOutOfRange(prop::sample::Index, u32),
    UnusedVertex,
    MoveVertexOntoAnother(prop::sample::Index, prop::sample::Index),
    TruncateFaces,
    TruncatePositions,
    Flatten,
}

fn mutation() -> impl Strategy<Value = Mutation> {
    use prop::sample::Index;
    prop_oneof![
        any::<Index>().prop_map(Mutation::ReverseOneFace),
        any::<Index>().prop_map(Mutation::DuplicateFace),
        any::<Index>().prop_map(Mutation::RemoveFace),
        (any::<Index>(), prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)]).prop_map(|(i, x)| Mutation::NonFiniteVertex(i, x)),
        (any::<Index>(), 0u32..1000).prop_map(|(i, k)| Mutation::IndexOutOfRange(i, k)),
        Just(Mutation::UnusedVertex),
        (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::MoveVertexOntoAnother(a, b)),
        Just(Mutation::TruncateFaces),
        Just(Mutation::TruncatePositions),
        Just(Mutation::Flatten),
    ]
}

#[test]
fn cage3_single_mutations_give_the_error_that_names_them() {
    check("one mutation, one error", 600, (valid_mesh(), mutation()), |((name, mut v, mut f), m)| {
        let nv = v.len();
        let mut pos_extra: Option<f64> = None;
        let mut truncate_faces = false;
        let expected: &[&str] = match &m {
            Mutation::ReverseOneFace(i) => {
                let k = i.index(f.len());
                f[k].swap(0, 1);
                &["inconsistent-orientation"]
            }
            Mutation::DuplicateFace(i) => {
                let t = f[i.index(f.len())];
                f.push(t);
                &["non-manifold-edge"]
            }
            Mutation::RemoveFace(i) => {
                let k = i.index(f.len());
                f.remove(k);
                &["open-edges"]
            }
            Mutation::NonFiniteVertex(i, x) => {
                v[i.index(nv)].y = *x;
                &["non-finite"]
            }
            Mutation::IndexOutOfRange(i, k) => {
                let j = i.index(3 * f.len());
                f[j / 3][j % 3] = nv + *k as usize;
                &["index-out-of-range"]
            }
            Mutation::UnusedVertex => {
                v.push(v.iter().sum::<DVec3>() / nv as f64 + DVec3::new(0.01, 0.02, 0.03));
                &["unused-vertex"]
            }
            Mutation::MoveVertexOntoAnother(a, b) => {
                let (a, b) = (a.index(nv), b.index(nv));
                if a == b {
                    return Ok(());
                }
                v[a] = v[b];
                // Sharing a face, the two make it degenerate; otherwise they are duplicates.
                &["degenerate-face", "duplicate-vertex"]
            }
            Mutation::TruncateFaces => {
                truncate_faces = true;
                &["bad-length"]
            }
            Mutation::TruncatePositions => {
                pos_extra = Some(1.0);
                &["bad-length"]
            }
            Mutation::Flatten => {
                for p in &mut v {
                    p.z = 0.0;
                }
                &["degenerate-face", "duplicate-vertex", "self-intersection", "zero-volume"]
            }
        };
        let mut pos = flat3(&v);
        if let Some(x) = pos_extra {
            pos.push(x);
        }
        let mut faces = idx(&f);
        if truncate_faces {
            faces.pop();
        }
        match Cage3::new(&pos, &faces) {
            Ok(_) => prop_assert!(false, "{name} after {m:?} was accepted"),
            Err(e) => {
                prop_assert!(expected.contains(&e.code()), "{name} after {m:?}: {e} (code {}), expected {expected:?}", e.code());
                truthful3(&pos, &faces, &e)?;
            }
        }
        Ok(())
    });
}

// ---------------------------------------------------------------- 3D queries

fn point_in(lo: f64, hi: f64) -> impl Strategy<Value = DVec3> {
    (lo..hi, lo..hi, lo..hi).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

/// Winding number and `contains` against the exact answer on the L-block, and on an
/// icosphere (1 inside, 0 outside, `contains` inside 0.9 and not outside 1.0).
#[test]
fn winding_number_and_contains() {
    let l = l_block(1);
    let s = icosphere(2);
    check("winding number and contains", 400, (point_in(-0.5, 2.5), point_in(-1.5, 1.5)), |(x, y)| {
        let w = l.winding_number(x);
        let inside = l_block_inside(x);
        prop_assert!((w - if inside { 1.0 } else { 0.0 }).abs() < 1e-12, "L-block winding {} at {:?}", w, x);
        prop_assert_eq!(l.contains(x), inside, "L-block contains at {:?}", x);
        let ws = s.winding_number(y);
        let expect = if s.contains(y) { 1.0 } else { 0.0 };
        prop_assert!((ws - expect).abs() < 1e-12, "icosphere winding {} at {:?}", ws, y);
        if y.length() < 0.9 {
            prop_assert!(s.contains(y));
        }
        if y.length() > 1.0 {
            prop_assert!(!s.contains(y));
        }
        Ok(())
    });
}

/// The distance to the boundary of a box equals the closed-form distance.
#[test]
fn boundary_distance_is_exact() {
    let hi = DVec3::new(1.0, 2.0, 3.0);
    let c = cube(DVec3::ZERO, hi);
    check("box boundary distance", 200, point_in(-1.0, 4.0), |x| {
        let expect = if x.cmpgt(DVec3::ZERO).all() && x.cmplt(hi).all() {
            x.min_element().min((hi - x).min_element())
        } else {
            (x - x.clamp(DVec3::ZERO, hi)).length()
        };
        let d = c.boundary_distance(x);
        prop_assert!((d - expect).abs() < 1e-14, "distance {} vs {} at {:?}", d, expect, x);
        Ok(())
    });
}

/// The fast clearance test of `contains` answers exactly `boundary_distance(x) > eps`, also
/// for thresholds just above and below the true distance and for points whose foot on a
/// face plane lies outside the face (where the plane is closer than the triangle).
#[test]
fn farther_than_agrees_with_the_exact_distance() {
    let c = cube(DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0));
    check("farther_than vs boundary_distance", 400, (point_in(-1.0, 4.0), 0.0f64..3.0), |(x, f)| {
        let d = c.boundary_distance(x);
        for eps in [d * 0.999, d * 1.001, d * 0.5, d * 2.0, 1e-12, f] {
            prop_assert_eq!(c.farther_than(x, eps), d > eps, "x {:?}, distance {}, eps {}", x, d, eps);
        }
        Ok(())
    });
}

/// A rigid motion of a valid mesh moves the queries with it: winding number and
/// `contains` at the moved point are those at the original point.
#[test]
fn queries_follow_rigid_motions() {
    let base = l_block(0);
    let input = (rotation(), point_in(-5.0, 5.0), point_in(-0.5, 2.5));
    check("winding number under rigid motions", 200, input, |(q, t, x)| {
        let moved: Vec<DVec3> = base.verts.iter().map(|p| q * *p + t).collect();
        let c = Cage3::new(&flat3(&moved), &idx(&base.faces)).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let d = base.boundary_distance(x);
        prop_assume!(d > 1e-9);
        prop_assert_eq!(c.contains(q * x + t), l_block_inside(x));
        prop_assert!((c.boundary_distance(q * x + t) - d).abs() < 1e-12);
        Ok(())
    });
}

// ---------------------------------------------------------------- 3D self-intersection

#[test]
fn sort_and_sweep_finds_every_pair_that_brute_force_finds() {
    // Four boxes at random places (many overlap) and one icosphere.
    let boxes = prop::collection::vec((point_in(0.0, 2.0), 0.3f64..1.0), 4);
    check("sort and sweep = brute force", 40, (boxes, point_in(0.0, 3.0)), |(boxes, at)| {
        let mut parts: Vec<Cage3> = boxes.iter().map(|(lo, s)| cube(*lo, *lo + DVec3::splat(*s))).collect();
        let mut ico = icosphere(1);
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
        prop_assert_eq!(&pairs, &brute);
        prop_assert_eq!(count, brute.len());
        // The parts alone are valid: every pair is between two parts.
        let part_of = |f: usize| if f < 48 { f / 12 } else { 4 };
        prop_assert!(pairs.iter().all(|&(f, g)| part_of(f) != part_of(g)));
        // The union is a valid cage exactly when no faces meet.
        match Cage3::new(&pos, &idx) {
            Ok(_) => prop_assert!(brute.is_empty(), "{} meeting face pairs accepted", brute.len()),
            Err(e) => {
                prop_assert!(!brute.is_empty(), "rejected without meeting faces: {e}");
                prop_assert_eq!(e.code(), "self-intersection", "{}", e);
            }
        }
        Ok(())
    });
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

/// A random direction (uniform: rejection from the unit ball).
fn unit() -> impl Strategy<Value = DVec3> {
    point_in(-1.0, 1.0).prop_filter("in the unit ball", |v| v.length() > 0.1 && v.length() <= 1.0).prop_map(|v| v.normalize())
}

/// A triangle: a centre in the unit box and three corners at distance 0.4 from it.
fn triangle() -> impl Strategy<Value = [DVec3; 3]> {
    (point_in(0.0, 1.0), unit(), unit(), unit()).prop_map(|(c, a, b, d)| [c + a * 0.4, c + b * 0.4, c + d * 0.4])
}

#[test]
fn triangle_test_agrees_with_sampled_distance() {
    let (crossing, apart) = (Cell::new(0), Cell::new(0));
    check("triangle test vs sampled distance", 3000, (triangle(), triangle()), |(a, b)| {
        let v = [a[0], a[1], a[2], b[0], b[1], b[2]];
        let got = faces_intersect(&v, [0, 1, 2], [3, 4, 5], 1e-12);
        // Sampling both ways: the true distance is within one sampling step (≤ 0.8/60 of an
        // edge) of the smaller sampled figure. Decide only the clear cases.
        let d = sampled_distance(a, b, 60).min(sampled_distance(b, a, 60));
        if d > 0.03 {
            prop_assert!(!got, "triangles {d:.3} apart reported as meeting");
            apart.set(apart.get() + 1);
        } else if certainly_crossing(a, b, 12) || certainly_crossing(b, a, 12) {
            prop_assert!(got, "crossing triangles not reported");
            crossing.set(crossing.get() + 1);
        }
        Ok(())
    });
    assert!(crossing.get() > 100 && apart.get() > 100, "too few decided cases: {} crossing, {} apart", crossing.get(), apart.get());
}
