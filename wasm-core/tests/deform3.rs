//! The 3D deformation pipeline (docs/math.md#deformation-pipeline): the parameters matter,
//! the swept-volume sign, the Cayley guard (docs/math.md#half-turn-guard), the storage's
//! kernels and order, and partition of unity / reproduction on the project's model cages
//! (public/models). The similarity guarantees for every mode on random cages, poses and
//! similarities are property tests: prop_pipeline.rs.

#![allow(clippy::needless_range_loop)]

mod common;

use common::shapes3::{bar_cage, models_dir, read_obj};
use common::{bounds3, flat3 as flat, Rng};
use glam::{DQuat, DVec3};
use somigliana_core::cage3::Cage3;
use somigliana_core::coords::somigliana3::{face_kn, recombine, somigliana3_point};
use somigliana_core::deform::somigliana3::{pose3, swept_volume};
use somigliana_core::deform::{Bulging, Params};
use somigliana_core::engine::deform_f64;
use somigliana_core::kernels::kelvin::rest_traction;
use somigliana_core::{precompute, AnyCage, Method, Precision, PrecomputeOptions};

fn cube_cage() -> Cage3 {
    common::shapes3::cube(DVec3::ZERO, DVec3::ONE)
}

fn random_inside(cage: &Cage3, rng: &mut Rng, n: usize) -> Vec<f64> {
    let (lo, hi) = bounds3(&cage.verts);
    let mut out = Vec::new();
    while out.len() < 3 * n {
        let p = DVec3::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y), rng.range(lo.z, hi.z));
        if cage.contains(p) && cage.boundary_distance(p) > 1e-3 * cage.diameter {
            out.extend(p.to_array());
        }
    }
    out
}

fn deform(cage: &Cage3, pts: &[f64], def: &[DVec3], p: &Params) -> Vec<f64> {
    let any = AnyCage::D3(cage.clone());
    let opts = PrecomputeOptions { precision: Precision::F64, ..Default::default() };
    let coords = precompute(&any, Method::Somigliana, pts, 0..pts.len() / 3, opts, None).unwrap();
    let mut out = vec![0.0; pts.len()];
    deform_f64(&any, &coords, &flat(def), p, &mut out).unwrap();
    out
}

// Rest pose, similarity invariance and equivariance for every mode, random similarities and
// poses, half turns: prop_pipeline.rs.

#[test]
fn bulging_and_blend_change_the_shape() {
    let cage = bar_cage();
    let mut rng = Rng(4);
    let pts = random_inside(&cage, &mut rng, 20);
    let (pos, _) = read_obj(&format!("{}/bar.pose-bend.obj", models_dir())).unwrap();
    let def: Vec<DVec3> = pos.chunks_exact(3).map(DVec3::from_slice).collect();
    let base = Params { nu: 0.3, blend: 0.5, bulging: Bulging::SweptVolume, sigma: 1.0, ..Params::default() };
    let b = deform(&cage, &pts, &def, &base);
    for p in [
        Params { nu: 0.1, ..base },
        Params { blend: 0.0, ..base },
        Params { blend: 1.0, ..base },
        Params { bulging: Bulging::SolidAngle, ..base },
        Params { bulging: Bulging::None, ..base },
        Params { sigma: 2.0, ..base },
    ] {
        let o = deform(&cage, &pts, &def, &p);
        let d = o.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(d > 1e-4, "{p:?} gave the same shape as {base:?} ({d:e})");
    }
}

/// The sign of a swept volume (the sum over random poses: prop_pipeline.rs).
#[test]
fn swept_volume_sign() {
    // Sign: a triangle pushed outward along its normal sweeps a positive volume A·h.
    let t = [DVec3::ZERO, DVec3::X, DVec3::Y];
    let moved = t.map(|p| p + DVec3::Z * 0.25);
    assert!((swept_volume(t, moved) - 0.5 * 0.25).abs() < 1e-15);
    assert!((swept_volume(moved, t) + 0.5 * 0.25).abs() < 1e-15);
}

#[test]
fn half_turns_stay_finite() {
    // Relative rotations of 180° are the Cayley map's singularity: no NaN, for every blend.
    let cage = cube_cage();
    let c = DVec3::splat(0.5);
    let half = DQuat::from_axis_angle(DVec3::Z, std::f64::consts::PI);
    // Rotate the top half by 180° about z (relative to the global fit, some faces turn half-way).
    let def: Vec<DVec3> = cage.verts.iter().map(|v| if v.z > 0.5 { c + half * (*v - c) } else { *v }).collect();
    let pts = vec![0.5, 0.5, 0.5, 0.3, 0.6, 0.2];
    for blend in [0.0, 0.3, 1.0] {
        let p = Params { blend, sigma: 1.0, ..Params::default() };
        let pose = pose3(&cage, &def, &p);
        assert!(pose.face_rotation.iter().chain(&pose.vertex_rotation).all(|q| q.is_finite()), "blend {blend}");
        let out = deform(&cage, &pts, &def, &p);
        assert!(out.iter().all(|x| x.is_finite()), "blend {blend}: {out:?}");
    }
}

#[test]
fn model_cages_partition_of_unity_and_reproduction() {
    let dir = models_dir();
    let index = std::fs::read_to_string(format!("{dir}/index.json")).expect("public/models/index.json");
    let names: Vec<String> = index.split("\"name\"").skip(1).map(|s| s.split('"').nth(1).unwrap().to_string()).collect();
    assert!(names.len() >= 3, "expected at least three models, found {names:?}");
    for name in names {
        let (cp, cf) = read_obj(&format!("{dir}/{name}.cage.obj")).unwrap();
        let cage = Cage3::new(&cp, &cf).unwrap();
        let (mp, _) = read_obj(&format!("{dir}/{name}.obj")).unwrap();
        let nv = cage.len();
        let n0 = cage.normals_of(&cage.verts);
        // Every 97th mesh vertex, plus the mesh vertex closest to the cage.
        let mut pts: Vec<DVec3> = mp.chunks_exact(3).step_by(97).map(DVec3::from_slice).collect();
        let closest = mp.chunks_exact(3).map(DVec3::from_slice).min_by(|a, b| cage.boundary_distance(*a).total_cmp(&cage.boundary_distance(*b))).unwrap();
        pts.push(closest);
        for nu in [0.0, 0.3, 0.45] {
            let cd = rest_traction(3, nu);
            let (mut worst_pou, mut worst_rep) = (0.0f64, 0.0f64);
            for x in &pts {
                let (mut v, mut f) = (vec![0.0; 9 * nv], vec![0.0; 4 * cage.faces.len()]);
                somigliana3_point(&cage.verts, &cage.faces, *x, &mut v, &mut f);
                let mut sum = glam::DMat3::ZERO;
                let mut rep = DVec3::ZERO;
                for i in 0..nv {
                    let t = recombine(&v[9 * i..9 * i + 9], nu);
                    sum += t;
                    rep += t * cage.verts[i];
                }
                for k in 0..cage.faces.len() {
                    rep += face_kn(&f[4 * k..4 * k + 4], n0[k], nu) * cd;
                }
                worst_pou = worst_pou.max((sum - glam::DMat3::IDENTITY).to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs())));
                worst_rep = worst_rep.max((rep - *x).length());
            }
            assert!(worst_pou <= 1e-6, "{name} ν {nu}: partition of unity error {worst_pou:e}");
            assert!(worst_rep <= 1e-6 * cage.diameter, "{name} ν {nu}: reproduction error {worst_rep:e}");
        }
    }
}

/// Triangular bipyramid: 5 vertices and 6 faces, so that both the vertex and the face
/// numbers of a row have leftovers after the groups of four.
fn bipyramid_cage() -> Cage3 {
    let p = [1., 0., 0., -0.5, 0.866, 0., -0.5, -0.866, 0., 0., 0., 1.2, 0., 0., -0.9];
    let f = [0, 1, 3, 1, 2, 3, 2, 0, 3, 1, 0, 4, 2, 1, 4, 0, 2, 4];
    Cage3::new(&p, &f).unwrap()
}

/// The kernel each storage gets (grouped for f32 β = 0 and β > 0, dense for f64), and f32
/// against f64 on one fixed pose per cage, the horse's included when ../shared/data has it
/// (random cages, poses and ν: prop_pipeline.rs).
#[test]
fn f32_kernels_match_f64_storage_on_every_mode() {
    use somigliana_core::deform::step7::Kernel;
    use somigliana_core::engine::build_coefficients;
    let mut cages = vec![("bipyramid", bipyramid_cage()), ("cube", cube_cage()), ("bar", bar_cage())];
    let horse = format!("{}/../../shared/data/horse/bounding_meshb.obj", env!("CARGO_MANIFEST_DIR"));
    if let Some((p, f)) = read_obj(&horse) {
        cages.push(("horse", Cage3::new(&p, &f).unwrap()));
    }
    let mut rng = Rng(0xf32);
    for (name, cage) in cages {
        let any = AnyCage::D3(cage.clone());
        let pts = random_inside(&cage, &mut rng, 40);
        let n = pts.len() / 3;
        let c32 = precompute(&any, Method::Somigliana, &pts, 0..n, PrecomputeOptions::default(), None).unwrap();
        let opts = PrecomputeOptions { precision: Precision::F64, ..Default::default() };
        let c64 = precompute(&any, Method::Somigliana, &pts, 0..n, opts, None).unwrap();
        let q = DQuat::from_axis_angle(DVec3::new(0.3, -1.0, 0.5).normalize(), 0.8);
        let def: Vec<DVec3> = cage.verts.iter().enumerate().map(|(i, v)| {
            let k = i as f64;
            q * (*v * 1.3) + DVec3::new(0.4, -2.0, 1.0) + DVec3::new(k.sin(), (2.0 * k).cos(), (3.0 * k).sin()) * 0.2 * cage.diameter
        }).collect();
        for blend in [0.0, 0.5, 1.0] {
            for (bulging, sigma, nu) in [(Bulging::None, 0.0, 0.0), (Bulging::SolidAngle, 1.0, 0.3), (Bulging::SweptVolume, 0.7, 0.45)] {
                let p = Params { nu, blend, bulging, sigma, ..Params::default() };
                let f32s = build_coefficients(&any, Method::Somigliana, Precision::F32, &flat(&def), &p).unwrap();
                let f64s = build_coefficients(&any, Method::Somigliana, Precision::F64, &flat(&def), &p).unwrap();
                assert_eq!(matches!(f32s.kernel, Kernel::Somigliana3Global(_)), blend == 0.0, "{name}: the grouped kernel serves exactly the β = 0 frames");
                assert_eq!(matches!(f32s.kernel, Kernel::Somigliana3Local(_)), blend > 0.0, "{name}: the grouped local kernel serves exactly the β > 0 frames");
                assert!(matches!(f64s.kernel, Kernel::Dense(_)), "{name}: f64 storage uses the dense kernel");
                let (mut a, mut b) = (vec![0f32; 3 * n], vec![0f64; 3 * n]);
                c32.apply_f32(&f32s, &mut a);
                c64.apply_f64(&f64s, &mut b);
                let worst = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((*x as f64 - y).abs()));
                assert!(worst <= 2e-5 * cage.diameter, "{name} β {blend} {bulging:?} σ {sigma} ν {nu}: f32 deviates by {worst:e}");
            }
        }
    }
}

/// The grouped storage order documented in `layout`: vertices (then faces) by fours,
/// component-major inside a group, leftovers with their numbers together; `row` undoes it.
#[test]
fn rows_are_stored_grouped_by_four_and_read_back_in_logical_order() {
    use somigliana_core::layout::{row_order, slot};
    // Vertex 1, number 2 (Qzz) of a 5-vertex cage: group 0, lane 1 of the third block of four.
    assert_eq!(slot(1, 2, 5, 9), 2 * 4 + 1);
    // Vertex 4 is the leftover: after the group of four (36 numbers), numbers together.
    assert_eq!(slot(4, 0, 5, 9), 36);
    assert_eq!(slot(4, 8, 5, 9), 44);
    // One number per element (Green, MVC) keeps the logical order.
    assert_eq!(row_order([(1, 7), (1, 10)]), (0..17).collect::<Vec<u32>>());
    let cage = bipyramid_cage();
    let any = AnyCage::D3(cage.clone());
    let x = DVec3::new(0.05, -0.02, 0.1);
    let c = precompute(&any, Method::Somigliana, &x.to_array(), 0..1, PrecomputeOptions { precision: Precision::F64, ..Default::default() }, None).unwrap();
    let (mut v, mut f) = (vec![0.0; 45], vec![0.0; 24]);
    somigliana3_point(&cage.verts, &cage.faces, x, &mut v, &mut f);
    let logical: Vec<f64> = v.iter().chain(&f).copied().collect();
    assert_eq!(c.row(0), logical);
    let somigliana_core::store::Data::F64(stored) = &c.data else { panic!("f64 storage") };
    // Qxy of vertex 2 (logical 9·2 + 3) sits in group 0 at 3·4 + 2; face 5's gz (logical
    // 45 + 4·5 + 3) is a leftover face after one group of four faces (16 numbers).
    assert_eq!(stored[3 * 4 + 2], logical[9 * 2 + 3]);
    assert_eq!(stored[45 + 16 + 4 + 3], logical[45 + 4 * 5 + 3]);
}

// The precompute's rows against fresh per-point coordinates on random cages and points:
// prop_pipeline.rs.
