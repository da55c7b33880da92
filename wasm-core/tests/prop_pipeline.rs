//! Property tests of the Somigliana deformation pipeline (docs/math.md#guarantees), for every
//! blend × bulging × σ × ν combination, in 2D and 3D, on the fixed test cages and random
//! convex and star-shaped ones:
//! - identity at rest: the rest cage moves no point;
//! - similarity invariance: a similarity of the rest cage maps every point by it;
//! - equivariance: deform(S(V)) = S(deform(V)) for a random pose V and similarity S;
//! - half turns: a part of the cage turned by 180° (the Cayley map's singularity) gives finite
//!   rotations and points, and an exact half-turn similarity still maps points exactly;
//! - the swept volumes of the faces sum to the volume change; the precompute's rows equal
//!   fresh per-point coordinates; f32 storage stays within 2e-5 of the cage size of f64.
//!
//! Every case precomputes its points once (the coordinates do not depend on the pose or the
//! parameters) and then checks all 54 parameter combinations, each with its own random
//! similarity, so a few cases draw hundreds of similarities.
//!
//! Seeds: see `prop_support` (fixed, `PROPTEST_RNG_SEED` overrides, printed on failure).

mod common;
mod prop_support;

use common::shapes3::{bar_cage, cube, icosphere};
use glam::{DQuat, DVec2, DVec3};
use prop_support::check;
use prop_support::geometry::*;
use proptest::prelude::*;
use somigliana_core::cage3::Cage3;
use somigliana_core::coords::somigliana3::somigliana3_point;
use somigliana_core::deform::somigliana2::pose2;
use somigliana_core::deform::somigliana3::{pose3, swept_volume};
use somigliana_core::deform::{Bulging, Params};
use somigliana_core::engine::{build_coefficients, deform_f64};
use somigliana_core::store::Coordinates;
use somigliana_core::{precompute, AnyCage, Method, Precision, PrecomputeOptions};
use std::f64::consts::PI;

/// Every parameter combination the guarantees are checked for.
fn all_params() -> Vec<Params> {
    let mut v = Vec::new();
    for blend in [0.0, 0.5, 1.0] {
        for bulging in [Bulging::None, Bulging::SolidAngle, Bulging::SweptVolume] {
            for sigma in [0.0, 1.5] {
                for nu in [0.0, 0.3, 0.45] {
                    v.push(Params { nu, blend, bulging, sigma, ..Params::default() });
                }
            }
        }
    }
    v
}
const COMBOS: usize = 54;

fn coords_f64(any: &AnyCage, pts: &[f64]) -> Result<Coordinates, TestCaseError> {
    let n = pts.len() / any.dim();
    let opts = PrecomputeOptions { precision: Precision::F64, ..Default::default() };
    precompute(any, Method::Somigliana, pts, 0..n, opts, None).map_err(|e| TestCaseError::fail(format!("precompute: {e}")))
}

fn deform(any: &AnyCage, coords: &Coordinates, def: &[f64], p: &Params) -> Result<Vec<f64>, TestCaseError> {
    let mut out = vec![0.0; coords.count * any.dim()];
    deform_f64(any, coords, def, p, &mut out).map_err(|e| TestCaseError::fail(format!("deform: {e}")))?;
    Ok(out)
}

// ---------------------------------------------------------------- 3D cages

/// Triangular bipyramid: 5 vertices and 6 faces, so that both the vertex and the face
/// numbers of a row have leftovers after the groups of four.
fn bipyramid_cage() -> Cage3 {
    let p = [1., 0., 0., -0.5, 0.866, 0., -0.5, -0.866, 0., 0., 0., 1.2, 0., 0., -0.9];
    let f = [0, 1, 3, 1, 2, 3, 2, 0, 3, 1, 0, 4, 2, 1, 4, 0, 2, 4];
    Cage3::new(&p, &f).unwrap()
}

/// A 3D cage for the pipeline: the unit cube, the bar, the bipyramid, the icosphere, or a
/// random convex or star-shaped mesh.
fn cage3() -> impl Strategy<Value = (String, Cage3)> {
    let fixed = (0usize..4).prop_map(|i| match i {
        0 => ("cube".to_string(), cube(DVec3::ZERO, DVec3::ONE)),
        1 => ("bar".to_string(), bar_cage()),
        2 => ("bipyramid".to_string(), bipyramid_cage()),
        _ => ("icosphere".to_string(), icosphere(1)),
    });
    let random = random_mesh().prop_map(|(name, v, f, _)| {
        let c = Cage3::new(&flat3(&v), &idx(&f)).unwrap_or_else(|e| panic!("{name}: {e}"));
        (name, c)
    });
    prop_oneof![2 => fixed, 1 => random]
}

/// Points of `samples` (unit-box coordinates) mapped into the cage's box, kept if inside and
/// at least 1e-3 of the cage size from the boundary.
fn inside3(cage: &Cage3, samples: &[(f64, f64, f64)]) -> Vec<f64> {
    let (lo, hi) = bounds3(&cage.verts);
    samples
        .iter()
        .map(|(u, v, w)| lo + (hi - lo) * DVec3::new(*u, *v, *w))
        .filter(|p| cage.contains(*p) && cage.boundary_distance(*p) > 1e-3 * cage.diameter)
        .flat_map(|p| p.to_array())
        .collect()
}

// ---------------------------------------------------------------- 3D guarantees

#[test]
fn similarity_guarantees_3d_for_every_mode() {
    let input = (cage3(), samples3(40), jitter(3 * 64, 0.08), prop::collection::vec(similarity3(), COMBOS));
    check("3D rest, similarity and equivariance for every mode", 12, input, |((name, cage), samples, jit, sims)| {
        let any = AnyCage::D3(cage.clone());
        let pts = inside3(&cage, &samples);
        prop_assume!(pts.len() >= 3 * 4);
        let coords = coords_f64(&any, &pts)?;
        let d = cage.diameter;
        // A generic pose: every vertex moved, and a bend.
        let def: Vec<DVec3> = cage.verts.iter().enumerate().map(|(i, v)| *v + DVec3::from_slice(&jit[(3 * i) % (jit.len() - 2)..]) * d + DVec3::new(0.0, 0.1 * v.x * v.x / d, 0.0)).collect();
        let tol = 1e-9 * d;
        for (p, sim) in all_params().iter().zip(&sims) {
            let tag = format!("{name} {p:?} {sim:?}");
            let rest = deform(&any, &coords, &flat3(&cage.verts), p)?;
            let moved = rest.iter().zip(&pts).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            prop_assert!(moved < tol, "{tag}: the rest pose moved a point by {moved:e}");
            let simcage: Vec<DVec3> = cage.verts.iter().map(|v| sim.apply(*v)).collect();
            let out = deform(&any, &coords, &flat3(&simcage), p)?;
            for i in 0..pts.len() / 3 {
                let want = sim.apply(DVec3::from_slice(&pts[3 * i..]));
                let got = DVec3::from_slice(&out[3 * i..]);
                prop_assert!((got - want).length() < tol * sim.s, "{tag}: similar cage: {got:?} vs {want:?}");
            }
            let base = deform(&any, &coords, &flat3(&def), p)?;
            let moved: Vec<DVec3> = def.iter().map(|v| sim.apply(*v)).collect();
            let out = deform(&any, &coords, &flat3(&moved), p)?;
            for i in 0..pts.len() / 3 {
                let want = sim.apply(DVec3::from_slice(&base[3 * i..]));
                let got = DVec3::from_slice(&out[3 * i..]);
                prop_assert!((got - want).length() < tol * sim.s, "{tag}: equivariance: {got:?} vs {want:?}");
            }
        }
        Ok(())
    });
}

/// The part of the cage on one side of a random plane through its centre turned by π about
/// the plane's normal: relative rotations of 180° are the Cayley map's singularity.
#[test]
fn half_turns_stay_finite_3d() {
    let input = (cage3(), rotation(), samples3(12));
    check("3D half turns give finite rotations and points", 30, input, |((name, cage), q, samples)| {
        let n = q * DVec3::Z;
        let c = cage.verts.iter().sum::<DVec3>() / cage.len() as f64;
        let half = DQuat::from_axis_angle(n, PI);
        let def: Vec<DVec3> = cage.verts.iter().map(|v| if (*v - c).dot(n) > 0.0 { c + half * (*v - c) } else { *v }).collect();
        let any = AnyCage::D3(cage.clone());
        let pts = inside3(&cage, &samples);
        prop_assume!(!pts.is_empty());
        let coords = coords_f64(&any, &pts)?;
        for p in all_params() {
            let pose = pose3(&cage, &def, &p);
            prop_assert!(pose.face_rotation.iter().chain(&pose.vertex_rotation).all(|q| q.is_finite()), "{name} {p:?}: non-finite rotation");
            let out = deform(&any, &coords, &flat3(&def), &p)?;
            prop_assert!(out.iter().all(|x| x.is_finite()), "{name} {p:?}: non-finite point");
            // The whole cage turned by π is a similarity: the points follow exactly.
            let turned: Vec<DVec3> = cage.verts.iter().map(|v| c + half * (*v - c)).collect();
            let out = deform(&any, &coords, &flat3(&turned), &p)?;
            for i in 0..pts.len() / 3 {
                let want = c + half * (DVec3::from_slice(&pts[3 * i..]) - c);
                prop_assert!((DVec3::from_slice(&out[3 * i..]) - want).length() < 1e-9 * cage.diameter, "{name} {p:?}: half-turn similarity");
            }
        }
        Ok(())
    });
}

#[test]
fn swept_volumes_sum_to_the_volume_change() {
    let input = (cage3(), jitter(3 * 64, 0.1), 0.5f64..2.0, (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0));
    check("Σ swept volumes = volume change", 30, input, |((name, cage), jit, s, (x, y, z))| {
        let d = cage.diameter;
        let reg: Vec<DVec3> = cage.verts.iter().map(|v| *v * s + DVec3::new(x, y, z)).collect();
        let def: Vec<DVec3> = reg.iter().enumerate().map(|(i, v)| *v + DVec3::from_slice(&jit[(3 * i) % (jit.len() - 2)..]) * d * s).collect();
        let sum: f64 = cage.faces.iter().map(|f| swept_volume([reg[f[0]], reg[f[1]], reg[f[2]]], [def[f[0]], def[f[1]], def[f[2]]])).sum();
        let want = cage.volume_of(&def) - cage.volume_of(&reg);
        prop_assert!((sum - want).abs() < 1e-12 * cage.volume_of(&reg).abs().max(d.powi(3) * s.powi(3)), "{name}: Σ swept {sum} vs Δvol {want}");
        Ok(())
    });
}

/// The precompute shares each edge's integrals between its two faces within a point: over
/// many points in one run its rows equal, bit for bit, fresh per-point coordinates.
#[test]
fn precompute_rows_equal_fresh_per_point_coordinates() {
    check("precompute rows = fresh coordinates", 20, (cage3(), samples3(30)), |((name, cage), samples)| {
        let any = AnyCage::D3(cage.clone());
        let pts = inside3(&cage, &samples);
        let c = coords_f64(&any, &pts)?;
        let (nv, nf) = (cage.len(), cage.faces.len());
        for (i, p) in pts.chunks_exact(3).enumerate() {
            let (mut v, mut f) = (vec![0.0; 9 * nv], vec![0.0; 4 * nf]);
            somigliana3_point(&cage.verts, &cage.faces, DVec3::from_slice(p), &mut v, &mut f);
            let fresh: Vec<f64> = v.iter().chain(&f).copied().collect();
            prop_assert!(c.row(i) == fresh, "{name}: point {i} of a {nv}-vertex cage: the stored row differs");
        }
        Ok(())
    });
}

/// f32 storage (the grouped kernels for β = 0 and β > 0) against f64 storage, for every
/// blend and bulging mode with a random ν: a wrong sign or index moves points by a fraction
/// of the cage size; f32 rounding by about 1e-6 of it.
#[test]
fn f32_storage_matches_f64_storage_on_every_mode() {
    let nus = prop::collection::vec(0.0f64..0.45, 9);
    let input = (cage3(), samples3(50), rotation(), jitter(3 * 64, 0.2), nus);
    check("f32 storage within 2e-5 of f64 storage", 20, input, |((name, cage), samples, q, jit, nus)| {
        let any = AnyCage::D3(cage.clone());
        let pts = inside3(&cage, &samples);
        let n = pts.len() / 3;
        let c32 = precompute(&any, Method::Somigliana, &pts, 0..n, PrecomputeOptions::default(), None).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let c64 = coords_f64(&any, &pts)?;
        let def: Vec<DVec3> = cage.verts.iter().enumerate().map(|(i, v)| q * (*v * 1.3) + DVec3::new(0.4, -2.0, 1.0) + DVec3::from_slice(&jit[(3 * i) % (jit.len() - 2)..]) * cage.diameter).collect();
        let mut k = 0;
        for blend in [0.0, 0.5, 1.0] {
            for (bulging, sigma) in [(Bulging::None, 0.0), (Bulging::SolidAngle, 1.0), (Bulging::SweptVolume, 0.7)] {
                let p = Params { nu: nus[k], blend, bulging, sigma, ..Params::default() };
                k += 1;
                let f32s = build_coefficients(&any, Method::Somigliana, Precision::F32, &flat3(&def), &p).map_err(|e| TestCaseError::fail(e.to_string()))?;
                let f64s = build_coefficients(&any, Method::Somigliana, Precision::F64, &flat3(&def), &p).map_err(|e| TestCaseError::fail(e.to_string()))?;
                let (mut a, mut b) = (vec![0f32; 3 * n], vec![0f64; 3 * n]);
                c32.apply_f32(&f32s, &mut a);
                c64.apply_f64(&f64s, &mut b);
                let worst = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((*x as f64 - y).abs()));
                prop_assert!(worst <= 2e-5 * cage.diameter, "{name} {p:?}: f32 deviates by {worst:e}");
            }
        }
        Ok(())
    });
}

// ---------------------------------------------------------------- 2D

#[test]
fn similarity_guarantees_2d_for_every_mode() {
    let input = (cage2(), prop::collection::vec(probe2(&[1e-3]), 24), jitter(2 * 16, 0.2), prop::collection::vec(similarity2(), COMBOS));
    check("2D rest, similarity and equivariance for every mode", 16, input, |((name, cage), probes, jit, sims)| {
        let any = AnyCage::D2(cage.clone());
        let pts = points2(&cage, &probes);
        prop_assume!(pts.len() >= 2 * 4);
        let coords = coords_f64(&any, &pts)?;
        let d = cage.diameter;
        let def: Vec<DVec2> = cage.verts.iter().enumerate().map(|(i, v)| *v + DVec2::new(jit[(2 * i) % jit.len()], jit[(2 * i + 1) % jit.len()]) * d / 2.0).collect();
        let tol = 1e-9 * d;
        for (p, sim) in all_params().iter().zip(&sims) {
            let tag = format!("{name} {p:?} {sim:?}");
            let rest = deform(&any, &coords, &flat2(&cage.verts), p)?;
            let moved = rest.iter().zip(&pts).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            prop_assert!(moved < 1e-10 * d, "{tag}: the rest pose moved a point by {moved:e}");
            let simcage: Vec<DVec2> = cage.verts.iter().map(|v| sim.apply(*v)).collect();
            let out = deform(&any, &coords, &flat2(&simcage), p)?;
            for i in 0..pts.len() / 2 {
                let want = sim.apply(DVec2::new(pts[2 * i], pts[2 * i + 1]));
                let got = DVec2::new(out[2 * i], out[2 * i + 1]);
                prop_assert!((got - want).length() < tol * sim.s, "{tag}: similar cage: {got:?} vs {want:?}");
            }
            let base = deform(&any, &coords, &flat2(&def), p)?;
            let moved: Vec<DVec2> = def.iter().map(|v| sim.apply(*v)).collect();
            let out = deform(&any, &coords, &flat2(&moved), p)?;
            for i in 0..pts.len() / 2 {
                let want = sim.apply(DVec2::new(base[2 * i], base[2 * i + 1]));
                let got = DVec2::new(out[2 * i], out[2 * i + 1]);
                prop_assert!((got - want).length() < tol * sim.s, "{tag}: equivariance: {got:?} vs {want:?}");
            }
        }
        Ok(())
    });
}

#[test]
fn half_turns_stay_finite_2d() {
    let input = (cage2(), -PI..PI, prop::collection::vec(probe2(&[1e-2]), 12));
    check("2D half turns give finite angles and points", 24, input, |((name, cage), dir, probes)| {
        // The vertices on one side of a line through the centre, turned by π about their own
        // centre: their edges turn by π relative to the rest of the cage.
        let n = DVec2::new(dir.cos(), dir.sin());
        let c = cage.verts.iter().sum::<DVec2>() / cage.len() as f64;
        let side: Vec<bool> = cage.verts.iter().map(|v| (*v - c).dot(n) > 0.0).collect();
        prop_assume!(side.iter().any(|s| *s));
        let cs = cage.verts.iter().zip(&side).filter(|(_, s)| **s).map(|(v, _)| *v).sum::<DVec2>() / side.iter().filter(|s| **s).count() as f64;
        let def: Vec<DVec2> = cage.verts.iter().zip(&side).map(|(v, s)| if *s { 2.0 * cs - *v } else { *v }).collect();
        let any = AnyCage::D2(cage.clone());
        let pts = points2(&cage, &probes);
        prop_assume!(!pts.is_empty());
        let coords = coords_f64(&any, &pts)?;
        for p in all_params() {
            let pose = pose2(&cage, &def, &p);
            prop_assert!(pose.edge_angle.iter().chain(&pose.vertex_angle).all(|a| a.is_finite()), "{name} {p:?}: non-finite angle");
            let out = deform(&any, &coords, &flat2(&def), &p)?;
            prop_assert!(out.iter().all(|x| x.is_finite()), "{name} {p:?}: non-finite point");
        }
        Ok(())
    });
}

// ---------------------------------------------------------------- collapsed poses

/// `verts` with, for each pair (a, b) in turn, vertex a moved onto vertex b.
fn collapse<V: Copy>(verts: &[V], pairs: &[(prop::sample::Index, prop::sample::Index)]) -> Vec<V> {
    let mut def = verts.to_vec();
    for (a, b) in pairs {
        let (i, j) = (a.index(def.len()), b.index(def.len()));
        def[i] = def[j];
    }
    def
}

/// Every parameter combination on the pose `def` (flat) gives finite points or a typed error;
/// `what` says the failure for the combination.
fn finite_or_typed_error(any: &AnyCage, coords: &Coordinates, def: &[f64], what: impl Fn(&Params) -> String) -> Result<(), TestCaseError> {
    for p in all_params() {
        let mut out = vec![0.0; coords.count * any.dim()];
        if deform_f64(any, coords, def, &p, &mut out).is_ok() {
            prop_assert!(out.iter().all(|x| x.is_finite()), "{}", what(&p));
        }
    }
    Ok(())
}

/// A user may drag a vertex onto another: a deformed cage with coinciding vertices (zero-length
/// edges, collapsed faces) gives finite points for every mode, or a typed error, never NaN.
#[test]
fn collapsed_poses_give_finite_points_3d() {
    let input = (cage3(), samples3(12), prop::collection::vec((any::<prop::sample::Index>(), any::<prop::sample::Index>()), 1..4));
    check("3D collapsed poses give finite points", 24, input, |((name, cage), samples, pairs)| {
        let any = AnyCage::D3(cage.clone());
        let pts = inside3(&cage, &samples);
        prop_assume!(!pts.is_empty());
        let coords = coords_f64(&any, &pts)?;
        let def = collapse(&cage.verts, &pairs);
        finite_or_typed_error(&any, &coords, &flat3(&def), |p| format!("{name} {p:?}: non-finite point for the pose {def:?}"))
    });
}

/// With swept-volume bulging and σ > 0, a 2D pose whose vertices collapse (e.g. a triangle
/// dragged to one point, or the square 0,0 2,0 2,2 0,2 posed as 0,0 0,2 0,0 0,2) gives finite
/// points (it gave NaN when the registered area was 0).
#[test]
fn collapsed_poses_give_finite_points_2d() {
    let input = (cage2(), prop::collection::vec(probe2(&[1e-2]), 12), prop::collection::vec((any::<prop::sample::Index>(), any::<prop::sample::Index>()), 1..3));
    check("2D collapsed poses give finite points", 600, input, |((name, cage), probes, pairs)| {
        let any = AnyCage::D2(cage.clone());
        let pts = points2(&cage, &probes);
        prop_assume!(!pts.is_empty());
        let coords = coords_f64(&any, &pts)?;
        let def = collapse(&cage.verts, &pairs);
        finite_or_typed_error(&any, &coords, &flat2(&def), |p| format!("{name} {p:?}: non-finite point for the pose {def:?}"))
    });
}

/// With swept-volume bulging and σ > 0, a pose that collapses the whole cage to one point
/// (the similarity fit's scale is 0, so is the registered area or volume the swept ones are
/// divided by) gives finite points, in 2D and 3D (it gave NaN before the guard).
#[test]
fn fully_collapsed_poses_give_finite_points() {
    let input = (cage3(), cage2(), samples3(8), prop::collection::vec(probe2(&[1e-2]), 8), (-5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0));
    check("fully collapsed poses give finite points", 20, input, |((n3, c3), (n2, c2), samples, probes, (x, y, z))| {
        let any = AnyCage::D3(c3.clone());
        let pts = inside3(&c3, &samples);
        prop_assume!(!pts.is_empty());
        let coords = coords_f64(&any, &pts)?;
        let def = vec![DVec3::new(x, y, z); c3.len()];
        let any2 = AnyCage::D2(c2.clone());
        let pts2 = points2(&c2, &probes);
        prop_assume!(!pts2.is_empty());
        let coords2 = coords_f64(&any2, &pts2)?;
        let def2 = vec![DVec2::new(x, y); c2.len()];
        finite_or_typed_error(&any, &coords, &flat3(&def), |p| format!("{n3} {p:?}: non-finite point for the cage collapsed to {:?}", def[0]))?;
        finite_or_typed_error(&any2, &coords2, &flat2(&def2), |p| format!("{n2} {p:?}: non-finite point for the cage collapsed to {:?}", def2[0]))
    });
}
