//! 2D Green and mean value coordinates: reproduction of linear functions, partition of
//! unity near the cage, Green's closed form against quadrature, MVC outside the cage.

#![allow(clippy::needless_range_loop)]

mod common;

use common::{flat2, interior_points, polygons, Rng};
use glam::DVec2;
use somigliana_core::cage2::Cage2;
use somigliana_core::coords::green2::green2_point;
use somigliana_core::coords::mvc2::mvc2_point;
use somigliana_core::kernels::gauss::{fixed, gauss_legendre01};
use std::f64::consts::PI;

#[test]
fn green_reproduces_linear_functions_near_the_cage_seed_31() {
    let mut rng = Rng(31);
    for (name, poly) in polygons() {
        let cage = Cage2::new(&flat2(&poly)).unwrap();
        let n = cage.len();
        let normals = cage.normals_of(&cage.verts);
        for (x, d) in interior_points(&cage, &mut rng, 20, &[1e-2, 1e-4, 1e-6]) {
            let (mut phi, mut psi) = (vec![0.0; n], vec![0.0; n]);
            green2_point(&cage, x, &mut phi, &mut psi);
            let sum: f64 = phi.iter().sum();
            assert!((sum - 1.0).abs() < 1e-10, "{name} x {x:?} δ {d}: Σφ − 1 = {:e}", sum - 1.0);
            // x = Σ φ_i v_i + Σ ψ_k n_k, and any affine f(x) = A x + b likewise.
            let mut rep = DVec2::ZERO;
            for i in 0..n {
                rep += cage.verts[i] * phi[i];
                rep += normals[i] * psi[i];
            }
            assert!((rep - x).length() < 1e-10 * cage.diameter, "{name} x {x:?} δ {d}: reproduction error {:e}", (rep - x).length());
        }
    }
}

#[test]
fn green_closed_form_matches_quadrature() {
    let rule = gauss_legendre01(30);
    let (_, poly) = &polygons()[2];
    let cage = Cage2::new(&flat2(poly)).unwrap();
    let n = cage.len();
    for x in [DVec2::new(0.5, 0.5), DVec2::new(0.5, 2.5), DVec2::new(2.9, 0.5)] {
        let (mut phi, mut psi) = (vec![0.0; n], vec![0.0; n]);
        green2_point(&cage, x, &mut phi, &mut psi);
        let (mut qphi, mut qpsi) = (vec![0.0; n], vec![0.0; n]);
        for k in 0..n {
            let (ia, ib) = cage.edge(k);
            let (a, b) = (cage.verts[ia], cage.verts[ib]);
            let len = (b - a).length();
            let nrm = DVec2::new((b - a).y, -(b - a).x) / len;
            // 64 equal pieces of a 30-point rule: the points here are ≥ 0.1 from the edges.
            let g = |s: f64| {
                let y = a + (b - a) * (s / len);
                let r = y - x;
                let dg = nrm.dot(r) / (2.0 * PI * r.length_squared());
                [(1.0 - s / len) * dg, s / len * dg, -r.length().ln() / (2.0 * PI)]
            };
            for p in 0..64 {
                let v = fixed(&g, len * p as f64 / 64.0, len * (p + 1) as f64 / 64.0, &rule);
                qphi[ia] += v[0];
                qphi[ib] += v[1];
                qpsi[k] += v[2];
            }
        }
        for i in 0..n {
            assert!((phi[i] - qphi[i]).abs() < 1e-12, "φ_{i} at {x:?}: {} vs {}", phi[i], qphi[i]);
            assert!((psi[i] - qpsi[i]).abs() < 1e-12, "ψ_{i} at {x:?}: {} vs {}", psi[i], qpsi[i]);
        }
    }
}

#[test]
fn mvc_reproduce_linear_functions_inside_and_outside_seed_37() {
    let mut rng = Rng(37);
    for (name, poly) in polygons() {
        let cage = Cage2::new(&flat2(&poly)).unwrap();
        let n = cage.len();
        let mut pts: Vec<(DVec2, f64)> = interior_points(&cage, &mut rng, 20, &[1e-2, 1e-5]);
        // Outside points too (MVC are defined there; they still reproduce linear functions
        // wherever the weights do not sum to zero).
        for _ in 0..20 {
            pts.push((DVec2::new(rng.range(-6.0, 6.0), rng.range(-6.0, 6.0)), f64::NAN));
        }
        for (x, d) in pts {
            let mut w = vec![0.0; n];
            mvc2_point(&cage.verts, x, &mut w);
            let sum: f64 = w.iter().sum();
            assert!((sum - 1.0).abs() < 1e-9, "{name} x {x:?}: Σw − 1 = {:e}", sum - 1.0);
            let rep: DVec2 = (0..n).map(|i| cage.verts[i] * w[i]).sum();
            assert!((rep - x).length() < 1e-9 * cage.diameter.max(x.length()), "{name} x {x:?} δ {d}: MVC reproduction {:e}", (rep - x).length());
            if cage.contains(x) && name != "star" && name != "l-shape" {
                assert!(w.iter().all(|v| *v > 0.0), "{name}: MVC positive inside a convex cage");
            }
        }
    }
}
