//! 3D mean value coordinates for closed triangle meshes.
//!
//! The unnormalized weight of vertex `i` is the integral over the unit sphere around `x` of
//! the hat function `Γ_i` transported radially from the cage, divided by the distance:
//! `w_i(x) = ∫_{S²} Γ_i(y(u)) / |y(u) − x| du`, summed with signs over the faces (a face
//! seen from behind counts positively, from the front negatively). The coordinates are
//! `λ_i = w_i / Σ_j w_j`; they reproduce linear functions, `Σ λ_i v_i = x`, for every `x`
//! off the cage (inside or outside, convex or not), are positive inside a convex cage, and
//! reduce to linear interpolation on the cage (barycentric on a face, linear on an edge,
//! `δ_ij` at a vertex).
//!
//! # Per face (Ju, Schaefer, Warren 2005, in vector form)
//! With `u_j = (v_j − x)/d_j`, `θ_j` the arc opposite corner `j`, `q_j = u_{j+1} × u_{j+2}`
//! (`|q_j| = sin θ_j`) and `det = u_0·q_0`, the mean vector of the spherical triangle is
//! `m = ½ Σ_j θ_j q_j/|q_j|` and `w_j += (m·q_j)/(det d_j)`. This is the paper's
//! `(θ_j − c_{j+1}θ_{j−1} − c_{j−1}θ_{j+1}) / (d_j sin θ_{j+1} s_{j−1})` up to the common
//! factor 2, with the cosines and sines of the spherical angles taken from cross products
//! instead of half-angle identities. Robust cases of the paper's pseudo-code:
//!
//! - `x` at a vertex (`d_j ≤ 1e-12 · max_i d_i`): `λ = δ_j`;
//! - `x` on a face or an edge (`|det| ≤ 1e-13` and the foot of `x` in the closed triangle):
//!   barycentric interpolation on that face with the paper's weights `sin θ_j d_{j+1} d_{j+2}`;
//! - `x` in the plane of a face but outside it (`|det| ≤ 1e-13`, foot outside): the face
//!   contributes nothing (its exact contribution vanishes linearly with `det`).
//!
//! The paper detects the on-face case by `π − ½ Σ θ_j < ε`; that quantity is only
//! quadratic in the distance to the face, so in f64 it would snap every point within about
//! `1e-6` of the face size onto the face (an error of that size). `det` is linear in the
//! distance, which lets the snap radius shrink to `~1e-13` of the face size.
//!
//! Accuracy measured by the tests (linear reproduction, relative to the cage diameter): about
//! `1e-15` at random interior and exterior points, at `1e-2 … 1e-6` of the face size from
//! a face, and in or near (down to `1e-14`) the planes of faces outside them.
//!
//! # References
//! T. Ju, S. Schaefer, J. Warren, *Mean value coordinates for closed triangular meshes*,
//! ACM Transactions on Graphics 24(3) (SIGGRAPH 2005).

use glam::DVec3;

/// `|det[u_0, u_1, u_2]|` below which `x` is taken to lie in the plane of a face.
const IN_PLANE: f64 = 1e-13;

/// Mean value coordinates of `x` for the cage `(verts, faces)`, normalized to sum to 1.
///
/// Layout: `out[i]` is the coordinate of vertex `i` (`out.len() == verts.len()`),
/// overwritten. Faces must be consistently oriented (counter-clockwise seen from outside, as
/// stored by [`crate::cage3::Cage3`]). Defined for every finite `x`: inside, outside and on
/// the cage (where it reduces to linear interpolation).
///
/// # Panics
/// If `out` has the wrong length.
///
/// ```
/// use glam::DVec3;
/// use somigliana_core::cage3::Cage3;
/// use somigliana_core::coords::mvc3::mvc3_point;
/// let pos = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
/// let tet = Cage3::new(&pos, &[0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]).unwrap();
/// let mut w = vec![0.0; 4];
/// // Inside a tetrahedron the coordinates are the barycentric ones.
/// mvc3_point(&tet.verts, &tet.faces, DVec3::new(0.1, 0.2, 0.3), &mut w);
/// for (a, b) in w.iter().zip([0.4, 0.1, 0.2, 0.3]) { assert!((a - b).abs() < 1e-14); }
/// // On an edge: linear interpolation between its ends.
/// mvc3_point(&tet.verts, &tet.faces, DVec3::new(0.25, 0.0, 0.0), &mut w);
/// for (a, b) in w.iter().zip([0.75, 0.25, 0.0, 0.0]) { assert!((a - b).abs() < 1e-14); }
/// ```
pub fn mvc3_point(verts: &[DVec3], faces: &[[usize; 3]], x: DVec3, out: &mut [f64]) {
    assert_eq!(out.len(), verts.len(), "mvc3_point: out must have one entry per vertex");
    out.fill(0.0);
    let (mut dmin, mut dmax, mut imin) = (f64::INFINITY, 0.0f64, 0usize);
    for (i, v) in verts.iter().enumerate() {
        let d = (*v - x).length();
        if d < dmin {
            dmin = d;
            imin = i;
        }
        dmax = dmax.max(d);
    }
    if dmin <= 1e-12 * dmax {
        out[imin] = 1.0;
        return;
    }

    for f in faces {
        let p = [verts[f[0]], verts[f[1]], verts[f[2]]];
        let r = [p[0] - x, p[1] - x, p[2] - x];
        let d = [r[0].length(), r[1].length(), r[2].length()];
        let u = [r[0] * d[0].recip(), r[1] * d[1].recip(), r[2] * d[2].recip()];
        let q = [u[1].cross(u[2]), u[2].cross(u[0]), u[0].cross(u[1])];
        let s = [q[0].length(), q[1].length(), q[2].length()];
        // det[u0, u1, u2] from the face normal and the nearest corner (least round-off).
        let nn = (p[1] - p[0]).cross(p[2] - p[0]);
        let near = if d[0] <= d[1] && d[0] <= d[2] { 0 } else if d[1] <= d[2] { 1 } else { 2 };
        let det = nn.dot(r[near]) / (d[0] * d[1] * d[2]);
        if det.abs() <= IN_PLANE {
            // x lies in the plane of the face: on it (or on one of its edges) the coordinates
            // are the barycentric ones; outside it the face contributes nothing.
            let a2 = nn.length_squared();
            let on = (0..3).all(|j| {
                let (a, b) = ((j + 1) % 3, (j + 2) % 3);
                (p[b] - p[a]).cross(nn).dot(r[a]) >= -1e-12 * a2
            });
            if on {
                out.fill(0.0);
                let w = [s[0] * d[1] * d[2], s[1] * d[2] * d[0], s[2] * d[0] * d[1]];
                let sum = w[0] + w[1] + w[2];
                for j in 0..3 {
                    out[f[j]] += w[j] / sum;
                }
                return;
            }
            continue;
        }
        // Mean vector of the spherical triangle: ½ Σ θ_j q_j / |q_j|, θ_j = atan2(|q_j|, cos θ_j).
        let mut m = DVec3::ZERO;
        for j in 0..3 {
            if s[j] > 0.0 {
                let theta = s[j].atan2(u[(j + 1) % 3].dot(u[(j + 2) % 3]));
                m += q[j] * (0.5 * theta / s[j]);
            }
        }
        let inv_det = det.recip();
        for j in 0..3 {
            out[f[j]] += m.dot(q[j]) * inv_det / d[j];
        }
    }
    let sum: f64 = out.iter().sum();
    let inv = 1.0 / sum;
    for w in out.iter_mut() {
        *w *= inv;
    }
}
