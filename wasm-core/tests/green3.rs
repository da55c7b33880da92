//! 3D Green coordinates: partition of unity and linear reproduction inside convex and
//! non-convex cages (random points, near-boundary points, points in face planes), agreement
//! with brute-force adaptive quadrature on single triangles, and the face stretch.
//!
//! Random points and similarities: prop_coords.rs.

#![allow(clippy::needless_range_loop)]

use glam::DVec3;
use somigliana_core::cage3::Cage3;
use somigliana_core::coords::green3::{green3_point, green3_stretch, green3_triangle};
use std::f64::consts::PI;

// ---------------------------------------------------------------- helpers

mod common;
use common::quad;
use common::shapes3::*;

/// Errors of the coordinates at `x`: (|Σφ − 1|, |Σφ v + Σψ n − x| / diameter).
fn errors(cage: &Cage3, x: DVec3) -> (f64, f64) {
    let (mut phi, mut psi) = (vec![0.0; cage.len()], vec![0.0; cage.face_count()]);
    green3_point(&cage.verts, &cage.faces, x, &mut phi, &mut psi);
    let normals = cage.normals_of(&cage.verts);
    let mut y = DVec3::ZERO;
    for (p, v) in phi.iter().zip(&cage.verts) {
        y += *p * *v;
    }
    for (p, n) in psi.iter().zip(&normals) {
        y += *p * *n;
    }
    assert!(phi.iter().chain(&psi).all(|c| c.is_finite()), "non-finite coordinate at {x:?}");
    ((phi.iter().sum::<f64>() - 1.0).abs(), (y - x).length() / cage.diameter)
}


// Partition of unity and reproduction at random points and near faces of the box, the
// icosphere, the L-block and random cages: prop_coords.rs.

/// Above vertices and edges (along the averaged normals), and inside points lying exactly
/// in the planes of the reflex faces of the L-block (outside those faces).
#[test]
fn special_points() {
    let c = l_block(1);
    let normals = c.normals_of(&c.verts);
    let vf = c.vertex_faces();
    let mut worst: (f64, f64) = (0.0, 0.0);
    let mut tried = 0;
    for delta in [1e-2, 1e-4] {
        for (i, faces) in vf.iter().enumerate() {
            let n: DVec3 = faces.iter().map(|&k| normals[k]).sum::<DVec3>().normalize();
            let x = c.verts[i] - n * (delta * face_size(&c, faces[0]));
            if c.contains(x) {
                let e = errors(&c, x);
                worst = (worst.0.max(e.0), worst.1.max(e.1));
                tried += 1;
            }
        }
        for (k, f) in c.faces.iter().enumerate() {
            for s in 0..3 {
                let (a, b) = (f[s], f[(s + 1) % 3]);
                let g = c.faces.iter().position(|g| g.contains(&a) && g.contains(&b) && g != f).unwrap();
                let n = (normals[k] + normals[g]).normalize();
                let x = 0.5 * (c.verts[a] + c.verts[b]) - n * (delta * face_size(&c, k));
                if c.contains(x) {
                    let e = errors(&c, x);
                    worst = (worst.0.max(e.0), worst.1.max(e.1));
                    tried += 1;
                }
            }
        }
    }
    // Exactly in the planes x = 1 and y = 1 that carry the reflex faces.
    for &(px, py) in &[(1.0, 0.5), (1.0, 0.999), (0.5, 1.0), (0.2, 1.0), (1.0, 1e-3), (0.999, 1.0)] {
        for z in [0.5, 1e-3, 0.25, 0.999] {
            let x = DVec3::new(px, py, z);
            assert!(c.contains(x));
            let e = errors(&c, x);
            worst = (worst.0.max(e.0), worst.1.max(e.1));
            tried += 1;
        }
    }
    println!("special points: {tried} points, pou {:.1e}, reproduction {:.1e}", worst.0, worst.1);
    assert!(tried > 300);
    assert!(worst.0 <= 1e-11 && worst.1 <= 1e-11, "special points: {worst:?}");
}

// Σφ = 0 outside the cage: prop_coords.rs.

/// A similarity of the cage, applied with the stretch s_k, maps x to s R x + t.
#[test]
fn similarity_deformation() {
    let c = icosphere(1);
    let (s, axis, angle, t) = (1.7, DVec3::new(1.0, -2.0, 0.5).normalize(), 0.9, DVec3::new(0.3, -1.0, 2.0));
    let rot = glam::DQuat::from_axis_angle(axis, angle);
    let def: Vec<DVec3> = c.verts.iter().map(|v| s * (rot * *v) + t).collect();
    let dn = c.normals_of(&def);
    let stretch: Vec<f64> = c.faces.iter().map(|f| green3_stretch(f.map(|i| c.verts[i]), f.map(|i| def[i]))).collect();
    for x in [DVec3::new(0.1, 0.2, -0.3), DVec3::new(0.0, 0.0, 0.9), DVec3::new(-0.5, 0.4, 0.2)] {
        let (mut phi, mut psi) = (vec![0.0; c.len()], vec![0.0; c.face_count()]);
        green3_point(&c.verts, &c.faces, x, &mut phi, &mut psi);
        let mut y = DVec3::ZERO;
        for i in 0..c.len() {
            y += phi[i] * def[i];
        }
        for k in 0..c.face_count() {
            y += psi[k] * stretch[k] * dn[k];
        }
        let expect = s * (rot * x) + t;
        assert!((y - expect).length() < 1e-12, "{y:?} vs {expect:?}");
    }
}

// ---------------------------------------------------------------- quadrature oracle

/// Brute-force `(1/4π)[∫Γ_0 (n·r)/r³, ∫Γ_1 (n·r)/r³, ∫Γ_2 (n·r)/r³, ∫1/r]` over triangle abc
/// (`common::quad::triangle`).
fn oracle(a: DVec3, b: DVec3, c: DVec3, x: DVec3) -> [f64; 4] {
    let nn = (b - a).cross(c - a);
    let a2 = nn.length();
    let n = nn / a2;
    let v = [a, b, c];
    let bary = |y: DVec3, j: usize| (v[(j + 2) % 3] - v[(j + 1) % 3]).cross(y - v[(j + 1) % 3]).dot(n) / a2;
    let acc = quad::triangle::<4>([a, b, c], x, &|y, w| {
        let r = y - x;
        let l = r.length();
        let dl = n.dot(r) / (l * l * l) * w;
        [bary(y, 0) * dl, bary(y, 1) * dl, bary(y, 2) * dl, w / l]
    });
    acc.map(|s| s / (4.0 * PI))
}

#[test]
fn single_triangles_match_quadrature() {
    let tris = [
        [DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.2, 0.9, 0.0)],
        [DVec3::new(0.3, -0.2, 0.5), DVec3::new(1.1, 0.4, 0.1), DVec3::new(-0.4, 0.8, 0.9)],
        // elongated
        [DVec3::new(0.0, 0.0, 0.0), DVec3::new(3.0, 0.1, 0.0), DVec3::new(1.5, 0.4, 0.2)],
    ];
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for (ti, &[a, b, c]) in tris.iter().enumerate() {
        let n = (b - a).cross(c - a).normalize();
        let size = (b - a).length().max((c - b).length()).max((a - c).length());
        let cen = (a + b + c) / 3.0;
        let mut pts = Vec::new();
        for h in [1e-6, 1e-3, 0.3, 5.0] {
            for sign in [-1.0, 1.0] {
                let off = n * (sign * h * size);
                pts.push(cen + off); // above the interior
                pts.push(a + off); // above a vertex
                pts.push(0.5 * (b + c) + off); // above an edge
                pts.push(a + (a - cen) * 0.5 + off); // beyond a vertex
                pts.push(0.5 * (a + b) + (0.5 * (a + b) - c) * 0.01 + off); // just beyond an edge
            }
        }
        // In the face plane, outside the triangle.
        for t in [1e-3, 0.1, 2.0] {
            pts.push(0.5 * (a + b) + (0.5 * (a + b) - c) * t);
            pts.push(a + (a - cen) * t);
        }
        // On the extension of an edge line.
        pts.push(b + (b - a) * 0.3);
        for x in pts {
            let (phi, psi) = green3_triangle(a, b, c, x);
            let q = oracle(a, b, c, x);
            let got = [phi[0], phi[1], phi[2], psi];
            let scale = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for j in 0..4 {
                let err = (got[j] - q[j]).abs() / scale;
                worst = worst.max(err);
                assert!(err < 1e-9, "triangle {ti}, x = {x:?}, component {j}: closed {} vs quadrature {} (rel {err:.2e})", got[j], q[j]);
            }
            checked += 1;
        }
    }
    println!("single triangles: {checked} points, worst relative difference to quadrature {worst:.1e}");
}

// ---------------------------------------------------------------- stretch

/// Shear and anisotropic stretch (rotations, reflections and similarities: prop_coords.rs).
#[test]
fn stretch_shear() {
    // In-plane shear (1 k; 0 1) and anisotropic stretch diag(σ1, σ2) of a triangle in a
    // rotated plane: ‖F‖² = 2 + k², resp. σ1² + σ2².
    let q = glam::DQuat::from_axis_angle(DVec3::new(0.3, 1.0, -0.4).normalize(), 1.1);
    let rest2 = [DVec3::new(0.1, 0.2, 0.0), DVec3::new(1.3, -0.1, 0.0), DVec3::new(0.4, 0.9, 0.0)];
    let rest = rest2.map(|p| q * p);
    for k in [0.0, 0.3, -1.2, 4.0] {
        let sheared = rest2.map(|p| q * DVec3::new(p.x + k * p.y, p.y, 0.0));
        let expect = (1.0 + 0.5 * k * k).sqrt();
        assert!((green3_stretch(rest, sheared) - expect).abs() < 1e-12, "shear {k}");
    }
    for (s1, s2) in [(2.0, 0.5), (1.0, 3.0), (0.1, 0.1)] {
        let stretched = rest2.map(|p| DVec3::new(s1 * p.x, s2 * p.y, 7.0));
        let expect = (0.5 * (s1 * s1 + s2 * s2)).sqrt();
        assert!((green3_stretch(rest, stretched) - expect).abs() < 1e-12, "stretch {s1} {s2}");
    }
}
