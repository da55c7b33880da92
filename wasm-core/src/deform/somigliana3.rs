//! Steps 1–6 of the Somigliana deformation in 3D (docs/math.md#deformation-pipeline): everything that depends on
//! the deformed cage but not on the points. Step 7 (per point) is the dot product of each
//! point's stored coordinates with the coefficients of [`super::step7::PoseCoefficients::somigliana3`].
//!
//! Rotations are blended in Cayley space through unit quaternions (see
//! [`super::linalg::cayley_blend`]), which keeps every step finite at relative rotations of
//! 180°, where the Cayley map itself is singular.
//!
//! Tangential stretch: `F_k` is the 3×2 map from the rest face's in-plane frame to the
//! deformed edge vectors; its singular values σ₁, σ₂ are the face's tangential stretches,
//! `A_k/A⁰_k = σ₁σ₂` and `½√(‖F_k‖² + 2A_k/A⁰_k) = (σ₁+σ₂)/2`. (Un-rotating the deformed
//! edges by `R_kᵀ` and projecting on the rest plane gives the same `F_k` when β = 1 and a
//! smaller one otherwise; the intrinsic form keeps the stated identity exact for every β:
//! docs/math.md#step-4-stretches.)

use super::linalg::{cayley_blend, cayley_vector, from_cayley_vector, quat_w_positive, sym_pinv};
use super::params::{Bulging, Params};
use super::similarity::{fit3, Similarity3};
use crate::cage3::Cage3;
use glam::{DMat3, DQuat, DVec3};
use std::f64::consts::PI;

/// Every per-pose quantity of the 3D pipeline.
#[derive(Debug, Clone)]
pub struct Pose3 {
    /// Step 1: the least-squares similarity `V ≈ s R V⁰ + t`.
    pub similarity: Similarity3,
    /// Step 2: blended face rotations.
    pub face_rotation: Vec<DQuat>,
    /// Step 3: vertex rotations.
    pub vertex_rotation: Vec<DQuat>,
    /// Step 4: tangential and normal stretches.
    pub lambda: Vec<f64>,
    pub eta: Vec<f64>,
    /// Step 5: traction magnitudes and directions `t_k = R_k n⁰_k`.
    pub magnitude: Vec<f64>,
    pub direction: Vec<DVec3>,
    /// Step 6: magnitudes after the equilibrium projection.
    pub balanced: Vec<f64>,
    /// Net force `Σ A⁰_k m_k t_k` before the projection.
    pub net_force: DVec3,
}

/// Orthonormal frame `(e₁, e₂, e₃)` of face `(a, b, c)`: `e₁` along `b − a`, `e₃` the normal.
/// `None` for a collapsed face (possible in a deformed cage).
pub fn face_frame(a: DVec3, b: DVec3, c: DVec3) -> Option<DMat3> {
    let e1 = (b - a).try_normalize()?;
    let e3 = (b - a).cross(c - a).try_normalize()?;
    let e2 = e3.cross(e1);
    Some(DMat3::from_cols(e1, e2, e3))
}

/// Tangential deformation gradient of a face: returns `(‖F‖²_F, A/A⁰)`.
pub fn face_gradient(rest: [DVec3; 3], def: [DVec3; 3]) -> (f64, f64) {
    let Some(fr) = face_frame(rest[0], rest[1], rest[2]) else {
        return (0.0, 0.0);
    };
    let (u, v) = (rest[1] - rest[0], rest[2] - rest[0]);
    // Rest edges in the rest frame: P⁰ = [[u·e1, v·e1], [u·e2, v·e2]].
    let (p00, p01, p10, p11) = (u.dot(fr.x_axis), v.dot(fr.x_axis), u.dot(fr.y_axis), v.dot(fr.y_axis));
    let det = p00 * p11 - p01 * p10;
    let (i00, i01, i10, i11) = (p11 / det, -p01 / det, -p10 / det, p00 / det);
    let (du, dv) = (def[1] - def[0], def[2] - def[0]);
    let c0 = du * i00 + dv * i10;
    let c1 = du * i01 + dv * i11;
    let frob2 = c0.length_squared() + c1.length_squared();
    let ratio = du.cross(dv).length() / u.cross(v).length();
    (frob2, ratio)
}

/// Vertex normals `normalize(Σ_{k∋i} A⁰_k (b−a)×(c−a))` of the cage with positions `v`.
pub fn vertex_normals3(cage: &Cage3, v: &[DVec3], rest_area: &[f64]) -> Vec<DVec3> {
    let mut out = vec![DVec3::ZERO; cage.len()];
    for (k, f) in cage.faces.iter().enumerate() {
        let n = (v[f[1]] - v[f[0]]).cross(v[f[2]] - v[f[0]]) * rest_area[k];
        for &i in f {
            out[i] += n;
        }
    }
    out.iter().map(|n| n.normalize_or_zero()).collect()
}

/// Signed solid angle of the spherical triangle of unit vectors `(a, b, c)`.
pub fn spherical_solid_angle(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    2.0 * a.dot(b.cross(c)).atan2(1.0 + a.dot(b) + b.dot(c) + c.dot(a))
}

/// Signed volume swept by triangle `reg` moving linearly to `def`, positive when `def`
/// lies outside (on the side of the outward normal). The two triangles and the three
/// bilinear side patches bound the region; each patch's `⅓∫ x·n dA` is a polynomial of
/// degree ≤ 2 in each parameter, integrated exactly by a 2×2 Gauss rule. Summed over a
/// closed cage this gives exactly `vol(def) − vol(reg)`.
pub fn swept_volume(reg: [DVec3; 3], def: [DVec3; 3]) -> f64 {
    let g = 0.5 / 3f64.sqrt();
    let nodes = [0.5 - g, 0.5 + g];
    let mut patches = 0.0;
    for e in 0..3 {
        let (p0, q0) = (reg[e], reg[(e + 1) % 3]);
        let (p1, q1) = (def[e], def[(e + 1) % 3]);
        for &u in &nodes {
            for &v in &nodes {
                let a = p0 * (1.0 - u) + q0 * u;
                let b = p1 * (1.0 - u) + q1 * u;
                let x = a * (1.0 - v) + b * v;
                let xu = (q0 - p0) * (1.0 - v) + (q1 - p1) * v;
                let xv = b - a;
                patches += 0.25 * x.dot(xu.cross(xv));
            }
        }
    }
    let tri = |t: [DVec3; 3]| t[0].dot(t[1].cross(t[2])) / 2.0;
    (tri(def) - tri(reg) + patches) / 3.0
}

/// Computes steps 1–6 for the deformed cage `def` (same vertex order as the rest cage).
pub fn pose3(cage: &Cage3, def: &[DVec3], p: &Params) -> Pose3 {
    let rest = &cage.verts;
    let nf = cage.faces.len();
    let beta = p.blend;
    let sim = fit3(rest, def);
    let rot = sim.rotation;
    let n0 = cage.normals_of(rest);
    let a0 = cage.areas_of(rest);

    // Step 2: face rotations R̂_k = F_k F⁰_kᵀ, blended relative to R.
    let face_rotation: Vec<DQuat> = cage
        .faces
        .iter()
        .map(|f| {
            if beta == 0.0 {
                return rot;
            }
            // A collapsed deformed face has no frame: it follows the global rotation.
            let (Some(f0), Some(f1)) = (face_frame(rest[f[0]], rest[f[1]], rest[f[2]]), face_frame(def[f[0]], def[f[1]], def[f[2]])) else {
                return rot;
            };
            let local = quat_w_positive(f1 * f0.transpose());
            (rot * cayley_blend(rot.conjugate() * local, beta)).normalize()
        })
        .collect();
    // Step 3: vertex rotations, the area-weighted Cayley average of the face rotations.
    let vertex_rotation: Vec<DQuat> = if beta == 0.0 {
        vec![rot; cage.len()]
    } else {
        let mut acc = vec![(DVec3::ZERO, 0.0f64); cage.len()];
        for (k, f) in cage.faces.iter().enumerate() {
            let c = cayley_vector(rot.conjugate() * face_rotation[k]);
            for &i in f {
                acc[i].0 += c * a0[k];
                acc[i].1 += a0[k];
            }
        }
        acc.iter().map(|(c, w)| (rot * from_cayley_vector(*c / *w)).normalize()).collect()
    };

    // Step 4: stretches.
    let s = sim.scale;
    let lambda: Vec<f64> = cage
        .faces
        .iter()
        .map(|f| {
            if beta == 0.0 {
                return s;
            }
            let (frob2, ratio) = face_gradient([rest[f[0]], rest[f[1]], rest[f[2]]], [def[f[0]], def[f[1]], def[f[2]]]);
            beta * 0.5 * (frob2 + 2.0 * ratio).sqrt() + (1.0 - beta) * s
        })
        .collect();
    let eta: Vec<f64> = match p.bulging {
        _ if p.sigma == 0.0 => lambda.clone(),
        Bulging::None => lambda.clone(),
        Bulging::SolidAngle => {
            let vn0 = vertex_normals3(cage, rest, &a0);
            let vn1 = vertex_normals3(cage, def, &a0);
            cage.faces
                .iter()
                .enumerate()
                .map(|(k, f)| {
                    let o = spherical_solid_angle(vn1[f[0]], vn1[f[1]], vn1[f[2]]);
                    let o0 = spherical_solid_angle(vn0[f[0]], vn0[f[1]], vn0[f[2]]);
                    lambda[k] * (p.sigma * p.sigma * (o - o0) / (4.0 * PI)).exp()
                })
                .collect()
        }
        Bulging::SweptVolume => {
            // Centre everything on the deformed centroid for precision.
            let c = def.iter().copied().sum::<DVec3>() / def.len() as f64;
            let reg: Vec<DVec3> = rest.iter().map(|x| sim.apply(*x) - c).collect();
            let vol_reg = s * s * s * cage.volume_of(rest);
            cage.faces
                .iter()
                .enumerate()
                .map(|(k, f)| {
                    let sw = swept_volume(
                        [reg[f[0]], reg[f[1]], reg[f[2]]],
                        [def[f[0]] - c, def[f[1]] - c, def[f[2]] - c],
                    );
                    // A cage collapsed to a point (s = 0) has no registered volume to compare
                    // against, and nothing left to bulge: the factor is 1 there, not 0/0.
                    if vol_reg > 0.0 { lambda[k] * (p.sigma * p.sigma * sw / vol_reg).exp() } else { lambda[k] }
                })
                .collect()
        }
    };

    // Step 5.
    let nu = p.nu;
    let magnitude: Vec<f64> =
        (0..nf).map(|k| 2.0 * (eta[k] + nu / (1.0 - 2.0 * nu) * (eta[k] + 2.0 * lambda[k]))).collect();
    let direction: Vec<DVec3> = (0..nf).map(|k| face_rotation[k] * n0[k]).collect();

    // Step 6: equilibrium.
    let mut g = [[0.0; 3]; 3];
    let mut force = DVec3::ZERO;
    for k in 0..nf {
        let t = direction[k].to_array();
        force += direction[k] * (a0[k] * magnitude[k]);
        for i in 0..3 {
            for j in 0..3 {
                g[i][j] += a0[k] * t[i] * t[j];
            }
        }
    }
    let gi = sym_pinv(g);
    let fa = force.to_array();
    let corr = DVec3::new(
        gi[0][0] * fa[0] + gi[0][1] * fa[1] + gi[0][2] * fa[2],
        gi[1][0] * fa[0] + gi[1][1] * fa[1] + gi[1][2] * fa[2],
        gi[2][0] * fa[0] + gi[2][1] * fa[1] + gi[2][2] * fa[2],
    );
    let balanced: Vec<f64> = (0..nf).map(|k| magnitude[k] - direction[k].dot(corr)).collect();

    Pose3 {
        similarity: sim,
        face_rotation,
        vertex_rotation,
        lambda,
        eta,
        magnitude,
        direction,
        balanced,
        net_force: force,
    }
}
