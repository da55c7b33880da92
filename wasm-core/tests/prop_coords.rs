//! Property tests of the coordinates: partition of unity and linear reproduction at random
//! interior points (random points of the box, points at 1e-1 … 1e-6 of an edge or face inside
//! from it) of random convex and star-shaped cages and of the fixed test cages, for
//! Somigliana (every ν), Green and mean value coordinates in 2D and 3D; positivity of MVC in
//! convex cages; Green's Σφ = 0 and MVC's reproduction outside; MVC's interpolation on the
//! cage and barycentric coordinates in a tetrahedron; Green's face stretch under similarities.
//!
//! Seeds: see `prop_support` (fixed, `PROPTEST_RNG_SEED` overrides, printed on failure).

mod common;
mod prop_support;

use common::shapes3::{cube, icosphere, l_block, l_block_inside};
use glam::{DMat2, DMat3, DVec2, DVec3};
use prop_support::check;
use prop_support::geometry::*;
use proptest::prelude::*;
use somigliana_core::cage2::Cage2;
use somigliana_core::cage3::Cage3;
use somigliana_core::coords::green2::green2_point;
use somigliana_core::coords::green3::{green3_point, green3_stretch};
use somigliana_core::coords::mvc2::mvc2_point;
use somigliana_core::coords::mvc3::mvc3_point;
use somigliana_core::coords::{somigliana2, somigliana3};
use somigliana_core::kernels::kelvin::rest_traction;

const NUS: [f64; 3] = [0.0, 0.3, 0.45];

// ---------------------------------------------------------------- 2D

/// A 2D cage: one of the fixed test polygons (square, hexagon, L-shape, star) or a random
/// convex or star-shaped one, under a random similarity, in either orientation; with its
/// name and whether it is convex.
fn cage2() -> impl Strategy<Value = (String, Vec<DVec2>, bool)> {
    let fixed = (0usize..4).prop_map(|i| {
        let (name, v) = common::polygons().swap_remove(i);
        (name.to_string(), v, name == "square" || name == "hexagon")
    });
    let shape = prop_oneof![
        fixed,
        convex_polygon(14).prop_map(|v| ("random convex".to_string(), v, true)),
        star_polygon(14).prop_map(|v| ("random star-shaped".to_string(), v, false)),
    ];
    (shape, sim2(0.2..5.0, 10.0), any::<bool>()).prop_map(|((name, v, convex), s, reverse)| {
        let mut w: Vec<DVec2> = v.iter().map(|p| s.apply(*p)).collect();
        if reverse {
            w.reverse();
        }
        (format!("{name}{}", if reverse { " (reversed)" } else { "" }), w, convex)
    })
}

fn build2(v: &[DVec2]) -> Result<Cage2, TestCaseError> {
    Cage2::new(&flat2(v)).map_err(|e| TestCaseError::fail(format!("test cage rejected: {e}")))
}

const DELTAS2: &[f64] = &[1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6];

/// Somigliana 2D: Σ T_i = I and Σ T_i v_i + Σ (K n)_k c_d = x, for ν = 0, 0.3, 0.45.
#[test]
fn somigliana2_partition_of_unity_and_reproduction() {
    let input = (cage2(), prop::collection::vec(probe2(DELTAS2), 24));
    check("Somigliana 2D partition of unity and reproduction", 160, input, |((name, v, _), probes)| {
        let cage = build2(&v)?;
        let n = cage.len();
        let n0 = cage.normals_of(&cage.verts);
        for (x, d) in place2(&cage, &probes) {
            let (mut vo, mut fo) = (vec![0.0; 4 * n], vec![0.0; 3 * n]);
            somigliana2::somigliana2_point(&cage, x, &mut vo, &mut fo);
            for nu in NUS {
                let cd = rest_traction(2, nu);
                let mut sum = DMat2::ZERO;
                let mut rep = DVec2::ZERO;
                for i in 0..n {
                    let t = somigliana2::recombine(&vo[4 * i..4 * i + 4], nu);
                    sum += t;
                    rep += t * cage.verts[i];
                }
                for k in 0..n {
                    rep += somigliana2::face_kn(&fo[3 * k..3 * k + 3], n0[k], nu) * cd;
                }
                let pou = (sum - DMat2::IDENTITY).to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
                prop_assert!(pou <= 1e-10, "{name}, ν {nu}, x {x:?} δ {d}: partition of unity error {pou:e}");
                let err = (rep - x).length();
                prop_assert!(err <= 1e-10 * cage.diameter, "{name}, ν {nu}, x {x:?} δ {d}: reproduction error {err:e}");
            }
        }
        Ok(())
    });
}

/// Green 2D: Σφ = 1 and Σ φ_i v_i + Σ ψ_k n_k = x.
#[test]
fn green2_partition_of_unity_and_reproduction() {
    let input = (cage2(), prop::collection::vec(probe2(DELTAS2), 24));
    check("Green 2D partition of unity and reproduction", 160, input, |((name, v, _), probes)| {
        let cage = build2(&v)?;
        let n = cage.len();
        let normals = cage.normals_of(&cage.verts);
        for (x, d) in place2(&cage, &probes) {
            let (mut phi, mut psi) = (vec![0.0; n], vec![0.0; n]);
            green2_point(&cage, x, &mut phi, &mut psi);
            let sum: f64 = phi.iter().sum();
            prop_assert!((sum - 1.0).abs() < 1e-10, "{name} x {x:?} δ {d}: Σφ − 1 = {:e}", sum - 1.0);
            let mut rep = DVec2::ZERO;
            for i in 0..n {
                rep += cage.verts[i] * phi[i] + normals[i] * psi[i];
            }
            prop_assert!((rep - x).length() < 1e-10 * cage.diameter, "{name} x {x:?} δ {d}: reproduction error {:e}", (rep - x).length());
        }
        Ok(())
    });
}

/// MVC 2D: Σw = 1 and Σ w_i v_i = x inside (and, for the fixed polygons, at random points
/// around them); w > 0 inside convex cages.
#[test]
fn mvc2_reproduction_and_positivity() {
    let outside = prop::collection::vec((-6.0f64..6.0, -6.0f64..6.0), 8);
    let input = (cage2(), prop::collection::vec(probe2(&[1e-2, 1e-5]), 24), outside);
    check("MVC 2D reproduction and positivity", 160, input, |((name, v, convex), probes, outside)| {
        let cage = build2(&v)?;
        let n = cage.len();
        let mut pts: Vec<(DVec2, f64)> = place2(&cage, &probes);
        // Outside the cage the weights may sum to nearly zero for general polygons; the fixed
        // ones are checked there, as before.
        if !name.starts_with("random") {
            pts.extend(outside.iter().map(|(x, y)| (cage.verts[0] + DVec2::new(*x, *y) * cage.diameter / 3.0, f64::NAN)));
        }
        for (x, d) in pts {
            let mut w = vec![0.0; n];
            mvc2_point(&cage.verts, x, &mut w);
            let sum: f64 = w.iter().sum();
            prop_assert!((sum - 1.0).abs() < 1e-9, "{name} x {x:?}: Σw − 1 = {:e}", sum - 1.0);
            let rep: DVec2 = (0..n).map(|i| cage.verts[i] * w[i]).sum();
            prop_assert!((rep - x).length() < 1e-9 * cage.diameter.max(x.length()), "{name} x {x:?} δ {d}: MVC reproduction {:e}", (rep - x).length());
            if convex && cage.contains(x) {
                prop_assert!(w.iter().all(|v| *v > 0.0), "{name}: MVC not positive inside a convex cage at {x:?}: {w:?}");
            }
        }
        Ok(())
    });
}

// ---------------------------------------------------------------- 3D

/// A 3D cage: the fixed test cages (a box, the icosphere of level 2, the L-block, whose
/// reflex faces' planes cut through the interior, a torus) under a random rigid motion, or a
/// random convex or star-shaped mesh; with its name and whether it is convex.
fn cage3() -> impl Strategy<Value = (String, Cage3, bool)> {
    let fixed = (0usize..4, sim3(1.0..1.0001, 3.0)).prop_map(|(i, s)| {
        let (name, c, convex) = match i {
            0 => ("box", cube(DVec3::new(-0.3, 0.1, 0.2), DVec3::new(0.7, 1.3, 0.9)), true),
            1 => ("icosphere", icosphere(2), true),
            2 => ("l-block", l_block(1), false),
            _ => {
                let (v, f) = torus(12, 8, 1.0, 0.4);
                ("torus", Cage3::new(&flat3(&v), &idx(&f)).expect("torus"), false)
            }
        };
        let v: Vec<DVec3> = c.verts.iter().map(|p| s.apply(*p)).collect();
        (name.to_string(), v, c.faces, convex)
    });
    prop_oneof![fixed, random_mesh()].prop_map(|(name, v, f, convex)| {
        let c = Cage3::new(&flat3(&v), &idx(&f)).unwrap_or_else(|e| panic!("{name}: test cage rejected: {e}"));
        (name, c, convex)
    })
}

const DELTAS3: &[f64] = &[1e-2, 1e-4, 1e-6];
/// Near edges and vertices (where two or more faces' closed forms nearly cancel).
const CORNER_DELTAS3: &[f64] = &[1e-2, 1e-4];

/// The worst (partition of unity, reproduction / diameter) errors at `pts` by `errors`.
fn check3(name: &str, cage: &Cage3, pts: &[(DVec3, f64)], tol_pou: f64, tol_rep: &dyn Fn(f64) -> f64, errors: &dyn Fn(DVec3) -> Vec<(f64, f64)>) -> Result<(), TestCaseError> {
    for (x, d) in pts {
        for (pou, rep) in errors(*x) {
            prop_assert!(pou <= tol_pou, "{name}: partition of unity {pou:.2e} at {x:?} (δ {d})");
            prop_assert!(rep <= tol_rep(*d), "{name}: reproduction {rep:.2e} at {x:?} (δ {d}, diameter {})", cage.diameter);
        }
    }
    Ok(())
}

/// Green 3D: Σφ = 1 and Σ φ_i v_i + Σ ψ_k n_k = x, all coordinates finite.
#[test]
fn green3_partition_of_unity_and_reproduction() {
    let input = (cage3(), prop::collection::vec(probe3(DELTAS3), 20));
    check("Green 3D partition of unity and reproduction", 120, input, |((name, cage, _), probes)| {
        let normals = cage.normals_of(&cage.verts);
        let pts = place3(&cage, &probes);
        check3(&name, &cage, &pts, 1e-12, &|_| 1e-12, &|x| {
            let (mut phi, mut psi) = (vec![0.0; cage.len()], vec![0.0; cage.face_count()]);
            green3_point(&cage.verts, &cage.faces, x, &mut phi, &mut psi);
            let y: DVec3 = phi.iter().zip(&cage.verts).map(|(p, v)| *p * *v).sum::<DVec3>() + psi.iter().zip(&normals).map(|(p, n)| *p * *n).sum::<DVec3>();
            let finite = phi.iter().chain(&psi).all(|c| c.is_finite());
            vec![((phi.iter().sum::<f64>() - 1.0).abs(), if finite { (y - x).length() / cage.diameter } else { f64::INFINITY })]
        })
    });
}

/// MVC 3D: Σλ = 1 and Σ λ_i v_i = x; λ > 0 inside convex cages.
#[test]
fn mvc3_reproduction_and_positivity() {
    let input = (cage3(), prop::collection::vec(probe3(DELTAS3), 20));
    check("MVC 3D reproduction and positivity", 120, input, |((name, cage, convex), probes)| {
        let pts = place3(&cage, &probes);
        for (x, d) in &pts {
            let mut w = vec![0.0; cage.len()];
            mvc3_point(&cage.verts, &cage.faces, *x, &mut w);
            prop_assert!(w.iter().all(|c| c.is_finite()), "{name}: non-finite coordinate at {x:?}");
            let y: DVec3 = w.iter().zip(&cage.verts).map(|(c, v)| *c * *v).sum();
            let pou = (w.iter().sum::<f64>() - 1.0).abs();
            let rep = (y - *x).length() / cage.diameter;
            let tol = if *d == 1e-6 { 1e-12 } else { 1e-13 };
            prop_assert!(pou <= 1e-13, "{name}: partition of unity {pou:.2e} at {x:?} (δ {d})");
            prop_assert!(rep <= tol, "{name}: reproduction {rep:.2e} at {x:?} (δ {d})");
            if convex {
                prop_assert!(w.iter().all(|c| *c > 0.0), "{name}: negative coordinate inside a convex cage at {x:?}");
            }
        }
        Ok(())
    });
}

/// Somigliana 3D: Σ T_i = I and Σ T_i v_i + Σ (K n)_k c_d = x, for ν = 0, 0.3, 0.45, at
/// random points and near faces, edges and vertices.
#[test]
fn somigliana3_partition_of_unity_and_reproduction() {
    let input = (cage3(), prop::collection::vec(probe3_all(DELTAS3, CORNER_DELTAS3), 12));
    check("Somigliana 3D partition of unity and reproduction", 100, input, |((name, cage, _), probes)| {
        let (nv, nf) = (cage.len(), cage.face_count());
        let n0 = cage.normals_of(&cage.verts);
        let pts = place3(&cage, &probes);
        check3(&name, &cage, &pts, 1e-9, &|_| 1e-9, &|x| {
            let (mut v, mut f) = (vec![0.0; 9 * nv], vec![0.0; 4 * nf]);
            somigliana3::somigliana3_point(&cage.verts, &cage.faces, x, &mut v, &mut f);
            NUS.iter()
                .map(|&nu| {
                    let cd = rest_traction(3, nu);
                    let mut sum = DMat3::ZERO;
                    let mut rep = DVec3::ZERO;
                    for i in 0..nv {
                        let t = somigliana3::recombine(&v[9 * i..9 * i + 9], nu);
                        sum += t;
                        rep += t * cage.verts[i];
                    }
                    for k in 0..nf {
                        rep += somigliana3::face_kn(&f[4 * k..4 * k + 4], n0[k], nu) * cd;
                    }
                    let pou = (sum - DMat3::IDENTITY).to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    (pou, (rep - x).length() / cage.diameter)
                })
                .collect()
        })
    });
}

/// `contains` agrees with the exact inside test of the fixed cages at random points.
#[test]
fn contains_agrees_with_the_fixed_cages() {
    let l = l_block(1);
    check("contains on the L-block", 200, (0.0f64..2.0, 0.0f64..2.0, 0.0f64..1.0), |(x, y, z)| {
        let p = DVec3::new(x, y, z);
        prop_assume!(l.boundary_distance(p) > 1e-9);
        prop_assert_eq!(l.contains(p), l_block_inside(p));
        Ok(())
    });
}

fn unit() -> impl Strategy<Value = DVec3> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_filter("direction", |(x, y, z)| {
        let l = (x * x + y * y + z * z).sqrt();
        l > 0.1 && l <= 1.0
    })
    .prop_map(|(x, y, z)| DVec3::new(x, y, z).normalize())
}

/// Outside a closed cage the solid angles cancel: Σφ = 0, and every ψ is positive
/// (Green coordinates reproduce only inside; this checks the sign conventions).
#[test]
fn green3_outside_sum_is_zero() {
    let c = icosphere(1);
    check("Green 3D outside", 60, (unit(), 1.05f64..4.0), |(u, r)| {
        let x = u * r;
        let (mut phi, mut psi) = (vec![0.0; c.len()], vec![0.0; c.face_count()]);
        green3_point(&c.verts, &c.faces, x, &mut phi, &mut psi);
        let s: f64 = phi.iter().sum();
        prop_assert!(s.abs() < 1e-12, "Σφ = {s} outside at {x:?}");
        prop_assert!(psi.iter().all(|p| *p > 0.0));
        Ok(())
    });
}

/// Outside a convex cage MVC are still defined and reproduce linear functions.
#[test]
fn mvc3_outside_convex_reproduction() {
    let sphere = icosphere(1);
    let cube = cube(DVec3::splat(-1.0), DVec3::splat(1.0));
    check("MVC 3D outside convex cages", 100, (unit(), 1.01f64..5.0, unit(), 1.8f64..6.0), |(u, r, v, q)| {
        let err = |c: &Cage3, x: DVec3| {
            let mut w = vec![0.0; c.len()];
            mvc3_point(&c.verts, &c.faces, x, &mut w);
            let y: DVec3 = w.iter().zip(&c.verts).map(|(a, p)| *a * *p).sum();
            (y - x).length() / c.diameter
        };
        let e = err(&sphere, u * r);
        prop_assert!(e <= 1e-12, "icosphere: outside reproduction {e:.2e} at {:?}", u * r);
        let y = v * q;
        if !cube.contains(y) && cube.boundary_distance(y) > 1e-3 {
            let e = err(&cube, y);
            prop_assert!(e <= 1e-12, "cube: outside reproduction {e:.2e} at {y:?}");
        }
        Ok(())
    });
}

/// On the cage MVC reduce to linear interpolation: linear along an edge, barycentric on a
/// face and at 1e-9 / 1e-12 of its size off it.
#[test]
fn mvc3_interpolation_on_the_cage() {
    let cages = [icosphere(1), l_block(1), cube(DVec3::ZERO, DVec3::new(1.0, 2.0, 0.5))];
    let input = (0usize..3, any::<prop::sample::Index>(), 0.05f64..0.95, 0.1f64..0.9, 0.1f64..0.9);
    check("MVC 3D interpolation on the cage", 150, input, |(ci, face, t, s, u)| {
        let cage = &cages[ci];
        let normals = cage.normals_of(&cage.verts);
        let k = face.index(cage.face_count());
        let f = cage.faces[k];
        let coords = |x: DVec3| {
            let mut w = vec![0.0; cage.len()];
            mvc3_point(&cage.verts, &cage.faces, x, &mut w);
            w
        };
        let (a, b) = (f[0], f[1]);
        let w = coords(cage.verts[a] * (1.0 - t) + cage.verts[b] * t);
        for (j, c) in w.iter().enumerate() {
            let expect = if j == a { 1.0 - t } else if j == b { t } else { 0.0 };
            prop_assert!((c - expect).abs() < 1e-12, "cage {ci} edge {a}-{b} at t = {t}: coordinate {j} = {c}, expected {expect}");
        }
        let bary = [1.0 - s, s * (1.0 - u), s * u];
        let y: DVec3 = (0..3).map(|j| cage.verts[f[j]] * bary[j]).sum();
        for (off, tol) in [(0.0, 1e-12), (1e-9, 1e-7), (-1e-9, 1e-7), (1e-12, 1e-10)] {
            let w = coords(y + normals[k] * (off * face_size(cage, k)));
            for (j, c) in w.iter().enumerate() {
                let expect = (0..3).filter(|&q| f[q] == j).map(|q| bary[q]).sum::<f64>();
                prop_assert!((c - expect).abs() < tol, "cage {ci} face {k}, offset {off}: coordinate {j} = {c}, expected {expect}");
            }
        }
        Ok(())
    });
}

/// Inside a tetrahedron the coordinates are unique: MVC are the barycentric ones.
#[test]
fn mvc3_tetrahedron_is_barycentric() {
    let v = [DVec3::new(0.1, -0.2, 0.0), DVec3::new(1.3, 0.1, 0.2), DVec3::new(0.2, 1.1, -0.1), DVec3::new(0.4, 0.3, 1.2)];
    let mut f = vec![[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]];
    let cen = (v[0] + v[1] + v[2] + v[3]) / 4.0;
    for t in f.iter_mut() {
        if (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).dot(v[t[0]] - cen) < 0.0 {
            t.swap(1, 2);
        }
    }
    let cage = common::shapes3::build(&v, &f);
    check("MVC 3D in a tetrahedron", 100, prop::array::uniform4(0.0f64..1.0).prop_filter("inside", |b| b.iter().sum::<f64>() > 1e-3), |b| {
        let s: f64 = b.iter().sum();
        let b = b.map(|x| x / s);
        let x: DVec3 = (0..4).map(|i| v[i] * b[i]).sum();
        let mut w = vec![0.0; 4];
        mvc3_point(&cage.verts, &cage.faces, x, &mut w);
        for i in 0..4 {
            prop_assert!((w[i] - b[i]).abs() < 1e-13, "coordinate {i}: {} vs {}", w[i], b[i]);
        }
        Ok(())
    });
}

/// Green's face stretch is 1 under rotations and reflections and s under similarities.
#[test]
fn green3_stretch_under_similarities() {
    let corner = (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_map(|(x, y, z)| DVec3::new(x, y, z));
    let tri = [corner.clone(), corner.clone(), corner].prop_filter("non-degenerate", |t| (t[1] - t[0]).cross(t[2] - t[0]).length() > 1e-3);
    check("Green 3D stretch", 100, (tri, sim3(0.1..4.0, 5.0)), |(rest, sim)| {
        let rot = rest.map(|p| sim.q * p + sim.t);
        let similar = rest.map(|p| sim.apply(p));
        let e1 = (green3_stretch(rest, rot) - 1.0).abs();
        let e2 = (green3_stretch(rest, similar) - sim.s).abs() / sim.s;
        prop_assert!(e1 < 1e-12 && e2 < 1e-12, "rotation {e1:.2e}, similarity {e2:.2e}");
        let mirrored = rest.map(|p| DVec3::new(-p.x, p.y, p.z));
        prop_assert!((green3_stretch(rest, mirrored) - 1.0).abs() < 1e-12);
        Ok(())
    });
}

/// The 3D Somigliana coordinates are covariant under similarities x ↦ s R x + t: the
/// symmetric part Q_i of a vertex's numbers becomes R Q_i Rᵀ and its axial vector R w_i; a
/// face's numbers (scalar, vector) become (s·scalar, s R vector). Scales from 0.01 to 1000.
#[test]
fn somigliana3_coordinates_are_similarity_covariant() {
    let scale = (-2.0f64..3.0).prop_map(|e| 10f64.powf(e));
    let input = (cage3(), (rotation(), scale, -3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0), prop::collection::vec(probe3(DELTAS3), 4));
    check("Somigliana 3D similarity covariance", 60, input, |((name, cage, _), (q, s, tx, ty, tz), probes)| {
        let r = DMat3::from_quat(q);
        let t = DVec3::new(tx, ty, tz);
        let map = |p: DVec3| r * p * s + t;
        let mapped: Vec<DVec3> = cage.verts.iter().map(|p| map(*p)).collect();
        let (nv, nf) = (cage.len(), cage.face_count());
        let closed = |v: &[DVec3], x: DVec3| {
            let (mut a, mut b) = (vec![0.0; 9 * nv], vec![0.0; 4 * nf]);
            somigliana3::somigliana3_point(v, &cage.faces, x, &mut a, &mut b);
            (a, b)
        };
        let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (x, d) in place3(&cage, &probes) {
            let (av, af) = closed(&cage.verts, x);
            let (bv, bf) = closed(&mapped, map(x));
            let (scale_v, scale_f) = (max_abs(&av), max_abs(&af));
            for i in 0..nv {
                let o = &av[9 * i..9 * i + 9];
                let m = DMat3::from_cols_array(&[o[0], o[3], o[4], o[3], o[1], o[5], o[4], o[5], o[2]]);
                let qr = r * m * r.transpose();
                let wr = r * DVec3::new(o[6], o[7], o[8]);
                let expect = [qr.x_axis.x, qr.y_axis.y, qr.z_axis.z, qr.y_axis.x, qr.z_axis.x, qr.z_axis.y, wr.x, wr.y, wr.z];
                let err = expect.iter().zip(&bv[9 * i..9 * i + 9]).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale_v;
                prop_assert!(err < 1e-11, "{name}, scale {s}, x {x:?} (δ {d}), vertex {i}: {err:.2e}");
            }
            for k in 0..nf {
                let o = &af[4 * k..4 * k + 4];
                let g = r * DVec3::new(o[1], o[2], o[3]) * s;
                let expect = [o[0] * s, g.x, g.y, g.z];
                let err = expect.iter().zip(&bf[4 * k..4 * k + 4]).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / (scale_f * s);
                prop_assert!(err < 1e-11, "{name}, scale {s}, x {x:?} (δ {d}), face {k}: {err:.2e}");
            }
        }
        Ok(())
    });
}
