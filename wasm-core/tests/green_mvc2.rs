//! 2D Green coordinates: the closed form against quadrature (reproduction, partition of unity
//! and MVC at random points: prop_coords.rs).

#![allow(clippy::needless_range_loop)]

mod common;

use common::{flat2, polygons};
use glam::DVec2;
use somigliana_core::cage2::Cage2;
use somigliana_core::coords::green2::green2_point;
use somigliana_core::kernels::gauss::{fixed, gauss_legendre01};
use std::f64::consts::PI;

// Reproduction and partition of unity near the cage (Green), and MVC reproduction inside and
// outside with positivity in convex cages, at random points: prop_coords.rs.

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
