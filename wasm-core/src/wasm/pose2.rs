//! The 2D pose intermediates across the boundary: steps 1–6 of the Somigliana deformation
//! (docs/math.md#deformation-pipeline) as the engine computes them for one deformed cage, for
//! the teaching tool to show (`crate::deform::somigliana2::Pose2`). No math here beyond
//! flattening vectors; the unblended rotations are the engine's rotations at β = 1, where the
//! Cayley blend is the identity.

use super::{js_err, params_of, RawCage};
use crate::cage::AnyCage;
use crate::deform::somigliana2::{pose2, vertex_normals2, Pose2};
use crate::error::Error;
use glam::DVec2;
use wasm_bindgen::prelude::*;

fn flat(v: &[DVec2]) -> Vec<f64> {
    v.iter().flat_map(|p| [p.x, p.y]).collect()
}

/// Steps 1–6 of one 2D pose. Edge `k` is the cage's `k`-th oriented edge
/// (`RawCage::orientedFaces`); vectors are flat xy.
#[wasm_bindgen]
pub struct RawPose2 {
    pose: Pose2,
    local: Pose2,
    rest_vertex_normals: Vec<DVec2>,
    vertex_normals: Vec<DVec2>,
}

/// Computes steps 1–6 for the deformed cage `deformed` (flat xy, the rest cage's vertex order)
/// with the parameters of `RawCoordinates::frame` (`bulging`: a `Bulging` code).
#[wasm_bindgen(js_name = pose2)]
pub fn raw_pose2(cage: &RawCage, deformed: &[f64], nu: f64, blend: f64, bulging: u32, sigma: f64) -> Result<RawPose2, JsError> {
    let c = match &cage.cage {
        AnyCage::D2(c) => c,
        AnyCage::D3(_) => return Err(js_err(Error::BadArgument { message: "pose2 needs a 2D cage; this one is 3D".into() })),
    };
    let p = params_of(nu, blend, bulging, sigma).map_err(js_err)?;
    p.validate().map_err(js_err)?;
    let def = c.read_pose(deformed).map_err(|e| js_err(e.into()))?;
    let pose = pose2(c, &def, &p);
    let local = pose2(c, &def, &crate::deform::Params { blend: 1.0, ..p });
    let rest_len = c.lengths_of(&c.verts);
    Ok(RawPose2 {
        pose,
        local,
        rest_vertex_normals: vertex_normals2(c, &c.verts, &rest_len),
        vertex_normals: vertex_normals2(c, &def, &rest_len),
    })
}

#[wasm_bindgen]
impl RawPose2 {
    /// Step 1: the scale s of the similarity fit `V ≈ s R V⁰ + t`.
    #[wasm_bindgen(getter)]
    pub fn scale(&self) -> f64 {
        self.pose.similarity.scale
    }
    /// Step 1: the angle of R.
    #[wasm_bindgen(getter)]
    pub fn angle(&self) -> f64 {
        self.pose.similarity.angle
    }
    /// Step 1: t (2 numbers).
    pub fn translation(&self) -> Vec<f64> {
        flat(&[self.pose.similarity.translation])
    }
    /// The registered rest cage `s R V⁰ + t` (flat).
    pub fn registered(&self) -> Vec<f64> {
        flat(&self.pose.registered)
    }
    /// Step 2: the blended edge rotations R_k, as angles.
    #[wasm_bindgen(js_name = edgeAngle)]
    pub fn edge_angle(&self) -> Vec<f64> {
        self.pose.edge_angle.clone()
    }
    /// Step 2: the unblended edge rotations R̂_k (n⁰_k ↦ n_k), as angles.
    #[wasm_bindgen(js_name = edgeLocal)]
    pub fn edge_local(&self) -> Vec<f64> {
        self.local.edge_angle.clone()
    }
    /// Step 3: the blended vertex rotations R_i, as angles.
    #[wasm_bindgen(js_name = vertexAngle)]
    pub fn vertex_angle(&self) -> Vec<f64> {
        self.pose.vertex_angle.clone()
    }
    /// Step 3: the unblended vertex rotations R̂_i (n⁰_i ↦ n_i), as angles.
    #[wasm_bindgen(js_name = vertexLocal)]
    pub fn vertex_local(&self) -> Vec<f64> {
        self.local.vertex_angle.clone()
    }
    /// Step 3: the rest vertex normals n⁰_i (flat).
    #[wasm_bindgen(js_name = restVertexNormals)]
    pub fn rest_vertex_normals(&self) -> Vec<f64> {
        flat(&self.rest_vertex_normals)
    }
    /// Step 3: the deformed vertex normals n_i (flat).
    #[wasm_bindgen(js_name = vertexNormals)]
    pub fn vertex_normals(&self) -> Vec<f64> {
        flat(&self.vertex_normals)
    }
    /// Step 4: the tangential stretches λ_k.
    pub fn lambda(&self) -> Vec<f64> {
        self.pose.lambda.clone()
    }
    /// Step 4: the normal stretches η_k (bulging included).
    pub fn eta(&self) -> Vec<f64> {
        self.pose.eta.clone()
    }
    /// Step 5: the traction magnitudes m_k.
    pub fn magnitude(&self) -> Vec<f64> {
        self.pose.magnitude.clone()
    }
    /// Step 5: the traction directions t_k = R_k n⁰_k (flat).
    pub fn direction(&self) -> Vec<f64> {
        flat(&self.pose.direction)
    }
    /// Step 6: the magnitudes m′_k after the equilibrium projection.
    pub fn balanced(&self) -> Vec<f64> {
        self.pose.balanced.clone()
    }
    /// Step 6: the net force `Σ A⁰_k m_k t_k` before the projection (2 numbers).
    #[wasm_bindgen(js_name = netForce)]
    pub fn net_force(&self) -> Vec<f64> {
        flat(&[self.pose.net_force])
    }
}
