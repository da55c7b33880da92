//! Validated 3D cages: closed, edge-manifold, consistently oriented triangle meshes.
//!
//! Conventions (docs/math.md#conventions):
//!
//! - Input layout: positions are flat `[x0, y0, z0, x1, y1, z1, …]` (3 numbers per vertex),
//!   faces are flat vertex-index triples `[a0, b0, c0, a1, b1, c1, …]`, both 0-based.
//! - Faces are stored counter-clockwise seen from outside: the outward unit normal of face
//!   `(a, b, c)` is `normalize((b − a) × (c − a))`, and the enclosed signed volume
//!   `⅙ Σ a · (b × c)` is positive. A consistently oriented input whose volume is negative
//!   (an inside-out cage) is accepted and every face `(a, b, c)` is stored as `(a, c, b)`;
//!   [`Cage3::reoriented`] tells the caller so. Vertex indices are never renumbered.
//! - Several closed components are accepted if each is consistently oriented; the sign of
//!   the total volume decides whether all faces are flipped (a hollow shell therefore needs
//!   its inner component inside-out, as usual). Nesting and intersections are not checked.
//! - `diameter` is the length of the bounding-box diagonal; every tolerance is relative to it.
//!
//! # References
//! - A. van Oosterom, J. Strackee, *The solid angle of a plane triangle*, IEEE Trans. Biomed.
//!   Eng. BME-30(2), 1983 (the signed solid angle behind [`Cage3::winding_number`]).
//! - J. Chen, F. de Goes, M. Desbrun, *Somigliana Coordinates: an elasticity-derived approach
//!   for cage deformation*, SIGGRAPH 2023 Conference Proceedings (the cage conventions).

use crate::error::CageError;
use glam::DVec3;
use std::collections::{HashMap, VecDeque};
use std::f64::consts::PI;

/// A validated closed triangle cage, faces counter-clockwise seen from outside.
#[derive(Debug, Clone)]
pub struct Cage3 {
    /// Vertex positions in input order.
    pub verts: Vec<DVec3>,
    /// Faces as vertex-index triples, oriented so that `(b − a) × (c − a)` points outward.
    pub faces: Vec<[usize; 3]>,
    /// `true` when the input was inside-out and every face `(a, b, c)` became `(a, c, b)`.
    pub reoriented: bool,
    /// Length of the bounding-box diagonal.
    pub diameter: f64,
}

/// Signed solid angle of the triangle with corners `x + r0`, `x + r1`, `x + r2` seen from `x`
/// (Van Oosterom–Strackee), in `(−2π, 2π]`: positive when `x` lies behind the triangle,
/// i.e. on the side opposite to `(r1 − r0) × (r2 − r0)`.
///
/// ```
/// use glam::DVec3;
/// use somigliana_core::cage3::solid_angle;
/// // One octant: the triangle on the unit axes seen from the origin is 4π/8.
/// let w = solid_angle(DVec3::X, DVec3::Y, DVec3::Z);
/// assert!((w - std::f64::consts::PI / 2.0).abs() < 1e-15);
/// ```
#[inline]
pub fn solid_angle(r0: DVec3, r1: DVec3, r2: DVec3) -> f64 {
    let (l0, l1, l2) = (r0.length(), r1.length(), r2.length());
    let det = r0.dot(r1.cross(r2));
    let den = l0 * l1 * l2 + r0.dot(r1) * l2 + r1.dot(r2) * l0 + r2.dot(r0) * l1;
    2.0 * det.atan2(den)
}

/// Exact Euclidean distance from `x` to the closed triangle `abc`.
pub fn point_triangle_distance(x: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let n = (b - a).cross(c - a);
    let inside = n.dot((b - a).cross(x - a)) >= 0.0
        && n.dot((c - b).cross(x - b)) >= 0.0
        && n.dot((a - c).cross(x - c)) >= 0.0;
    let nl = n.length();
    if inside && nl > 0.0 {
        return (n.dot(x - a) / nl).abs();
    }
    point_segment_distance(x, a, b).min(point_segment_distance(x, b, c)).min(point_segment_distance(x, c, a))
}

/// Euclidean distance from `x` to the closed segment `ab`.
pub fn point_segment_distance(x: DVec3, a: DVec3, b: DVec3) -> f64 {
    let e = b - a;
    let l2 = e.length_squared();
    let t = if l2 > 0.0 { ((x - a).dot(e) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (a + e * t - x).length()
}

/// Reads a flat `[x0, y0, z0, x1, …]` array into points, checking length and finiteness.
pub fn read_points3(positions: &[f64]) -> Result<Vec<DVec3>, CageError> {
    if !positions.len().is_multiple_of(3) {
        return Err(CageError::BadLength { what: "3D cage positions", len: positions.len(), multiple: 3 });
    }
    let v: Vec<DVec3> = positions.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
    if let Some(i) = v.iter().position(|p| !p.is_finite()) {
        return Err(CageError::NonFinite { vertex: i });
    }
    Ok(v)
}

fn bounding_box(v: &[DVec3]) -> (DVec3, DVec3) {
    let (mut lo, mut hi) = (v[0], v[0]);
    for p in v {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    (lo, hi)
}

/// Signed volume `⅙ Σ (a−o)·((b−o)×(c−o))` of the faces, with `o` the bounding-box centre
/// (the result does not depend on `o` for a closed surface; centring limits round-off).
fn signed_volume(v: &[DVec3], faces: &[[usize; 3]]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let (lo, hi) = bounding_box(v);
    let o = 0.5 * (lo + hi);
    faces.iter().map(|f| (v[f[0]] - o).dot((v[f[1]] - o).cross(v[f[2]] - o))).sum::<f64>() / 6.0
}

/// First pair `(a, b)`, `a < b`, of vertices within `tol` of each other, by a hash grid of
/// cell size `tol` (expected `O(V)`; only the 27 neighbouring cells are compared).
fn find_duplicate(v: &[DVec3], lo: DVec3, tol: f64) -> Option<(usize, usize)> {
    let key = |p: DVec3| {
        let q = (p - lo) / tol;
        [q.x.floor() as i64, q.y.floor() as i64, q.z.floor() as i64]
    };
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::with_capacity(v.len());
    for (i, p) in v.iter().enumerate() {
        let k = key(*p);
        let mut best: Option<usize> = None;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) {
                        for &j in list {
                            if (v[j] - *p).length() <= tol && best.is_none_or(|b| j < b) {
                                best = Some(j);
                            }
                        }
                    }
                }
            }
        }
        if let Some(j) = best {
            return Some((j, i));
        }
        grid.entry(k).or_default().push(i);
    }
    None
}

impl Cage3 {
    /// Validates a triangle cage given as flat positions `[x0, y0, z0, …]` and flat face
    /// index triples `[a0, b0, c0, …]`.
    ///
    /// Checks, in this order (the first failure is returned; messages name the elements):
    /// array lengths ([`CageError::BadLength`]); at least 4 vertices and 4 faces; finite
    /// coordinates; indices in range; degenerate faces (a repeated index, or area
    /// `≤ 1e-14 · diameter²`); duplicate vertices (within `1e-12 · diameter`); unused
    /// vertices; non-manifold edges (more than two faces); open edges (up to 8 listed, with
    /// the count); inconsistent orientation (faces are visited breadth-first over each
    /// connected component and the first neighbouring pair that traverses its shared edge in
    /// the same direction is reported); zero enclosed volume (`|V| ≤ 1e-12 · diameter³`).
    /// A consistently oriented but inside-out cage is flipped and marked `reoriented`.
    ///
    /// ```
    /// use somigliana_core::cage3::Cage3;
    /// let pos = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    /// // Outward-facing tetrahedron.
    /// let tet = Cage3::new(&pos, &[0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]).unwrap();
    /// assert!(!tet.reoriented);
    /// assert!((tet.volume_of(&tet.verts) - 1.0 / 6.0).abs() < 1e-15);
    /// // The same tetrahedron inside-out is accepted and flipped.
    /// let inv = Cage3::new(&pos, &[0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2]).unwrap();
    /// assert!(inv.reoriented);
    /// assert_eq!(inv.faces[0], [0, 2, 1]);
    /// assert!(inv.contains(glam::DVec3::splat(0.1)));
    /// // One face reversed: rejected, naming faces.
    /// let err = Cage3::new(&pos, &[0, 1, 2, 0, 1, 3, 0, 3, 2, 1, 2, 3]).unwrap_err();
    /// assert_eq!(err.code(), "inconsistent-orientation");
    /// assert!(err.to_string().contains("faces 0 and"));
    /// ```
    pub fn new(positions: &[f64], faces: &[u32]) -> Result<Cage3, CageError> {
        if !positions.len().is_multiple_of(3) {
            return Err(CageError::BadLength { what: "3D cage positions", len: positions.len(), multiple: 3 });
        }
        if !faces.len().is_multiple_of(3) {
            return Err(CageError::BadLength { what: "3D cage faces", len: faces.len(), multiple: 3 });
        }
        let nv = positions.len() / 3;
        let nf = faces.len() / 3;
        if nv < 4 {
            return Err(CageError::TooFewVertices { count: nv, min: 4 });
        }
        if nf < 4 {
            return Err(CageError::TooFewFaces { count: nf });
        }
        let verts = read_points3(positions)?;
        let (lo, hi) = bounding_box(&verts);
        let diameter = (hi - lo).length();

        let mut tris: Vec<[usize; 3]> = Vec::with_capacity(nf);
        for (k, f) in faces.chunks_exact(3).enumerate() {
            for &i in f {
                if i as usize >= nv {
                    return Err(CageError::IndexOutOfRange { face: k, index: i as u64, vertex_count: nv });
                }
            }
            tris.push([f[0] as usize, f[1] as usize, f[2] as usize]);
        }
        let min_area = 1e-14 * diameter * diameter;
        for (k, &[a, b, c]) in tris.iter().enumerate() {
            let area = 0.5 * (verts[b] - verts[a]).cross(verts[c] - verts[a]).length();
            if a == b || b == c || c == a || area.is_nan() || area <= min_area {
                return Err(CageError::DegenerateFace { face: k });
            }
        }
        // Non-degenerate faces exist, so the diameter is positive here.
        if let Some((a, b)) = find_duplicate(&verts, lo, 1e-12 * diameter) {
            return Err(CageError::DuplicateVertex { a, b });
        }
        let mut used = vec![false; nv];
        for f in &tris {
            for &i in f {
                used[i] = true;
            }
        }
        if let Some(v) = used.iter().position(|u| !u) {
            return Err(CageError::UnusedVertex { vertex: v });
        }

        // Half-edges (min, max, face, slot); slot s is the edge f[s] -> f[(s+1)%3].
        let mut half: Vec<(usize, usize, usize, usize)> = Vec::with_capacity(3 * nf);
        for (k, f) in tris.iter().enumerate() {
            for s in 0..3 {
                let (a, b) = (f[s], f[(s + 1) % 3]);
                half.push((a.min(b), a.max(b), k, s));
            }
        }
        half.sort_unstable();
        // adj[face][slot] = (neighbour face, same direction?)
        let mut adj = vec![[(usize::MAX, false); 3]; nf];
        let mut open: Vec<(usize, usize)> = Vec::new();
        let mut open_count = 0usize;
        let mut i = 0;
        while i < half.len() {
            let mut j = i + 1;
            while j < half.len() && half[j].0 == half[i].0 && half[j].1 == half[i].1 {
                j += 1;
            }
            match j - i {
                1 => {
                    let (_, _, k, s) = half[i];
                    open_count += 1;
                    if open.len() < 8 {
                        open.push((tris[k][s], tris[k][(s + 1) % 3]));
                    }
                }
                2 => {
                    let (_, _, f, sf) = half[i];
                    let (_, _, g, sg) = half[i + 1];
                    let same = tris[f][sf] == tris[g][sg];
                    adj[f][sf] = (g, same);
                    adj[g][sg] = (f, same);
                }
                m => return Err(CageError::NonManifoldEdge { a: half[i].0, b: half[i].1, faces: m }),
            }
            i = j;
        }
        if open_count > 0 {
            return Err(CageError::OpenEdges { edges: open, count: open_count });
        }

        // Breadth-first over each component: the orientation of a face is propagated to its
        // neighbours; the first shared edge traversed twice in the same direction is reported.
        let mut seen = vec![false; nf];
        let mut queue = VecDeque::new();
        for seed in 0..nf {
            if seen[seed] {
                continue;
            }
            seen[seed] = true;
            queue.push_back(seed);
            while let Some(f) = queue.pop_front() {
                for &(g, same) in &adj[f] {
                    if same {
                        return Err(CageError::InconsistentOrientation { face_a: f.min(g), face_b: f.max(g) });
                    }
                    if !seen[g] {
                        seen[g] = true;
                        queue.push_back(g);
                    }
                }
            }
        }

        let vol = signed_volume(&verts, &tris);
        if vol.is_nan() || vol.abs() <= 1e-12 * diameter.powi(3) {
            return Err(CageError::ZeroVolume);
        }
        // Faces that cross, touch or fold onto each other (several disjoint closed parts are fine).
        let (pairs, count) = crate::intersect3::face_intersections(&verts, &tris, 1e-9 * diameter, 8);
        if count > 0 {
            return Err(CageError::FacesIntersect { pairs, count });
        }
        let reoriented = vol < 0.0;
        if reoriented {
            for f in &mut tris {
                f.swap(1, 2);
            }
        }
        Ok(Cage3 { verts, faces: tris, reoriented, diameter })
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.verts.len()
    }

    /// Always `false` for a validated cage.
    pub fn is_empty(&self) -> bool {
        self.verts.is_empty()
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.faces.len()
    }

    /// Unit outward normals `normalize((b − a) × (c − a))` of the cage with positions `v`
    /// and this connectivity (`v.len()` must equal [`Cage3::len`]).
    pub fn normals_of(&self, v: &[DVec3]) -> Vec<DVec3> {
        // A deformed face may collapse (a vertex dragged onto another): its normal is then
        // zero, so it contributes nothing instead of NaN.
        self.faces.iter().map(|&[a, b, c]| (v[b] - v[a]).cross(v[c] - v[a]).normalize_or_zero()).collect()
    }

    /// Face areas of the cage with positions `v` and this connectivity.
    pub fn areas_of(&self, v: &[DVec3]) -> Vec<f64> {
        self.faces.iter().map(|&[a, b, c]| 0.5 * (v[b] - v[a]).cross(v[c] - v[a]).length()).collect()
    }

    /// Signed enclosed volume of the cage with positions `v` and this connectivity
    /// (positive for the rest cage).
    pub fn volume_of(&self, v: &[DVec3]) -> f64 {
        signed_volume(v, &self.faces)
    }

    /// The faces around each vertex, in increasing face order.
    pub fn vertex_faces(&self) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::new(); self.len()];
        for (k, f) in self.faces.iter().enumerate() {
            for &i in f {
                out[i].push(k);
            }
        }
        out
    }

    /// Generalized winding number `Σ_k Ω_k(x) / 4π` (sum of the signed solid angles of the
    /// faces, Van Oosterom–Strackee): 1 inside, 0 outside a closed cage.
    pub fn winding_number(&self, x: DVec3) -> f64 {
        let w: f64 = self
            .faces
            .iter()
            .map(|&[a, b, c]| solid_angle(self.verts[a] - x, self.verts[b] - x, self.verts[c] - x))
            .sum();
        w / (4.0 * PI)
    }

    /// Exact distance from `x` to the cage surface.
    pub fn boundary_distance(&self, x: DVec3) -> f64 {
        self.faces
            .iter()
            .map(|&[a, b, c]| point_triangle_distance(x, self.verts[a], self.verts[b], self.verts[c]))
            .fold(f64::INFINITY, f64::min)
    }

    /// [`Cage3::contains`] for many points: the face normals computed once, and each point's
    /// vertex distances once instead of once per face (the same numbers in the same order, so
    /// the same answers).
    pub fn inside_test(&self) -> InsideTest<'_> {
        let normals = self.faces.iter().map(|&[a, b, c]| {
            let n = (self.verts[b] - self.verts[a]).cross(self.verts[c] - self.verts[a]);
            (n, n.length())
        });
        InsideTest { cage: self, normals: normals.collect(), r: vec![DVec3::ZERO; self.len()], l: vec![0.0; self.len()] }
    }

    /// Is `x` strictly inside: finite, winding number above ½, and farther than
    /// `1e-12 × diameter` from the surface?
    pub fn contains(&self, x: DVec3) -> bool {
        x.is_finite() && self.winding_number(x) > 0.5 && self.farther_than(x, 1e-12 * self.diameter)
    }

    /// Is every face farther than `eps` from `x`? Same answer as `boundary_distance(x) > eps`,
    /// but the exact triangle distance is computed only for faces whose plane passes within
    /// `eps` of `x` (a triangle is never closer than its plane), which is rare.
    pub fn farther_than(&self, x: DVec3, eps: f64) -> bool {
        self.faces.iter().all(|&[a, b, c]| {
            let (pa, pb, pc) = (self.verts[a], self.verts[b], self.verts[c]);
            let n = (pb - pa).cross(pc - pa);
            n.dot(x - pa).abs() > eps * n.length() || point_triangle_distance(x, pa, pb, pc) > eps
        })
    }

    /// Reads a deformed pose of this cage from flat `[x0, y0, z0, …]`, checking the length,
    /// finiteness and the vertex count.
    pub fn read_pose(&self, positions: &[f64]) -> Result<Vec<DVec3>, CageError> {
        let v = read_points3(positions)?;
        if v.len() != self.len() {
            return Err(CageError::VertexCountMismatch { expected: self.len(), got: v.len() });
        }
        Ok(v)
    }
}

/// [`Cage3::contains`] prepared for many points ([`Cage3::inside_test`]).
pub struct InsideTest<'a> {
    cage: &'a Cage3,
    /// Per face: `(b − a) × (c − a)` and its length.
    normals: Vec<(DVec3, f64)>,
    /// Scratch: the current point's vectors to the vertices and their lengths.
    r: Vec<DVec3>,
    l: Vec<f64>,
}

impl InsideTest<'_> {
    /// Same as [`Cage3::contains`]`(x)`.
    pub fn contains(&mut self, x: DVec3) -> bool {
        if !x.is_finite() {
            return false;
        }
        let c = self.cage;
        for (i, v) in c.verts.iter().enumerate() {
            self.r[i] = *v - x;
            self.l[i] = self.r[i].length();
        }
        let (r, l) = (&self.r, &self.l);
        // solid_angle of each face, from the shared vertex vectors.
        let w: f64 = c
            .faces
            .iter()
            .map(|&[a, b, cc]| {
                let (r0, r1, r2) = (r[a], r[b], r[cc]);
                let det = r0.dot(r1.cross(r2));
                let den = l[a] * l[b] * l[cc] + r0.dot(r1) * l[cc] + r1.dot(r2) * l[a] + r2.dot(r0) * l[b];
                2.0 * det.atan2(den)
            })
            .sum();
        if w / (4.0 * PI) <= 0.5 {
            return false;
        }
        let eps = 1e-12 * c.diameter;
        c.faces.iter().zip(&self.normals).all(|(&[a, b, cc], &(n, nl))| {
            let (pa, pb, pc) = (c.verts[a], c.verts[b], c.verts[cc]);
            n.dot(x - pa).abs() > eps * nl || point_triangle_distance(x, pa, pb, pc) > eps
        })
    }
}
