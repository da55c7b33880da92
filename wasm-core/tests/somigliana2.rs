//! 2D Somigliana coordinates: closed form vs adaptive quadrature, ν-free recombination, the
//! parameters matter, f32 storage. Partition of unity, reproduction and the deformation's
//! similarity guarantees at random points and similarities: prop_coords.rs, prop_pipeline.rs.

#![allow(clippy::needless_range_loop)]

mod common;

use common::{flat2, interior_points, polygons, Rng};
use glam::{DMat2, DVec2};
use somigliana_core::cage2::Cage2;
use somigliana_core::coords::somigliana2::{face_kn, recombine, somigliana2_point};
use somigliana_core::deform::{Bulging, Params};
use somigliana_core::engine::deform_f64;
use somigliana_core::kernels::gauss::{fixed, gauss_legendre01};
use somigliana_core::kernels::kelvin::{displacement2, traction2};
use somigliana_core::{precompute, AnyCage, Method, Precision, PrecomputeOptions};

/// Integrates `f(y, s)` along edge a→b (s = arclength) by a 30-point Gauss–Legendre rule
/// on a geometrically graded partition that refines towards the foot of x (piece widths
/// h/2, h, 2h, … away from the foot, h the distance to the edge line): each piece lies at
/// least its own width from the integrand's complex singularities, so the rule converges
/// exponentially, independently of the closed forms under test.
fn edge_quad<const N: usize>(a: DVec2, b: DVec2, x: DVec2, f: &dyn Fn(DVec2, f64) -> [f64; N]) -> [f64; N] {
    let rule = gauss_legendre01(30);
    let e = b - a;
    let len = e.length();
    let t = e / len;
    let h = (x - a).perp_dot(t).abs().max(1e-300);
    let foot = ((x - a).dot(t)).clamp(0.0, len);
    let mut cuts = vec![0.0, len, foot];
    for dir in [-1.0, 1.0] {
        let mut w = 0.5 * h;
        loop {
            let c = foot + dir * w;
            if c <= 0.0 || c >= len {
                break;
            }
            cuts.push(c);
            w *= 2.0;
        }
    }
    cuts.sort_by(|p, q| p.partial_cmp(q).unwrap());
    let g = |s: f64| f(a + t * s, s);
    let mut out = [0.0; N];
    for w in cuts.windows(2) {
        if w[1] > w[0] {
            let r = fixed(&g, w[0], w[1], &rule);
            for j in 0..N {
                out[j] += r[j];
            }
        }
    }
    out
}

/// Brute-force quadrature of the ν-free definitions: per vertex [Qxx, Qyy, Qxy, w],
/// per edge [l, gx, gy].
fn quad_coords(cage: &Cage2, x: DVec2) -> (Vec<f64>, Vec<f64>) {
    let n = cage.len();
    let mut v = vec![0.0; 4 * n];
    let mut fo = vec![0.0; 3 * n];
    for k in 0..n {
        let (ia, ib) = cage.edge(k);
        let (a, b) = (cage.verts[ia], cage.verts[ib]);
        let len = (b - a).length();
        let nrm = DVec2::new((b - a).y, -(b - a).x) / len;
        let r8 = edge_quad::<8>(a, b, x, &|y, s| {
            let r = y - x;
            let r2 = r.length_squared();
            let nr = nrm.dot(r);
            let (pa, pb) = (1.0 - s / len, s / len);
            let q = [nr * r.x * r.x / (r2 * r2), nr * r.y * r.y / (r2 * r2), nr * r.x * r.y / (r2 * r2), (r.x * nrm.y - r.y * nrm.x) / r2];
            [pa * q[0], pa * q[1], pa * q[2], pa * q[3], pb * q[0], pb * q[1], pb * q[2], pb * q[3]]
        });
        for j in 0..4 {
            v[4 * ia + j] += r8[j];
            v[4 * ib + j] += r8[4 + j];
        }
        let f3 = edge_quad::<3>(a, b, x, &|y, _| {
            let r = y - x;
            let r2 = r.length_squared();
            [0.5 * r2.ln(), r.x * nrm.dot(r) / r2, r.y * nrm.dot(r) / r2]
        });
        fo[3 * k..3 * k + 3].copy_from_slice(&f3);
    }
    (v, fo)
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

#[test]
fn closed_form_matches_adaptive_quadrature_seed_11() {
    let mut rng = Rng(11);
    let mut worst: f64 = 0.0;
    for (name, poly) in polygons() {
        let cage = Cage2::new(&flat2(&poly)).unwrap();
        let n = cage.len();
        for (x, d) in interior_points(&cage, &mut rng, 6, &[1e-2, 1e-4, 1e-6]) {
            let (mut v, mut f) = (vec![0.0; 4 * n], vec![0.0; 3 * n]);
            somigliana2_point(&cage, x, &mut v, &mut f);
            let (qv, qf) = quad_coords(&cage, x);
            // Relative to the magnitude of each family of numbers at this point.
            for (fam, (a, b)) in [(&v, &qv), (&f, &qf)].iter().map(|(a, b)| (*a, *b)).enumerate() {
                let stride = if fam == 0 { 4 } else { 3 };
                for j in 0..stride {
                    let comp_a: Vec<f64> = a.iter().skip(j).step_by(stride).copied().collect();
                    let comp_b: Vec<f64> = b.iter().skip(j).step_by(stride).copied().collect();
                    let scale = max_abs(&comp_b).max(1e-300);
                    for (p, q) in comp_a.iter().zip(&comp_b) {
                        let rel = (p - q).abs() / scale;
                        worst = worst.max(rel);
                        assert!(rel <= 1e-10, "{name}: x = {x:?} (δ = {d}), family {fam} component {j}: closed {p} vs quadrature {q} (rel {rel:e})");
                    }
                }
            }
        }
    }
    eprintln!("worst relative difference closed form vs quadrature: {worst:e}");
}

// Partition of unity and reproduction at random points near the cage, either orientation,
// every ν: prop_coords.rs.

#[test]
fn nu_free_storage_recombines_to_the_full_kernels() {
    // Independent reference: quadrature of the full Kelvin traction and displacement kernels.
    let (_, poly) = &polygons()[2];
    let cage = Cage2::new(&flat2(poly)).unwrap();
    let n = cage.len();
    let x = DVec2::new(0.4, 1.7);
    let (mut v, mut f) = (vec![0.0; 4 * n], vec![0.0; 3 * n]);
    somigliana2_point(&cage, x, &mut v, &mut f);
    for nu in [0.0, 0.2, 0.3, 0.49] {
        let mut t_ref = vec![DMat2::ZERO; n];
        for k in 0..n {
            let (ia, ib) = cage.edge(k);
            let (a, b) = (cage.verts[ia], cage.verts[ib]);
            let len = (b - a).length();
            let nrm = DVec2::new((b - a).y, -(b - a).x) / len;
            let r = edge_quad::<8>(a, b, x, &|y, s| {
                let m = traction2(y - x, nrm, nu).to_cols_array();
                let (pa, pb) = (1.0 - s / len, s / len);
                [pa * m[0], pa * m[1], pa * m[2], pa * m[3], pb * m[0], pb * m[1], pb * m[2], pb * m[3]]
            });
            t_ref[ia] += DMat2::from_cols_slice(&r[..4]);
            t_ref[ib] += DMat2::from_cols_slice(&r[4..]);
            let kn = edge_quad::<2>(a, b, x, &|y, _| (displacement2(y - x, nu) * nrm).to_array());
            let got = face_kn(&f[3 * k..3 * k + 3], nrm, nu);
            assert!((got - DVec2::from_slice(&kn)).length() <= 1e-11 * DVec2::from_slice(&kn).length().max(1e-3), "edge {k}, ν {nu}: K n {got:?} vs {kn:?}");
        }
        for i in 0..n {
            let got = recombine(&v[4 * i..4 * i + 4], nu);
            let diff = (got - t_ref[i]).to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(diff <= 1e-11, "vertex {i}, ν {nu}: T_i differs from the kernel quadrature by {diff:e}");
        }
    }
}

fn deform_all(cage: &Cage2, pts: &[f64], def: &[DVec2], p: &Params) -> Vec<f64> {
    let any = AnyCage::D2(cage.clone());
    let n = pts.len() / 2;
    let opts = PrecomputeOptions { precision: Precision::F64, ..Default::default() };
    let coords = precompute(&any, Method::Somigliana, pts, 0..n, opts, None).unwrap();
    let mut out = vec![0.0; pts.len()];
    deform_f64(&any, &coords, &flat2(def), p, &mut out).unwrap();
    out
}

// Rest pose, similarity invariance and equivariance for every mode and random similarities:
// prop_pipeline.rs.

#[test]
fn parameters_change_the_deformation() {
    // Guards against a parameter being silently ignored: each one, changed alone on a bent
    // cage, must move the points.
    let (_, poly) = &polygons()[0];
    let cage = Cage2::new(&flat2(poly)).unwrap();
    let pts = vec![1.0, 1.0, 0.5, 1.5, 1.5, 0.3];
    let def = vec![DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.3), DVec2::new(2.4, 2.2), DVec2::new(-0.3, 1.8)];
    let base = Params { nu: 0.3, blend: 0.5, bulging: Bulging::SweptVolume, sigma: 1.0, ..Params::default() };
    let b = deform_all(&cage, &pts, &def, &base);
    for p in [
        Params { nu: 0.1, ..base },
        Params { blend: 0.0, ..base },
        Params { bulging: Bulging::None, ..base },
        Params { bulging: Bulging::SolidAngle, ..base },
        Params { sigma: 0.0, ..base },
    ] {
        let o = deform_all(&cage, &pts, &def, &p);
        let d = o.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(d > 1e-4, "{p:?} gave the same points as {base:?} (max difference {d:e})");
    }
}

#[test]
fn f32_storage_stays_close_to_f64() {
    let (_, poly) = &polygons()[3];
    let cage = Cage2::new(&flat2(poly)).unwrap();
    let any = AnyCage::D2(cage.clone());
    let mut rng = Rng(5);
    let pts: Vec<f64> = interior_points(&cage, &mut rng, 50, &[]).iter().flat_map(|(p, _)| [p.x, p.y]).collect();
    let n = pts.len() / 2;
    let def: Vec<f64> = flat2(&cage.verts.iter().map(|v| DMat2::from_angle(0.3) * *v * 1.2 + DVec2::new(0.1, 0.3 * v.x)).collect::<Vec<_>>());
    let p = Params { blend: 0.7, sigma: 1.0, ..Params::default() };
    let mut outs = Vec::new();
    for precision in [Precision::F32, Precision::F64] {
        let c = precompute(&any, Method::Somigliana, &pts, 0..n, PrecomputeOptions { precision, ..Default::default() }, None).unwrap();
        let mut out = vec![0.0; pts.len()];
        deform_f64(&any, &c, &def, &p, &mut out).unwrap();
        outs.push(out);
    }
    let d = outs[0].iter().zip(&outs[1]).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(d < 1e-5 * cage.diameter, "f32 storage differs by {d:e}");
}
