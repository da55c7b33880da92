//! 3D mean value coordinates: partition of unity, linear reproduction (inside convex and
//! non-convex cages, near the boundary, in face planes, and outside), positivity inside
//! convex cages, interpolation on the cage, and agreement with brute-force quadrature.
//!
//! Random cases are named by their seed in the assert messages (splitmix64, below).

#![allow(clippy::needless_range_loop)]

use glam::DVec3;
use somigliana_core::cage3::Cage3;
use somigliana_core::coords::mvc3::mvc3_point;
use somigliana_core::kernels::gauss::gauss_legendre01;

// ---------------------------------------------------------------- helpers

mod common;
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

fn check_inside(name: &str, cage: &Cage3, seed: u64, convex: bool, tol: [f64; 4]) {
    let mut rng = SplitMix64(seed);
    let (lo, hi) = cage.verts.iter().fold((DVec3::splat(f64::MAX), DVec3::splat(f64::MIN)), |(l, h), p| (l.min(*p), h.max(*p)));
    let mut worst = [(0.0f64, 0.0f64); 4];
    let mut min_coord = f64::INFINITY;
    let mut count = 0;
    while count < 60 {
        let x = rng.vec_in(lo, hi);
        if !cage.contains(x) {
            continue;
        }
        count += 1;
        let e = errors(cage, x);
        worst[0] = (worst[0].0.max(e.0), worst[0].1.max(e.1));
        min_coord = min_coord.min(coords(cage, x).iter().cloned().fold(f64::INFINITY, f64::min));
    }
    for (slot, delta) in [(1, 1e-2), (2, 1e-4), (3, 1e-6)] {
        for _ in 0..40 {
            let x = near_face_point(cage, &mut rng, delta);
            let e = errors(cage, x);
            worst[slot] = (worst[slot].0.max(e.0), worst[slot].1.max(e.1));
            min_coord = min_coord.min(coords(cage, x).iter().cloned().fold(f64::INFINITY, f64::min));
        }
    }
    println!("{name}: (pou, reproduction) random {:.1e} {:.1e}; 1e-2 {:.1e} {:.1e}; 1e-4 {:.1e} {:.1e}; 1e-6 {:.1e} {:.1e}; min coordinate {min_coord:.2e}",
        worst[0].0, worst[0].1, worst[1].0, worst[1].1, worst[2].0, worst[2].1, worst[3].0, worst[3].1);
    for (i, label) in ["random", "1e-2", "1e-4", "1e-6"].iter().enumerate() {
        assert!(worst[i].0 <= 1e-13, "{name}: partition of unity {:.2e} at {label} (seed {seed})", worst[i].0);
        assert!(worst[i].1 <= tol[i], "{name}: reproduction {:.2e} at {label} (seed {seed})", worst[i].1);
    }
    if convex {
        assert!(min_coord > 0.0, "{name}: negative coordinate {min_coord} inside a convex cage (seed {seed})");
    }
}

#[test]
fn cube_reproduction_and_positivity() {
    let c = cube(DVec3::new(-0.3, 0.1, 0.2), DVec3::new(0.7, 1.3, 0.9));
    check_inside("cube", &c, 0x3EED_0001, true, [1e-13, 1e-13, 1e-13, 1e-12]);
}

#[test]
fn icosphere_reproduction_and_positivity() {
    let c = icosphere(2);
    check_inside("icosphere", &c, 0x3EED_0002, true, [1e-13, 1e-13, 1e-13, 1e-12]);
}

#[test]
fn l_block_reproduction() {
    let c = l_block(1);
    check_inside("l-block", &c, 0x3EED_0003, false, [1e-13, 1e-13, 1e-13, 1e-12]);
}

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

/// Outside a convex cage the coordinates are still defined and reproduce linear functions.
#[test]
fn outside_convex_reproduction() {
    let mut rng = SplitMix64(0x3EED_0004);
    let sphere = icosphere(1);
    let cube = cube(DVec3::splat(-1.0), DVec3::splat(1.0));
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        let x = rng.unit() * rng.range(1.01, 5.0);
        worst = worst.max(errors(&sphere, x).1);
        let y = rng.unit() * rng.range(1.8, 6.0);
        if !cube.contains(y) && cube.boundary_distance(y) > 1e-3 {
            worst = worst.max(errors(&cube, y).1);
        }
    }
    println!("outside: reproduction {worst:.1e}");
    assert!(worst <= 1e-12, "outside reproduction {worst:.2e} (seed 0x3EED_0004)");
}

/// On the cage the coordinates reduce to linear interpolation: δ at a vertex, linear along
/// an edge, barycentric on a face; and they approach those values continuously.
#[test]
fn interpolation_on_the_cage() {
    let mut rng = SplitMix64(0x3EED_0005);
    for cage in [icosphere(1), l_block(1), cube(DVec3::ZERO, DVec3::new(1.0, 2.0, 0.5))] {
        let normals = cage.normals_of(&cage.verts);
        for i in (0..cage.len()).step_by(3) {
            let w = coords(&cage, cage.verts[i]);
            for (j, c) in w.iter().enumerate() {
                assert_eq!(*c, if i == j { 1.0 } else { 0.0 }, "vertex {i}, coordinate {j}");
            }
        }
        for (k, f) in cage.faces.iter().enumerate().step_by(2) {
            // On an edge.
            let t = rng.range(0.05, 0.95);
            let (a, b) = (f[0], f[1]);
            let x = cage.verts[a] * (1.0 - t) + cage.verts[b] * t;
            let w = coords(&cage, x);
            for (j, c) in w.iter().enumerate() {
                let expect = if j == a { 1.0 - t } else if j == b { t } else { 0.0 };
                assert!((c - expect).abs() < 1e-12, "edge {a}-{b} at t = {t}: coordinate {j} = {c}, expected {expect} (seed 0x3EED_0005)");
            }
            // On the face, and at 1e-9 of its size inside and outside.
            let (s, u) = (rng.range(0.1, 0.9), rng.range(0.1, 0.9));
            let bary = [1.0 - s, s * (1.0 - u), s * u];
            let y: DVec3 = (0..3).map(|j| cage.verts[f[j]] * bary[j]).sum();
            for (off, tol) in [(0.0, 1e-12), (1e-9, 1e-7), (-1e-9, 1e-7), (1e-12, 1e-10)] {
                let x = y + normals[k] * (off * face_size(&cage, k));
                let w = coords(&cage, x);
                for (j, c) in w.iter().enumerate() {
                    let expect = (0..3).filter(|&q| f[q] == j).map(|q| bary[q]).sum::<f64>();
                    assert!((c - expect).abs() < tol, "face {k}, offset {off}: coordinate {j} = {c}, expected {expect} (seed 0x3EED_0005)");
                }
            }
        }
    }
}

/// Inside a tetrahedron the coordinates are unique: the barycentric ones.
#[test]
fn tetrahedron_is_barycentric() {
    let v = [DVec3::new(0.1, -0.2, 0.0), DVec3::new(1.3, 0.1, 0.2), DVec3::new(0.2, 1.1, -0.1), DVec3::new(0.4, 0.3, 1.2)];
    let mut f = vec![[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]];
    let cen = (v[0] + v[1] + v[2] + v[3]) / 4.0;
    for t in f.iter_mut() {
        let n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
        if n.dot(v[t[0]] - cen) < 0.0 {
            t.swap(1, 2);
        }
    }
    let cage = build(&v, &f);
    let mut rng = SplitMix64(0x3EED_0006);
    for _ in 0..50 {
        let mut b = [rng.f64(), rng.f64(), rng.f64(), rng.f64()];
        let s: f64 = b.iter().sum();
        b.iter_mut().for_each(|x| *x /= s);
        let x: DVec3 = (0..4).map(|i| v[i] * b[i]).sum();
        let w = coords(&cage, x);
        for i in 0..4 {
            assert!((w[i] - b[i]).abs() < 1e-13, "coordinate {i}: {} vs {} (seed 0x3EED_0006)", w[i], b[i]);
        }
    }
}

/// The unnormalized weight of vertex i is Σ_t ∫_t Γ_i (n·r)/r⁴ dA (the hat function over the
/// unit sphere, divided by the distance); compare the normalized coordinates with a
/// brute-force quadrature of that integral on a cube, inside and outside.
#[test]
fn matches_quadrature_on_a_cube() {
    const ETA: f64 = 5.0;
    let rule = gauss_legendre01(10);
    let cage = cube(DVec3::new(-0.5, -0.4, -0.3), DVec3::new(0.6, 0.5, 0.4));
    fn rec(p: [DVec3; 3], x: DVec3, depth: u32, leaf: &dyn Fn([DVec3; 3]) -> [f64; 3], acc: &mut [f64; 3]) {
        let cen = (p[0] + p[1] + p[2]) / 3.0;
        let rad = p.iter().map(|q| (*q - cen).length()).fold(0.0, f64::max);
        if depth > 0 && (x - cen).length() - rad < ETA * 2.0 * rad {
            let m = [0.5 * (p[0] + p[1]), 0.5 * (p[1] + p[2]), 0.5 * (p[2] + p[0])];
            for q in [[p[0], m[0], m[2]], [m[0], p[1], m[1]], [m[2], m[1], p[2]], [m[0], m[1], m[2]]] {
                rec(q, x, depth - 1, leaf, acc);
            }
        } else {
            let s = leaf(p);
            for j in 0..3 {
                acc[j] += s[j];
            }
        }
    }
    for x in [DVec3::new(0.1, 0.05, 0.0), DVec3::new(0.55, -0.3, 0.35), DVec3::new(-0.45, 0.45, 0.1), DVec3::new(1.5, 0.7, -0.9), DVec3::new(0.1, 0.1, 0.401)] {
        let mut w = vec![0.0; cage.len()];
        for f in &cage.faces {
            let v = f.map(|i| cage.verts[i]);
            let nn = (v[1] - v[0]).cross(v[2] - v[0]);
            let a2 = nn.length();
            let n = nn / a2;
            let bary = |y: DVec3, j: usize| (v[(j + 2) % 3] - v[(j + 1) % 3]).cross(y - v[(j + 1) % 3]).dot(n) / a2;
            let leaf = |p: [DVec3; 3]| {
                let jac = (p[1] - p[0]).cross(p[2] - p[0]).length();
                let mut s = [0.0; 3];
                for (u, wu) in rule.0.iter().zip(&rule.1) {
                    for (t, wt) in rule.0.iter().zip(&rule.1) {
                        let y = p[0] + ((p[1] - p[0]) * (1.0 - t) + (p[2] - p[0]) * *t) * *u;
                        let r = y - x;
                        let l2 = r.length_squared();
                        let k = n.dot(r) / (l2 * l2) * wu * wt * u * jac;
                        for (j, sj) in s.iter_mut().enumerate() {
                            *sj += bary(y, j) * k;
                        }
                    }
                }
                s
            };
            let mut acc = [0.0; 3];
            rec(v, x, 40, &leaf, &mut acc);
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
