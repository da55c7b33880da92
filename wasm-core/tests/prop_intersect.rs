//! Property tests of the 3D self-intersection check (`intersect3`):
//! - the sort and sweep over face boxes finds exactly the pairs a test of every pair finds,
//!   on random overlapping boxes and an icosphere, and `Cage3::new` rejects the union exactly
//!   when there is such a pair;
//! - the triangle test agrees with an independent sampled distance on random triangle pairs
//!   (decided only where the sampling is conclusive: clearly apart, or certainly crossing).
//!
//! Seeds: see `prop_support` (fixed, `PROPTEST_RNG_SEED` overrides, printed on failure).

mod common;
mod prop_support;

use common::shapes3::{cube, icosphere};
use glam::DVec3;
use prop_support::check;
use proptest::prelude::*;
use somigliana_core::cage3::Cage3;
use somigliana_core::intersect3::{face_intersections, faces_intersect, point_triangle_distance};
use std::cell::Cell;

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

fn point(lo: f64, hi: f64) -> impl Strategy<Value = DVec3> {
    (lo..hi, lo..hi, lo..hi).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

#[test]
fn sort_and_sweep_finds_every_pair_that_brute_force_finds() {
    // Four boxes at random places (many overlap) and one icosphere.
    let boxes = prop::collection::vec((point(0.0, 2.0), 0.3f64..1.0), 4);
    check("sort and sweep = brute force", 40, (boxes, point(0.0, 3.0)), |(boxes, at)| {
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
    point(-1.0, 1.0).prop_filter("in the unit ball", |v| v.length() > 0.1 && v.length() <= 1.0).prop_map(|v| v.normalize())
}

/// A triangle: a centre in the unit box and three corners at distance 0.4 from it.
fn triangle() -> impl Strategy<Value = [DVec3; 3]> {
    (point(0.0, 1.0), unit(), unit(), unit()).prop_map(|(c, a, b, d)| [c + a * 0.4, c + b * 0.4, c + d * 0.4])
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
