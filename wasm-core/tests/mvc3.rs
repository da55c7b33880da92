//! 3D mean value coordinates: partition of unity, linear reproduction (inside convex and
//! non-convex cages, near the boundary, in face planes, and outside), positivity inside
//! convex cages, interpolation on the cage, and agreement with brute-force quadrature.
//!
//! Random points: prop_coords.rs.

#![allow(clippy::needless_range_loop)]

use glam::DVec3;
use somigliana_core::cage3::Cage3;
use somigliana_core::coords::mvc3::mvc3_point;

// ---------------------------------------------------------------- helpers

mod common;
use common::quad;
use common::shapes3::*;


fn coords(cage: &Cage3, x: DVec3) -> Vec<f64> {
    let mut w = vec![0.0; cage.len()];
    mvc3_point(&cage.verts, &cage.faces, x, &mut w);
    assert!(w.iter().all(|c| c.is_finite()), "non-finite coordinate at {x:?}");
    w
}

/// (|Σλ − 1|, |Σλ v − x| / diameter) at x.
fn errors(cage: &Cage3, x: DVec3) -> (f64, f64) {
    let w = coords(cage, x);
    let y: DVec3 = w.iter().zip(&cage.verts).map(|(c, v)| *c * *v).sum();
    ((w.iter().sum::<f64>() - 1.0).abs(), (y - x).length() / cage.diameter)
}

// Reproduction and positivity at random points and near faces of the box, the icosphere,
// the L-block and random cages: prop_coords.rs.

/// Inside points in the planes that carry the reflex faces of the (rotated) L-block, outside
/// those faces, and points near those planes; inside points close to the reflex edge and to
/// the side faces, in those planes. The faces whose plane holds x are skipped, and no
/// cancellation may show near them.
#[test]
fn l_block_face_planes() {
    let base = l_block(1);
    let q = glam::DQuat::from_axis_angle(DVec3::new(0.3, -1.0, 0.7).normalize(), 0.77);
    let t = DVec3::new(0.31, -0.77, 1.3);
    let verts: Vec<DVec3> = base.verts.iter().map(|p| q * *p + t).collect();
    let c = build(&verts, &base.faces);
    let mut worst: f64 = 0.0;
    let mut count = 0;
    for &(px, py) in &[(1.0, 0.5), (1.0, 0.9), (0.5, 1.0), (0.2, 1.0), (1.0, 0.1), (0.9, 1.0)] {
        for z in [0.5, 0.1, 0.25, 0.9] {
            for off in [0.0, 1e-14, -1e-13, 1e-12, -1e-10, 1e-8, -1e-6, 1e-4] {
                let local = if px == 1.0 { DVec3::new(px + off, py, z) } else { DVec3::new(px, py + off, z) };
                let x = q * local + t;
                assert!(c.contains(x));
                worst = worst.max(errors(&c, x).1);
                count += 1;
            }
        }
    }
    for k in 2..12 {
        let e = 10f64.powi(-k);
        for &(px, py) in &[(1.0, 1.0 - e), (1.0 - e, 1.0), (1.0, e), (e, 1.0)] {
            for z in [0.5, 0.1, e, 1.0 - e] {
                let x = q * DVec3::new(px, py, z) + t;
                worst = worst.max(errors(&c, x).1);
                count += 1;
            }
        }
    }
    println!("l-block face planes: {count} points, reproduction {worst:.1e}");
    assert!(worst <= 1e-13, "reproduction {worst:.2e} in or near face planes");
}

// Outside convex cages, interpolation on the cage, barycentric coordinates in a tetrahedron:
// prop_coords.rs.

/// The unnormalized weight of vertex i is Σ_t ∫_t Γ_i (n·r)/r⁴ dA (the hat function over the
/// unit sphere, divided by the distance); compare the normalized coordinates with a
/// brute-force quadrature of that integral on a cube, inside and outside.
#[test]
fn matches_quadrature_on_a_cube() {
    let cage = cube(DVec3::new(-0.5, -0.4, -0.3), DVec3::new(0.6, 0.5, 0.4));
    for x in [DVec3::new(0.1, 0.05, 0.0), DVec3::new(0.55, -0.3, 0.35), DVec3::new(-0.45, 0.45, 0.1), DVec3::new(1.5, 0.7, -0.9), DVec3::new(0.1, 0.1, 0.401)] {
        let mut w = vec![0.0; cage.len()];
        for f in &cage.faces {
            let v = f.map(|i| cage.verts[i]);
            let nn = (v[1] - v[0]).cross(v[2] - v[0]);
            let a2 = nn.length();
            let n = nn / a2;
            let bary = |y: DVec3, j: usize| (v[(j + 2) % 3] - v[(j + 1) % 3]).cross(y - v[(j + 1) % 3]).dot(n) / a2;
            let acc = quad::triangle::<3>(v, x, &|y, w| {
                let r = y - x;
                let l2 = r.length_squared();
                let k = n.dot(r) / (l2 * l2) * w;
                [bary(y, 0) * k, bary(y, 1) * k, bary(y, 2) * k]
            });
            for j in 0..3 {
                w[f[j]] += acc[j];
            }
        }
        let sum: f64 = w.iter().sum();
        let got = coords(&cage, x);
        for i in 0..cage.len() {
            let expect = w[i] / sum;
            assert!((got[i] - expect).abs() < 1e-10, "x = {x:?}, coordinate {i}: {} vs quadrature {expect}", got[i]);
        }
    }
}
