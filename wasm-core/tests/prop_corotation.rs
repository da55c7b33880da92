//! Property tests of the point rotations (docs/math.md#point-rotations), for every
//! β × bulging × σ × ν combination, in 2D and 3D, on fixed and random cages:
//! - identity at rest, similarity invariance and equivariance, as for the paper's scheme;
//! - β = 0 is the global variant bit for bit, and the mode is continuous in β there;
//! - half turns give finite points; collapsed poses give finite points or a typed error;
//! - the kernel equals the defining per-point formula evaluated from the stored row
//!   (`recombine`, `face_kn`, the pose's vertex rotations, and the magnitudes assembled here
//!   from their definition: the global variant's balanced magnitudes plus the increment of
//!   the pose's stretch field, balanced in force and torque);
//! - the magnitudes stay bounded by the range of the pose's own stretches on random cages
//!   under large random poses;
//! - f32 storage stays within 2e-5 of the cage size of f64 storage;
//! - the mode matters: on a bend it differs from the paper's scheme at β > 0.
//!
//! Seeds: see `prop_support` (fixed, `PROPTEST_RNG_SEED` overrides, printed on failure).

mod common;
mod prop_support;

use common::shapes3::{bar_cage, cube, icosphere};
use glam::{DMat2, DMat3, DQuat, DVec2, DVec3};
use prop_support::check;
use prop_support::geometry::*;
use proptest::prelude::*;
use somigliana_core::cage2::Cage2;
use somigliana_core::cage3::Cage3;
use somigliana_core::coords::{somigliana2 as s2, somigliana3 as s3};
use somigliana_core::deform::linalg::{cayley_vector, sym_pinv};
use somigliana_core::deform::somigliana2::pose2;
use somigliana_core::deform::somigliana3::pose3;
use somigliana_core::deform::step7::Kernel;
use somigliana_core::deform::{Bulging, Params, Rotations};
use somigliana_core::engine::{build_coefficients, deform_f64};
use somigliana_core::store::Coordinates;
use somigliana_core::{precompute, AnyCage, Method, Precision, PrecomputeOptions};
use std::f64::consts::PI;

/// Every parameter combination, with point rotations.
fn all_params() -> Vec<Params> {
    let mut v = Vec::new();
    for blend in [0.0, 0.5, 1.0] {
        for bulging in [Bulging::None, Bulging::SolidAngle, Bulging::SweptVolume] {
            for sigma in [0.0, 1.5] {
                for nu in [0.0, 0.3, 0.45] {
                    v.push(Params { nu, blend, bulging, sigma, rotations: Rotations::Point });
                }
            }
        }
    }
    v
}
const COMBOS: usize = 54;

fn coords(any: &AnyCage, pts: &[f64], precision: Precision) -> Result<Coordinates, TestCaseError> {
    let n = pts.len() / any.dim();
    let opts = PrecomputeOptions { precision, ..Default::default() };
    precompute(any, Method::Somigliana, pts, 0..n, opts, None).map_err(|e| TestCaseError::fail(format!("precompute: {e}")))
}

fn deform(any: &AnyCage, coords: &Coordinates, def: &[f64], p: &Params) -> Result<Vec<f64>, TestCaseError> {
    let mut out = vec![0.0; coords.count * any.dim()];
    deform_f64(any, coords, def, p, &mut out).map_err(|e| TestCaseError::fail(format!("deform: {e}")))?;
    Ok(out)
}

fn cage3() -> impl Strategy<Value = (String, Cage3)> {
    let fixed = (0usize..3).prop_map(|i| match i {
        0 => ("cube".to_string(), cube(DVec3::ZERO, DVec3::ONE)),
        1 => ("bar".to_string(), bar_cage()),
        _ => ("icosphere".to_string(), icosphere(1)),
    });
    let random = random_mesh().prop_map(|(name, v, f, _)| {
        let c = Cage3::new(&flat3(&v), &idx(&f)).unwrap_or_else(|e| panic!("{name}: {e}"));
        (name, c)
    });
    prop_oneof![2 => fixed, 1 => random]
}

fn inside3(cage: &Cage3, samples: &[(f64, f64, f64)]) -> Vec<f64> {
    let (lo, hi) = common::bounds3(&cage.verts);
    samples
        .iter()
        .map(|(u, v, w)| lo + (hi - lo) * DVec3::new(*u, *v, *w))
        .filter(|p| cage.contains(*p) && cage.boundary_distance(*p) > 1e-3 * cage.diameter)
        .flat_map(|p| p.to_array())
        .collect()
}

/// A generic 3D pose: every vertex moved, and a bend.
fn pose_of3(cage: &Cage3, jit: &[f64]) -> Vec<DVec3> {
    let d = cage.diameter;
    cage.verts.iter().enumerate().map(|(i, v)| *v + DVec3::from_slice(&jit[(3 * i) % (jit.len() - 2)..]) * d + DVec3::new(0.0, 0.1 * v.x * v.x / d, 0.0)).collect()
}

fn pose_of2(cage: &Cage2, jit: &[f64]) -> Vec<DVec2> {
    let d = cage.diameter;
    cage.verts.iter().enumerate().map(|(i, v)| *v + DVec2::new(jit[(2 * i) % jit.len()], jit[(2 * i + 1) % jit.len()]) * d / 2.0).collect()
}

#[test]
fn similarity_guarantees_3d_for_every_mode() {
    let input = (cage3(), samples3(40), jitter(3 * 64, 0.08), prop::collection::vec(similarity3(), COMBOS));
    check("3D point rotations: rest, similarity and equivariance", 10, input, |((name, cage), samples, jit, sims)| {
        let any = AnyCage::D3(cage.clone());
        let pts = inside3(&cage, &samples);
        prop_assume!(pts.len() >= 3 * 4);
        let coords = coords(&any, &pts, Precision::F64)?;
        let def = pose_of3(&cage, &jit);
        let tol = 1e-9 * cage.diameter;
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

#[test]
fn similarity_guarantees_2d_for_every_mode() {
    let input = (cage2(), prop::collection::vec(probe2(&[1e-3]), 24), jitter(2 * 16, 0.2), prop::collection::vec(similarity2(), COMBOS));
    check("2D point rotations: rest, similarity and equivariance", 16, input, |((name, cage), probes, jit, sims)| {
        let any = AnyCage::D2(cage.clone());
        let pts = points2(&cage, &probes);
        prop_assume!(pts.len() >= 2 * 4);
        let coords = coords(&any, &pts, Precision::F64)?;
        let def = pose_of2(&cage, &jit);
        let tol = 1e-9 * cage.diameter;
        for (p, sim) in all_params().iter().zip(&sims) {
            let tag = format!("{name} {p:?} {sim:?}");
            let rest = deform(&any, &coords, &flat2(&cage.verts), p)?;
            let moved = rest.iter().zip(&pts).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            prop_assert!(moved < 1e-10 * cage.diameter, "{tag}: the rest pose moved a point by {moved:e}");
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

/// β = 0 gives the global variant bit for bit in both storage precisions, β = 1e-12 within
/// 1e-10 of the cage size of it, and the point mode is a different deformation at β > 0.
#[test]
fn beta_zero_is_the_global_variant_and_the_mode_is_continuous() {
    let input = (cage3(), samples3(30), jitter(3 * 64, 0.1), cage2(), prop::collection::vec(probe2(&[1e-2]), 16), jitter(2 * 16, 0.2));
    check("β = 0 is the global variant; continuity in β", 10, input, |((n3, c3), samples, jit3, (n2, c2), probes, jit2)| {
        let cases = [
            (n3, AnyCage::D3(c3.clone()), inside3(&c3, &samples), flat3(&pose_of3(&c3, &jit3)), c3.diameter),
            (n2, AnyCage::D2(c2.clone()), points2(&c2, &probes), flat2(&pose_of2(&c2, &jit2)), c2.diameter),
        ];
        for (name, any, pts, def, d) in cases {
            prop_assume!(pts.len() >= 2 * any.dim());
            for precision in [Precision::F32, Precision::F64] {
                let c = coords(&any, &pts, precision)?;
                for p in all_params().into_iter().filter(|p| p.blend == 0.0) {
                    let vertex = Params { rotations: Rotations::Vertex, ..p };
                    let (mut a, mut b) = (vec![0.0; pts.len()], vec![0.0; pts.len()]);
                    deform_f64(&any, &c, &def, &p, &mut a).map_err(|e| TestCaseError::fail(e.to_string()))?;
                    deform_f64(&any, &c, &def, &vertex, &mut b).map_err(|e| TestCaseError::fail(e.to_string()))?;
                    prop_assert!(a == b, "{name} {p:?} {precision:?}: β = 0 differs from the global variant");
                    let near = deform(&any, &c, &def, &Params { blend: 1e-12, ..p })?;
                    let gap = near.iter().zip(&a).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                    let tol = if precision == Precision::F64 { 1e-10 } else { 2e-5 };
                    prop_assert!(gap < tol * d, "{name} {p:?} {precision:?}: β = 1e-12 is {gap:e} from β = 0");
                }
            }
            let c = coords(&any, &pts, Precision::F64)?;
            let p = Params { blend: 1.0, rotations: Rotations::Point, ..Params::default() };
            let pc = build_coefficients(&any, Method::Somigliana, Precision::F64, &def, &p).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert!(matches!(pc.kernel, Kernel::PointRotation(_)), "{name}: the point-rotation kernel serves β > 0");
            let point = deform(&any, &c, &def, &p)?;
            let vertex = deform(&any, &c, &def, &Params { rotations: Rotations::Vertex, ..p })?;
            let gap = point.iter().zip(&vertex).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            prop_assert!(gap > 1e-6 * d, "{name}: at β = 1 the point rotations change nothing ({gap:e})");
        }
        Ok(())
    });
}

/// The point mode's magnitudes from their definition (docs/math.md#point-rotations), for a
/// cage given by its rest faces (unit normals `n`, centroids `cen`, sizes `w`): the global
/// variant's balanced magnitudes `balanced` (the pose at β = 0, scale `s`, normal stretches
/// `eta`) plus the increment of the stretch field, the `w`-weighted least-squares fit
/// `λ̄ + g · (c − c̄)` to the tangential stretches `lambda` at β, whose variation `v_k` (limited
/// to the range of `λ_j − λ̄`) is added to the normal stretch and whose mean `λ̄` replaces the
/// tangential one, the variation scaled by the share that the faces' rotations (Cayley vectors
/// `cay` relative to the global rotation, 2D `(0, 0, c)`) confirm as bending: the rotation
/// field fitted likewise, `ω ≈ 2c`, `g_b = λ̄ ∇ × ω`, share `clamp(g · g_b / |g|², 0, 1)`:
/// `δ_k = m(η̄_k + v_k, λ̄) − m(η̄_k, s)`, made the closest one in the
/// `w`-weighted norm with zero net force `Σ w δ n` and torque `Σ w δ (c − c̄) × n`; here with
/// unscaled centroid offsets (the engine: scaled by their RMS distance) and the library's
/// pseudo-inverse.
#[allow(clippy::too_many_arguments)]
fn point_magnitudes(n: &[Vec<f64>], cen: &[Vec<f64>], w: &[f64], lambda: &[f64], cay: &[[f64; 3]], eta: &[f64], balanced: &[f64], s: f64, nu: f64) -> Vec<f64> {
    let d = n[0].len();
    let nf = n.len();
    let total: f64 = w.iter().sum();
    let mean: Vec<f64> = (0..d).map(|i| (0..nf).map(|k| w[k] * cen[k][i]).sum::<f64>() / total).collect();
    let mag = |e: f64, l: f64| 2.0 * (e + nu / (1.0 - 2.0 * nu) * (e + (d - 1) as f64 * l));
    let lbar = (0..nf).map(|k| w[k] * lambda[k]).sum::<f64>() / total;
    let offs: Vec<Vec<f64>> = (0..nf).map(|k| (0..d).map(|i| cen[k][i] - mean[i]).collect()).collect();
    let sm: Vec<Vec<f64>> = (0..d).map(|i| (0..d).map(|j| (0..nf).map(|k| w[k] * offs[k][i] * offs[k][j]).sum()).collect()).collect();
    let rhs: Vec<f64> = (0..d).map(|i| (0..nf).map(|k| w[k] * (lambda[k] - lbar) * offs[k][i]).sum()).collect();
    let g = pinv_solve(&sm, &rhs);
    let lo = (0..nf).map(|k| lambda[k] - lbar).fold(0.0f64, f64::min);
    let hi = (0..nf).map(|k| lambda[k] - lbar).fold(0.0f64, f64::max);
    // ∂_k c_l, one least-squares solve per Cayley component.
    let h: Vec<Vec<f64>> = (0..3)
        .map(|l| {
            let cm = (0..nf).map(|k| w[k] * cay[k][l]).sum::<f64>() / total;
            pinv_solve(&sm, &(0..d).map(|i| (0..nf).map(|k| w[k] * (cay[k][l] - cm) * offs[k][i]).sum()).collect::<Vec<f64>>())
        })
        .collect();
    let curl = if d == 2 { vec![h[2][1], -h[2][0]] } else { vec![h[2][1] - h[1][2], h[0][2] - h[2][0], h[1][0] - h[0][1]] };
    let gg: f64 = g.iter().map(|x| x * x).sum();
    let share = if gg > 0.0 { ((0..d).map(|i| g[i] * 2.0 * lbar * curl[i]).sum::<f64>() / gg).clamp(0.0, 1.0) } else { 0.0 };
    let var: Vec<f64> = offs.iter().map(|x| share * (0..d).map(|i| g[i] * x[i]).sum::<f64>().clamp(lo, hi)).collect();
    let delta: Vec<f64> = (0..nf).map(|k| mag(eta[k] + var[k], lbar) - mag(eta[k], s)).collect();
    let cons: Vec<Vec<f64>> = (0..nf)
        .map(|k| {
            let x: Vec<f64> = (0..d).map(|i| cen[k][i] - mean[i]).collect();
            let mut c = n[k].clone();
            if d == 2 {
                c.push(x[0] * n[k][1] - x[1] * n[k][0]);
            } else {
                c.extend([x[1] * n[k][2] - x[2] * n[k][1], x[2] * n[k][0] - x[0] * n[k][2], x[0] * n[k][1] - x[1] * n[k][0]]);
            }
            c
        })
        .collect();
    let nc = cons[0].len();
    let mut gm = vec![vec![0.0; nc]; nc];
    let mut f = vec![0.0; nc];
    for k in 0..nf {
        for i in 0..nc {
            f[i] += w[k] * delta[k] * cons[k][i];
            for j in 0..nc {
                gm[i][j] += w[k] * cons[k][i] * cons[k][j];
            }
        }
    }
    let y = pinv_solve(&gm, &f);
    (0..nf).map(|k| balanced[k] + delta[k] - (0..nc).map(|i| cons[k][i] * y[i]).sum::<f64>()).collect()
}

/// `M⁺ r` for a symmetric `M` of size 2, 3 or 6 by the library's pseudo-inverse.
fn pinv_solve(m: &[Vec<f64>], r: &[f64]) -> Vec<f64> {
    fn go<const N: usize>(m: &[Vec<f64>], r: &[f64]) -> Vec<f64> {
        let a: [[f64; N]; N] = std::array::from_fn(|i| std::array::from_fn(|j| m[i][j]));
        let p = sym_pinv(a);
        (0..N).map(|i| (0..N).map(|j| p[i][j] * r[j]).sum()).collect()
    }
    match m.len() {
        2 => go::<2>(m, r),
        3 => go::<3>(m, r),
        6 => go::<6>(m, r),
        n => panic!("no pseudo-inverse of size {n}"),
    }
}

/// Rest unit normals and face centroids of a 3D cage.
fn faces3(cage: &Cage3) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let v = &cage.verts;
    let n = cage.normals_of(v).iter().map(|x| x.to_array().to_vec()).collect();
    let cen = cage.faces.iter().map(|f| ((v[f[0]] + v[f[1]] + v[f[2]]) / 3.0).to_array().to_vec()).collect();
    (n, cen)
}

/// Rest unit normals and edge midpoints of a 2D cage.
fn faces2(cage: &Cage2) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let v = &cage.verts;
    let nv = cage.len();
    let n = cage.normals_of(v).iter().map(|x| x.to_array().to_vec()).collect();
    let cen = (0..nv).map(|k| (0.5 * (v[k] + v[(k + 1) % nv])).to_array().to_vec()).collect();
    (n, cen)
}

/// The kernel against the defining formula, evaluated per point from the stored row:
/// `P = R cay(Σ q_i c_i / Σ q_i)`, `x̃ = P [Σ T_i Pᵀ ṽ_i + Σ m̄_k K_k n⁰_k]` (3D).
#[test]
fn kernel_matches_the_per_point_formula_3d() {
    let input = (cage3(), samples3(20), jitter(3 * 64, 0.15), 0.05f64..1.0, 0.0f64..0.45);
    check("3D point-rotation kernel = per-point formula", 16, input, |((name, cage), samples, jit, blend, nu)| {
        let any = AnyCage::D3(cage.clone());
        let pts = inside3(&cage, &samples);
        prop_assume!(!pts.is_empty());
        let c = coords(&any, &pts, Precision::F64)?;
        let def = pose_of3(&cage, &jit);
        let p = Params { nu, blend, bulging: Bulging::SweptVolume, sigma: 1.0, rotations: Rotations::Point };
        let out = deform(&any, &c, &flat3(&def), &p)?;
        let pose = pose3(&cage, &def, &p);
        let global = pose3(&cage, &def, &Params { blend: 0.0, ..p });
        let (nv, nf) = (cage.len(), cage.faces.len());
        let n0 = cage.normals_of(&cage.verts);
        let (fn0, fc) = faces3(&cage);
        let r = pose.similarity.rotation;
        let cay: Vec<[f64; 3]> = pose.face_rotation.iter().map(|q| cayley_vector(r.conjugate() * *q).to_array()).collect();
        let mags = point_magnitudes(&fn0, &fc, &cage.areas_of(&cage.verts), &pose.lambda, &cay, &global.eta, &global.balanced, global.similarity.scale, nu);
        for i in 0..c.count {
            let row = c.row(i);
            let q: Vec<f64> = (0..nv).map(|j| row[9 * j] + row[9 * j + 1] + row[9 * j + 2]).collect();
            let avg = (0..nv).map(|j| q[j] * cayley_vector(r.conjugate() * pose.vertex_rotation[j])).sum::<DVec3>() / q.iter().sum::<f64>();
            let pm = DMat3::from_quat(r * DQuat::from_xyzw(avg.x, avg.y, avg.z, 1.0).normalize());
            let mut y = DVec3::ZERO;
            for j in 0..nv {
                y += s3::recombine(&row[9 * j..9 * j + 9], nu) * (pm.transpose() * def[j]);
            }
            for k in 0..nf {
                y += s3::face_kn(&row[9 * nv + 4 * k..9 * nv + 4 * k + 4], n0[k], nu) * mags[k];
            }
            let want = pm * y;
            let got = DVec3::from_slice(&out[3 * i..]);
            prop_assert!((got - want).length() < 1e-10 * cage.diameter, "{name} β {blend} ν {nu}: point {i}: {got:?} vs {want:?}");
        }
        Ok(())
    });
}

#[test]
fn kernel_matches_the_per_point_formula_2d() {
    let input = (cage2(), prop::collection::vec(probe2(&[1e-2]), 16), jitter(2 * 16, 0.2), 0.05f64..1.0, 0.0f64..0.45);
    check("2D point-rotation kernel = per-point formula", 24, input, |((name, cage), probes, jit, blend, nu)| {
        let any = AnyCage::D2(cage.clone());
        let pts = points2(&cage, &probes);
        prop_assume!(!pts.is_empty());
        let c = coords(&any, &pts, Precision::F64)?;
        let def = pose_of2(&cage, &jit);
        let p = Params { nu, blend, bulging: Bulging::SolidAngle, sigma: 1.0, rotations: Rotations::Point };
        let out = deform(&any, &c, &flat2(&def), &p)?;
        let pose = pose2(&cage, &def, &p);
        let global = pose2(&cage, &def, &Params { blend: 0.0, ..p });
        let nv = cage.len();
        let n0 = cage.normals_of(&cage.verts);
        let (fn0, fc) = faces2(&cage);
        let phi = pose.similarity.angle;
        let cay: Vec<[f64; 3]> = pose.edge_angle.iter().map(|a| [0.0, 0.0, (0.5 * (a - phi)).tan()]).collect();
        let mags = point_magnitudes(&fn0, &fc, &cage.lengths_of(&cage.verts), &pose.lambda, &cay, &global.eta, &global.balanced, global.similarity.scale, nu);
        for i in 0..c.count {
            let row = c.row(i);
            let q: Vec<f64> = (0..nv).map(|j| row[4 * j] + row[4 * j + 1]).collect();
            let t = (0..nv).map(|j| q[j] * (0.5 * (pose.vertex_angle[j] - phi)).tan()).sum::<f64>() / q.iter().sum::<f64>();
            let pm = DMat2::from_angle(phi + 2.0 * t.atan());
            let mut y = DVec2::ZERO;
            for j in 0..nv {
                y += s2::recombine(&row[4 * j..4 * j + 4], nu) * (pm.transpose() * def[j]);
            }
            for k in 0..nv {
                y += s2::face_kn(&row[4 * nv + 3 * k..4 * nv + 3 * k + 3], n0[k], nu) * mags[k];
            }
            let want = pm * y;
            let got = DVec2::new(out[2 * i], out[2 * i + 1]);
            prop_assert!((got - want).length() < 1e-10 * cage.diameter, "{name} β {blend} ν {nu}: point {i}: {got:?} vs {want:?}");
        }
        Ok(())
    });
}

/// A part of the cage turned by π (the Cayley map's singularity) gives finite points, and
/// the whole cage turned by π maps the points exactly.
#[test]
fn half_turns_stay_finite() {
    let input = (cage3(), rotation(), samples3(12), cage2(), -PI..PI, prop::collection::vec(probe2(&[1e-2]), 12));
    check("point rotations: half turns give finite points", 16, input, |((name, cage), q, samples, (n2, c2), dir, probes)| {
        let n = q * DVec3::Z;
        let c = cage.verts.iter().sum::<DVec3>() / cage.len() as f64;
        let half = DQuat::from_axis_angle(n, PI);
        let def: Vec<DVec3> = cage.verts.iter().map(|v| if (*v - c).dot(n) > 0.0 { c + half * (*v - c) } else { *v }).collect();
        let turned: Vec<DVec3> = cage.verts.iter().map(|v| c + half * (*v - c)).collect();
        let any = AnyCage::D3(cage.clone());
        let pts = inside3(&cage, &samples);
        prop_assume!(!pts.is_empty());
        let co = coords(&any, &pts, Precision::F64)?;
        let n2d = DVec2::new(dir.cos(), dir.sin());
        let cc = c2.verts.iter().sum::<DVec2>() / c2.len() as f64;
        // The vertices on one side, turned by π about their own centre.
        let side: Vec<bool> = c2.verts.iter().map(|v| (*v - cc).dot(n2d) > 0.0).collect();
        prop_assume!(side.iter().any(|s| *s));
        let cs = c2.verts.iter().zip(&side).filter(|(_, s)| **s).map(|(v, _)| *v).sum::<DVec2>() / side.iter().filter(|s| **s).count() as f64;
        let def2: Vec<DVec2> = c2.verts.iter().zip(&side).map(|(v, s)| if *s { 2.0 * cs - *v } else { *v }).collect();
        let any2 = AnyCage::D2(c2.clone());
        let pts2 = points2(&c2, &probes);
        prop_assume!(!pts2.is_empty());
        let co2 = coords(&any2, &pts2, Precision::F64)?;
        for p in all_params() {
            let out = deform(&any, &co, &flat3(&def), &p)?;
            prop_assert!(out.iter().all(|x| x.is_finite()), "{name} {p:?}: non-finite point");
            let out = deform(&any, &co, &flat3(&turned), &p)?;
            for i in 0..pts.len() / 3 {
                let want = c + half * (DVec3::from_slice(&pts[3 * i..]) - c);
                prop_assert!((DVec3::from_slice(&out[3 * i..]) - want).length() < 1e-9 * cage.diameter, "{name} {p:?}: half-turn similarity");
            }
            let out = deform(&any2, &co2, &flat2(&def2), &p)?;
            prop_assert!(out.iter().all(|x| x.is_finite()), "{n2} {p:?}: non-finite point");
        }
        Ok(())
    });
}

/// f32 storage (the same kernel on f32 columns) against f64 storage.
#[test]
fn f32_storage_matches_f64_storage() {
    let input = (cage3(), samples3(40), rotation(), jitter(3 * 64, 0.2), 0.0f64..0.45);
    check("point rotations: f32 storage within 2e-5 of f64", 12, input, |((name, cage), samples, q, jit, nu)| {
        let any = AnyCage::D3(cage.clone());
        let pts = inside3(&cage, &samples);
        let n = pts.len() / 3;
        let (c32, c64) = (coords(&any, &pts, Precision::F32)?, coords(&any, &pts, Precision::F64)?);
        let def: Vec<DVec3> = cage.verts.iter().enumerate().map(|(i, v)| q * (*v * 1.3) + DVec3::new(0.4, -2.0, 1.0) + DVec3::from_slice(&jit[(3 * i) % (jit.len() - 2)..]) * cage.diameter).collect();
        for blend in [0.5, 1.0] {
            for (bulging, sigma) in [(Bulging::None, 0.0), (Bulging::SolidAngle, 1.0), (Bulging::SweptVolume, 0.7)] {
                let p = Params { nu, blend, bulging, sigma, rotations: Rotations::Point };
                let f32s = build_coefficients(&any, Method::Somigliana, Precision::F32, &flat3(&def), &p).map_err(|e| TestCaseError::fail(e.to_string()))?;
                let f64s = build_coefficients(&any, Method::Somigliana, Precision::F64, &flat3(&def), &p).map_err(|e| TestCaseError::fail(e.to_string()))?;
                prop_assert!(matches!(f32s.kernel, Kernel::PointRotation(_)), "{name}: f32 frames use the point-rotation kernel");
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

/// The increment over the global variant's magnitudes, `δ' = m̄ − m'`, is an equilibrium
/// projection (an orthogonal one in the `w`-weighted norm) of `δ_k = 2 [(1 + c) v_k +
/// c (d − 1)(λ̄ − s)]`, and each stretch variation `v_k` lies in the range of the pose's own
/// `λ_j − λ̄`; so `‖δ'‖_w ≤ √(Σ w) · 2 [(1 + c) max_j |λ_j − λ̄| + c (d − 1) |λ̄ − s|]`, on any
/// cage and under any pose. (A strain fit of the normal stretches without that limit broke
/// this by three orders of magnitude on random polygons.)
fn within_the_stretch_bound(w: &[f64], lambda: &[f64], s: f64, nu: f64, dim: usize, mags: &[f64], global: &[f64]) -> Result<(), String> {
    let total: f64 = w.iter().sum();
    let lbar = w.iter().zip(lambda).map(|(a, l)| a * l).sum::<f64>() / total;
    let spread = lambda.iter().fold(0.0f64, |m, l| m.max((l - lbar).abs()));
    let c = nu / (1.0 - 2.0 * nu);
    let bound = total.sqrt() * 2.0 * ((1.0 + c) * spread + c * (dim - 1) as f64 * (lbar - s).abs());
    let norm = w.iter().zip(mags.iter().zip(global)).map(|(a, (m, g))| a * (m - g) * (m - g)).sum::<f64>().sqrt();
    if norm <= bound * (1.0 + 1e-9) + 1e-12 * total.sqrt() * global.iter().fold(0.0f64, |m, g| m.max(g.abs())) {
        Ok(())
    } else {
        Err(format!("increment norm {norm:e} above the bound {bound:e}"))
    }
}

#[test]
fn magnitudes_stay_within_the_range_of_the_pose_stretches() {
    use somigliana_core::deform::corotation::{point_magnitudes2, point_magnitudes3, stretch_field};
    let input = (cage2(), jitter(2 * 16, 0.6), cage3(), jitter(3 * 64, 0.3), 0.05f64..1.0, 0.0f64..0.45);
    check("point rotations: magnitudes bounded by the pose's stretches", 48, input, |((n2, c2), j2, (n3, c3), j3, blend, nu)| {
        for (bulging, sigma) in [(Bulging::None, 0.0), (Bulging::SolidAngle, 1.0), (Bulging::SweptVolume, 1.5)] {
            let p = Params { nu, blend, bulging, sigma, rotations: Rotations::Point };
            let def2 = pose_of2(&c2, &j2);
            let (pose, global) = (pose2(&c2, &def2, &p), pose2(&c2, &def2, &Params { blend: 0.0, ..p }));
            let mags = point_magnitudes2(&c2, &pose, &global, nu);
            prop_assert!(mags.iter().all(|m| m.is_finite()), "{n2}: finite magnitudes");
            within_the_stretch_bound(&c2.lengths_of(&c2.verts), &pose.lambda, global.similarity.scale, nu, 2, &mags, &global.balanced).map_err(|e| TestCaseError::fail(format!("{n2} {p:?}: {e}")))?;
            let def3 = pose_of3(&c3, &j3);
            let (pose, global) = (pose3(&c3, &def3, &p), pose3(&c3, &def3, &Params { blend: 0.0, ..p }));
            let mags = point_magnitudes3(&c3, &pose, &global, nu);
            prop_assert!(mags.iter().all(|m| m.is_finite()), "{n3}: finite magnitudes");
            within_the_stretch_bound(&c3.areas_of(&c3.verts), &pose.lambda, global.similarity.scale, nu, 3, &mags, &global.balanced).map_err(|e| TestCaseError::fail(format!("{n3} {p:?}: {e}")))?;
        }
        // The stretch field itself (given centroid offsets of zero weighted mean, as the
        // engine's): it reproduces stretches linear in position exactly, and
        // keeps every variation within the range of the data's (random data, where a plain
        // least-squares fit overshoots now and then).
        let (fn0, fc) = faces2(&c2);
        let w = c2.lengths_of(&c2.verts);
        let total: f64 = w.iter().sum();
        let centre = [0, 1].map(|i| fc.iter().zip(&w).map(|(c, a)| a * c[i]).sum::<f64>() / total);
        let arms: Vec<[f64; 2]> = fc.iter().map(|c| [c[0] - centre[0], c[1] - centre[1]]).collect();
        let linear: Vec<f64> = arms.iter().map(|a| 1.0 + 0.3 * a[0] - 0.2 * a[1]).collect();
        let (mean, var) = stretch_field(&arms, &w, &linear);
        for k in 0..arms.len() {
            prop_assert!((mean + var[k] - linear[k]).abs() < 1e-9, "{n2}: face {k}: the field of linear data gives {} for {}", mean + var[k], linear[k]);
        }
        let random: Vec<f64> = (0..fn0.len()).map(|k| 1.0 + j2[k % j2.len()]).collect();
        let (mean, var) = stretch_field(&arms, &w, &random);
        let (lo, hi) = random.iter().fold((f64::MAX, f64::MIN), |(a, b), l| (a.min(l - mean), b.max(l - mean)));
        prop_assert!(var.iter().all(|v| *v >= lo - 1e-15 && *v <= hi + 1e-15), "{n2}: a variation outside [{lo}, {hi}]: {var:?}");
        Ok(())
    });
}

/// The bending share (docs/math.md#point-rotations) on random cages' face centroids, for a
/// stretch linear in position `l₀ + g₀ · x` (so `λ̄ = l₀`, `g = g₀`): rotations whose field
/// has the curl of bent fibres times `κ`, `ω = κ (l₀)⁻¹ · ½ (g₀ × x)` (2D: `κ (l₀)⁻¹ (g₀ × x)_z`), give
/// the share `κ` limited to `[0, 1]`, whatever curl-free field (a constant, in 3D also a
/// symmetric gradient) is added to them; rotations that do not vary give 0, and scaling the stretches
/// changes nothing.
#[test]
fn bending_share_is_the_part_of_the_stretch_gradient_the_rotations_explain() {
    use somigliana_core::deform::corotation::bending_share;
    let input = (cage2(), cage3(), -1.0f64..2.0, prop::collection::vec(-1.0f64..1.0, 3), prop::collection::vec(-1.0f64..1.0, 9), 0.5f64..2.0, 0.1f64..10.0);
    check("point rotations: the bending share", 48, input, |((n2, c2), (n3, c3), kappa, g0, m, l0, scale)| {
        let sym = |i: usize, j: usize| 0.5 * (m[3 * i + j] + m[3 * j + i]);
        let want = kappa.clamp(0.0, 1.0);
        let g3 = DVec3::new(g0[0], g0[1], g0[2]);
        prop_assume!(g3.truncate().length() > 0.1);
        let (_, fc2) = faces2(&c2);
        let (_, fc3) = faces3(&c3);
        for (name, cen, w) in [(&n2, fc2, c2.lengths_of(&c2.verts)), (&n3, fc3, c3.areas_of(&c3.verts))] {
            let d = cen[0].len();
            let total: f64 = w.iter().sum();
            let centre: Vec<f64> = (0..d).map(|i| cen.iter().zip(&w).map(|(c, a)| a * c[i]).sum::<f64>() / total).collect();
            let x: Vec<DVec3> = cen.iter().map(|c| DVec3::new(c[0] - centre[0], c[1] - centre[1], if d == 3 { c[2] - centre[2] } else { 0.0 })).collect();
            let g = if d == 2 { DVec3::new(g3.x, g3.y, 0.0) } else { g3 };
            let lambda: Vec<f64> = x.iter().map(|p| l0 + g.dot(*p)).collect();
            // ω = 2c with curl κ g / l₀: c = κ/(4 l₀) g × x (2D: κ/(2 l₀) (g × x)_z), plus a curl-free part.
            let cay: Vec<[f64; 3]> = x
                .iter()
                .map(|p| {
                    let bent = g.cross(*p) * (kappa / (if d == 2 { 2.0 } else { 4.0 } * l0));
                    let free = DVec3::new((0..3).map(|j| sym(0, j) * p[j]).sum(), (0..3).map(|j| sym(1, j) * p[j]).sum(), (0..3).map(|j| sym(2, j) * p[j]).sum()) + 0.3;
                    // In 2D only a constant is free of curl.
                    let c = bent + if d == 2 { DVec3::splat(0.3) } else { free };
                    if d == 2 { [0.0, 0.0, c.z] } else { c.to_array() }
                })
                .collect();
            let share = |lam: &[f64], cay: &[[f64; 3]]| if d == 2 {
                let a: Vec<[f64; 2]> = x.iter().map(|p| [p.x, p.y]).collect();
                bending_share(&a, &w, lam, cay)
            } else {
                let a: Vec<[f64; 3]> = x.iter().map(|p| p.to_array()).collect();
                bending_share(&a, &w, lam, cay)
            };
            let got = share(&lambda, &cay);
            prop_assert!((got - want).abs() < 1e-9, "{name}: share {got} for κ {kappa}");
            let scaled: Vec<f64> = lambda.iter().map(|l| scale * l).collect();
            prop_assert!((share(&scaled, &cay) - got).abs() < 1e-9, "{name}: scaling the stretches by {scale} changes the share");
            let still = vec![[0.1, -0.2, 0.3]; x.len()];
            let none = share(&lambda, &still);
            prop_assert!(none.abs() < 1e-12, "{name}: rotations that do not vary confirm a share {none}");
        }
        Ok(())
    });
}
