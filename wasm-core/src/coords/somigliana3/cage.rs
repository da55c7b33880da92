//! The coordinates of one point or two for a whole cage: the faces' contributions summed
//! per vertex, with the cage's point-independent data prepared once ([`Prepared`]).

use super::edge::{FaceEdge, FaceEdges};
use super::face::face_contribution_by;
use super::geometry::{Consts, CornerR, FaceGeometry};
use super::{FACE_STRIDE, VERTEX_STRIDE};
use crate::coords::lane2::{Lane, F2};
use glam::DVec3;

/// Writes the ν-free Somigliana coordinates of point `x` for the closed triangle cage
/// (`verts`, `faces` oriented counter-clockwise seen from outside, outward normal
/// `normalize((b − a) × (c − a))`).
///
/// `vert_out.len() == 9 * verts.len()`: per vertex `i`,
/// `[Qxx, Qyy, Qzz, Qxy, Qxz, Qyz, wx, wy, wz]` with `Q_i = ∫ φ_i (n·r) r rᵀ / r⁵ dσ` and
/// `w_i = ∫ φ_i (r × n) / r³ dσ`, `r = y − x`.
/// `face_out.len() == 4 * faces.len()`: per face `k`, `[a_k, gx, gy, gz]` with
/// `a_k = ∫_k 1/r dσ` and `g_k = ∫_k r (r·n_k) / r³ dσ`.
/// Both slices are overwritten. Closed form; cost per face: one `atan2`, one `ln_1p` per
/// cage edge (its two faces share it: see [`Prepared`]),
/// seven square roots and a few hundred flops. `x` must lie strictly inside the cage for
/// the partition of unity and the reproduction to hold (the integrals themselves are
/// defined and finite everywhere off the cage).
///
/// # Panics
/// If the output slices have the wrong lengths.
///
/// ```
/// use glam::{DMat3, DVec3};
/// use somigliana_core::coords::somigliana3::{face_kn, recombine, somigliana3_point};
/// use somigliana_core::kernels::kelvin::rest_traction;
/// let verts = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
/// let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
/// let x = DVec3::new(0.2, 0.3, 0.1);
/// let (mut v, mut f) = (vec![0.0; 9 * 4], vec![0.0; 4 * 4]);
/// somigliana3_point(&verts, &faces, x, &mut v, &mut f);
/// let nu = 0.3;
/// let mut sum = DMat3::ZERO;
/// let mut y = DVec3::ZERO;
/// for i in 0..4 {
///     let t = recombine(&v[9 * i..9 * i + 9], nu);
///     sum += t;
///     y += t * verts[i];
/// }
/// for (k, fc) in faces.iter().enumerate() {
///     let (a, b, c) = (verts[fc[0]], verts[fc[1]], verts[fc[2]]);
///     let n = (b - a).cross(c - a).normalize();
///     y += face_kn(&f[4 * k..4 * k + 4], n, nu) * rest_traction(3, nu);
/// }
/// assert!((sum - DMat3::IDENTITY).to_cols_array().iter().all(|e| e.abs() < 1e-13));
/// assert!((y - x).length() < 1e-13);
/// ```
pub fn somigliana3_point(
    verts: &[DVec3],
    faces: &[[usize; 3]],
    x: DVec3,
    vert_out: &mut [f64],
    face_out: &mut [f64],
) {
    assert_eq!(vert_out.len(), VERTEX_STRIDE * verts.len(), "vert_out length");
    somigliana3_point_with(&mut Prepared::new(verts, faces), faces, x, vert_out, face_out);
}

/// Point-independent data of a cage for [`somigliana3_point_with`]: every face's geometry
/// and the cage edge of each face edge, so that the edge integrals `E10 = ∫ dl/r` and
/// `E30 = ∫ dl/r³` (one logarithm and one division), which the two faces of an edge share,
/// are computed once per point instead of twice.
#[derive(Debug, Clone)]
pub struct Prepared {
    geoms: Vec<Consts<f64>>,
    geoms2: Vec<Consts<F2>>,
    /// Per face, per edge `e` (from corner `e+1` to `e+2`).
    face_edges: Vec<[FaceEdge; 3]>,
    /// The edge integrals per edge for the current point, written by the edge's first face.
    memo: Vec<[f64; 5]>,
    /// The same for the current two points ([`somigliana3_points2_with`]).
    memo2: Vec<[F2; 5]>,
    /// The two points' vertex and face numbers, interleaved (one [`F2`] per number), so that
    /// the faces add their lanes without taking them apart.
    acc2: Vec<F2>,
    face2: Vec<F2>,
    /// The cage's vertices, and per point and vertex `v − x`, `|v − x|`, in both lane types.
    verts1: Vec<[f64; 3]>,
    verts2: Vec<[F2; 3]>,
    cr1: Vec<CornerR<f64>>,
    cr2: Vec<CornerR<F2>>,
}

impl Prepared {
    /// Prepares the cage (`faces` counter-clockwise seen from outside).
    pub fn new(verts: &[DVec3], faces: &[[usize; 3]]) -> Prepared {
        let mut ids = std::collections::HashMap::new();
        let face_edges: Vec<[FaceEdge; 3]> = faces
            .iter()
            .map(|f| {
                std::array::from_fn(|e| {
                    let (a, b) = (f[(e + 1) % 3], f[(e + 2) % 3]);
                    let n = ids.len() as u32;
                    let &mut (id, dir) = ids.entry((a.min(b), a.max(b))).or_insert((n, a < b));
                    FaceEdge { id, first: id == n, sign: if dir == (a < b) { 1.0 } else { -1.0 } }
                })
            })
            .collect();
        let zero = F2::splat(0.0);
        let geoms: Vec<FaceGeometry> = faces.iter().map(|f| FaceGeometry::new(verts[f[0]], verts[f[1]], verts[f[2]])).collect();
        Prepared {
            geoms: geoms.iter().map(Consts::new).collect(),
            geoms2: geoms.iter().map(Consts::new).collect(),
            face_edges,
            memo: vec![[0.0; 5]; ids.len()],
            memo2: vec![[zero; 5]; ids.len()],
            acc2: vec![zero; VERTEX_STRIDE * verts.len()],
            verts1: verts.iter().map(|v| [v.x, v.y, v.z]).collect(),
            verts2: verts.iter().map(|v| [F2::splat(v.x), F2::splat(v.y), F2::splat(v.z)]).collect(),
            cr1: vec![CornerR { r: [0.0; 3], len: 0.0 }; verts.len()],
            cr2: vec![CornerR { r: [zero; 3], len: zero }; verts.len()],
            face2: vec![zero; FACE_STRIDE * faces.len()],
        }
    }
}

/// The numbers of one point (`T = f64`) or two (`T = F2`) into `vert` and `face`
/// (overwritten; `vert` may be shorter than the cage's vertices only if no face uses the rest).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the two lane types' halves of `Prepared`, borrowed apart
fn accumulate<T: Lane>(
    geoms: &[Consts<T>],
    face_edges: &[[FaceEdge; 3]],
    memo: &mut [[T; 5]],
    verts: &[[T; 3]],
    cr: &mut [CornerR<T>],
    faces: &[[usize; 3]],
    x: [T; 3],
    vert: &mut [T],
    face: &mut [T],
) {
    vert.fill(T::splat(0.0));
    for (c, v) in cr.iter_mut().zip(verts) {
        *c = CornerR::new(*v, x);
    }
    for (k, ((fc, g), fe)) in faces.iter().zip(geoms).zip(face_edges).enumerate() {
        let c = face_contribution_by(g, [&cr[fc[0]], &cr[fc[1]], &cr[fc[2]]], &mut FaceEdges { edges: fe, memo });
        for j in 0..3 {
            let o = &mut vert[VERTEX_STRIDE * fc[j]..VERTEX_STRIDE * fc[j] + VERTEX_STRIDE];
            for (oi, ci) in o.iter_mut().zip(&c.corner[j]) {
                *oi += *ci;
            }
        }
        face[FACE_STRIDE * k..FACE_STRIDE * k + FACE_STRIDE].copy_from_slice(&[c.a, c.g[0], c.g[1], c.g[2]]);
    }
}

/// [`somigliana3_point`] with the cage prepared once ([`Prepared`]) instead of once per
/// point: face geometry computed once, and each edge's integrals once per point.
///
/// # Panics
/// If the output slices have the wrong lengths or `prep` was made for other faces.
pub fn somigliana3_point_with(
    prep: &mut Prepared,
    faces: &[[usize; 3]],
    x: DVec3,
    vert_out: &mut [f64],
    face_out: &mut [f64],
) {
    assert_eq!(prep.geoms.len(), faces.len(), "prepared for another cage");
    assert_eq!(face_out.len(), FACE_STRIDE * faces.len(), "face_out length");
    assert!(vert_out.len().is_multiple_of(VERTEX_STRIDE), "vert_out length");
    accumulate(&prep.geoms, &prep.face_edges, &mut prep.memo, &prep.verts1, &mut prep.cr1, faces, [x.x, x.y, x.z], vert_out, face_out);
}

/// [`somigliana3_point_with`] for two points at once, one per lane of the arithmetic
/// ([`F2`]: a SIMD vector in wasm): the outputs are bit for bit those of two calls of
/// [`somigliana3_point_with`] (the same operations in the same order in each lane).
///
/// # Panics
/// If the output slices have the wrong lengths or `prep` was made for other faces.
pub fn somigliana3_points2_with(
    prep: &mut Prepared,
    faces: &[[usize; 3]],
    x: [DVec3; 2],
    vert_out: [&mut [f64]; 2],
    face_out: [&mut [f64]; 2],
) {
    let [v0, v1] = vert_out;
    let [f0, f1] = face_out;
    for f in [&*f0, &*f1] {
        assert_eq!(f.len(), FACE_STRIDE * faces.len(), "face_out length");
    }
    assert!(v0.len() == prep.acc2.len() && v1.len() == prep.acc2.len(), "vert_out length");
    let (acc, face) = somigliana3_points2_lanes(prep, faces, x);
    for ((a, b), c) in v0.iter_mut().zip(v1.iter_mut()).zip(acc) {
        [*a, *b] = c.lanes();
    }
    for ((a, b), c) in f0.iter_mut().zip(f1.iter_mut()).zip(face) {
        [*a, *b] = c.lanes();
    }
}

/// [`somigliana3_points2_with`] leaving the numbers of the two points interleaved, lane 0
/// the first point's: `(vertex numbers, face numbers)` in the layout of
/// [`somigliana3_point`]'s outputs, valid until the next call.
///
/// # Panics
/// If `prep` was made for other faces.
pub fn somigliana3_points2_lanes<'a>(prep: &'a mut Prepared, faces: &[[usize; 3]], x: [DVec3; 2]) -> (&'a [F2], &'a [F2]) {
    assert_eq!(prep.geoms.len(), faces.len(), "prepared for another cage");
    let xs = [F2::new(x[0].x, x[1].x), F2::new(x[0].y, x[1].y), F2::new(x[0].z, x[1].z)];
    accumulate(&prep.geoms2, &prep.face_edges, &mut prep.memo2, &prep.verts2, &mut prep.cr2, faces, xs, &mut prep.acc2, &mut prep.face2);
    (&prep.acc2, &prep.face2)
}
