//! Steps 1–6 of the Somigliana deformation in 2D (docs/math.md#deformation-pipeline): everything that depends on
//! the deformed cage but not on the points. Step 7 (per point) is the dot product of each
//! point's stored coordinates with the coefficients of [`super::step7::PoseCoefficients::somigliana2`].

use super::linalg::{angle_between2, cayley_blend_angle, sym_pinv, wrap_angle};
use super::params::{Bulging, Params};
use super::similarity::{fit2, Similarity2};
use crate::cage2::{twice_signed_area, Cage2};
use glam::DVec2;
use std::f64::consts::PI;

/// Every per-pose quantity of the 2D pipeline, kept for inspection (the teaching tool shows
/// them) and for building the per-point coefficients.
#[derive(Debug, Clone)]
pub struct Pose2 {
    /// Step 1: the least-squares similarity `V ≈ s R V⁰ + t`.
    pub similarity: Similarity2,
    /// The registered rest cage `s R V⁰ + t`.
    pub registered: Vec<DVec2>,
    /// Step 2: blended edge rotations, as angles.
    pub edge_angle: Vec<f64>,
    /// Step 3: blended vertex rotations, as angles.
    pub vertex_angle: Vec<f64>,
    /// Step 4: tangential stretch λ_k and normal stretch η_k.
    pub lambda: Vec<f64>,
    pub eta: Vec<f64>,
    /// Step 5: traction magnitudes m_k and directions t_k = R_k n⁰_k.
    pub magnitude: Vec<f64>,
    pub direction: Vec<DVec2>,
    /// Step 6: magnitudes after the equilibrium projection.
    pub balanced: Vec<f64>,
    /// Net force `Σ A⁰_k m_k t_k` before the projection.
    pub net_force: DVec2,
}

/// Vertex normals `normalize(Σ_{e∋i} L⁰_e · perp(b_e − a_e))` of the cage `v` (docs/math.md#step-3-vertex-rotations).
pub fn vertex_normals2(cage: &Cage2, v: &[DVec2], rest_len: &[f64]) -> Vec<DVec2> {
    let mut out = vec![DVec2::ZERO; cage.len()];
    for k in 0..cage.len() {
        let (a, b) = cage.edge(k);
        let e = v[b] - v[a];
        let p = DVec2::new(e.y, -e.x) * rest_len[k];
        out[a] += p;
        out[b] += p;
    }
    out.iter().map(|n| n.normalize_or_zero()).collect()
}

/// Computes steps 1–6 for the deformed cage `def` (same vertex order as the rest cage).
pub fn pose2(cage: &Cage2, def: &[DVec2], p: &Params) -> Pose2 {
    let rest = &cage.verts;
    let nv = cage.len();
    let beta = p.blend;
    let sim = fit2(rest, def);
    let registered: Vec<DVec2> = rest.iter().map(|x| sim.apply(*x)).collect();
    let rest_len = cage.lengths_of(rest);
    let len = cage.lengths_of(def);
    let n0 = cage.normals_of(rest);
    let n1 = cage.normals_of(def);

    // Step 2: edge rotations, blended in Cayley space relative to R.
    let edge_angle: Vec<f64> = (0..nv)
        .map(|k| {
            let local = angle_between2(n0[k], n1[k]);
            sim.angle + cayley_blend_angle(wrap_angle(local - sim.angle), beta)
        })
        .collect();
    // Step 3: vertex rotations from the vertex normals.
    let vn0 = vertex_normals2(cage, rest, &rest_len);
    let vn1 = vertex_normals2(cage, def, &rest_len);
    let vertex_angle: Vec<f64> = (0..nv)
        .map(|i| {
            let local = angle_between2(vn0[i], vn1[i]);
            sim.angle + cayley_blend_angle(wrap_angle(local - sim.angle), beta)
        })
        .collect();

    // Step 4: stretches.
    let s = sim.scale;
    let lambda: Vec<f64> = (0..nv).map(|k| beta * len[k] / rest_len[k] + (1.0 - beta) * s).collect();
    let eta: Vec<f64> = match p.bulging {
        _ if p.sigma == 0.0 => lambda.clone(),
        Bulging::None => lambda.clone(),
        Bulging::SolidAngle => (0..nv)
            .map(|k| {
                let (a, b) = cage.edge(k);
                let th = vn1[a].perp_dot(vn1[b]).atan2(vn1[a].dot(vn1[b]));
                let th0 = vn0[a].perp_dot(vn0[b]).atan2(vn0[a].dot(vn0[b]));
                lambda[k] * (p.sigma * p.sigma * (th - th0) / (2.0 * PI)).exp()
            })
            .collect(),
        Bulging::SweptVolume => {
            let area_reg = s * s * cage.area_of(rest);
            (0..nv)
                .map(|k| {
                    let (a, b) = cage.edge(k);
                    let swept = 0.5 * twice_signed_area(&[def[a], def[b], registered[b], registered[a]]);
                    // A cage collapsed to a point (s = 0): no registered area, factor 1.
                    if area_reg > 0.0 { lambda[k] * (p.sigma * p.sigma * swept / area_reg).exp() } else { lambda[k] }
                })
                .collect()
        }
    };

    // Step 5: traction magnitudes and directions.
    let nu = p.nu;
    let magnitude: Vec<f64> =
        (0..nv).map(|k| 2.0 * (eta[k] + nu / (1.0 - 2.0 * nu) * (eta[k] + lambda[k]))).collect();
    let direction: Vec<DVec2> = (0..nv).map(|k| glam::DMat2::from_angle(edge_angle[k]) * n0[k]).collect();

    // Step 6: equilibrium, m' = m − t·G⁺ f with G = Σ A⁰ t tᵀ and f = Σ A⁰ m t.
    let mut g = [[0.0; 2]; 2];
    let mut f = DVec2::ZERO;
    for k in 0..nv {
        let t = direction[k];
        let a = rest_len[k];
        f += t * (a * magnitude[k]);
        g[0][0] += a * t.x * t.x;
        g[0][1] += a * t.x * t.y;
        g[1][1] += a * t.y * t.y;
    }
    g[1][0] = g[0][1];
    let gi = sym_pinv(g);
    let corr = DVec2::new(gi[0][0] * f.x + gi[0][1] * f.y, gi[1][0] * f.x + gi[1][1] * f.y);
    let balanced: Vec<f64> = (0..nv).map(|k| magnitude[k] - direction[k].dot(corr)).collect();

    Pose2 {
        similarity: sim,
        registered,
        edge_angle,
        vertex_angle,
        lambda,
        eta,
        magnitude,
        direction,
        balanced,
        net_force: f,
    }
}
