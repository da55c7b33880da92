//! Strategies for random cages and for test points inside them.
#![allow(dead_code)]

use crate::common::shapes3::{cube, icosphere};
use glam::{DMat2, DMat3, DQuat, DVec2, DVec3};
use proptest::prelude::*;
use somigliana_core::cage2::Cage2;
use somigliana_core::cage3::Cage3;
use std::f64::consts::PI;

pub use crate::common::shapes3::{face_size, indices as idx};
pub use crate::common::{bounds2, bounds3, flat2, flat3};

/// A random rotation (unit quaternion from a random axis and angle).
pub fn rotation() -> impl Strategy<Value = DQuat> {
    ((-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_filter("axis", |(x, y, z)| x * x + y * y + z * z > 0.01), -PI..PI)
        .prop_map(|((x, y, z), a)| DQuat::from_axis_angle(DVec3::new(x, y, z).normalize(), a))
}

/// A 2D similarity `x ↦ s R(angle) x + t`.
#[derive(Debug, Clone, Copy)]
pub struct Sim2 {
    pub s: f64,
    pub angle: f64,
    pub t: DVec2,
}

impl Sim2 {
    pub fn apply(&self, x: DVec2) -> DVec2 {
        DMat2::from_angle(self.angle) * x * self.s + self.t
    }
}

pub fn sim2(scale: std::ops::Range<f64>, shift: f64) -> impl Strategy<Value = Sim2> {
    (scale, -PI..PI, -shift..shift, -shift..shift).prop_map(|(s, angle, x, y)| Sim2 { s, angle, t: DVec2::new(x, y) })
}

/// A 3D similarity `x ↦ s q x + t`.
#[derive(Debug, Clone, Copy)]
pub struct Sim3 {
    pub s: f64,
    pub q: DQuat,
    pub t: DVec3,
}

impl Sim3 {
    pub fn apply(&self, x: DVec3) -> DVec3 {
        self.q * x * self.s + self.t
    }
}

pub fn sim3(scale: std::ops::Range<f64>, shift: f64) -> impl Strategy<Value = Sim3> {
    (scale, rotation(), -shift..shift, -shift..shift, -shift..shift).prop_map(|(s, q, x, y, z)| Sim3 { s, q, t: DVec3::new(x, y, z) })
}

/// A random convex polygon, counter-clockwise: points on an ellipse at sorted angles with
/// gaps of at least a tenth of the even spacing.
pub fn convex_polygon(max_n: usize) -> impl Strategy<Value = Vec<DVec2>> {
    (3usize..max_n)
        .prop_flat_map(|n| (prop::collection::vec(0.1f64..1.0, n), 0.2f64..1.0))
        .prop_map(|(gaps, aspect)| {
            let total: f64 = gaps.iter().sum();
            let mut angle = 0.0f64;
            gaps.iter()
                .map(|g| {
                    let p = DVec2::new(angle.cos(), aspect * angle.sin());
                    angle += 2.0 * PI * g / total;
                    p
                })
                .collect()
        })
}

/// A random star-shaped polygon around the origin (radii in [0.3, 1.5]), counter-clockwise.
pub fn star_polygon(max_n: usize) -> impl Strategy<Value = Vec<DVec2>> {
    (3usize..max_n).prop_flat_map(|n| prop::collection::vec((0.3f64..1.5, -0.4f64..0.4), n)).prop_map(|rj| {
        let n = rj.len() as f64;
        rj.iter()
            .enumerate()
            .map(|(k, (r, j))| {
                let a = 2.0 * PI * (k as f64 + j) / n;
                DVec2::new(r * a.cos(), r * a.sin())
            })
            .collect()
    })
}

/// A test point of a 2D cage, before it is placed: a random point of the bounding box, or a
/// point at `delta × edge length` inside from a random spot of a random edge.
#[derive(Debug, Clone)]
pub enum Probe2 {
    Random(f64, f64),
    NearEdge { edge: prop::sample::Index, t: f64, delta: f64 },
}

pub fn probe2(deltas: &'static [f64]) -> impl Strategy<Value = Probe2> {
    prop_oneof![
        (0.0f64..1.0, 0.0f64..1.0).prop_map(|(u, v)| Probe2::Random(u, v)),
        (any::<prop::sample::Index>(), prop_oneof![0.0f64..1.0, Just(0.5), 0.0f64..0.02], prop::sample::select(deltas))
            .prop_map(|(edge, t, delta)| Probe2::NearEdge { edge, t, delta }),
    ]
}

/// Places the probes that fall strictly inside the cage: (point, δ or NaN for random points).
pub fn place2(cage: &Cage2, probes: &[Probe2]) -> Vec<(DVec2, f64)> {
    let (lo, hi) = bounds2(&cage.verts);
    probes
        .iter()
        .map(|pr| match pr {
            Probe2::Random(u, v) => (lo + (hi - lo) * DVec2::new(*u, *v), f64::NAN),
            Probe2::NearEdge { edge, t, delta } => {
                let (a, b) = cage.edge(edge.index(cage.len()));
                let (va, vb) = (cage.verts[a], cage.verts[b]);
                let e = vb - va;
                let len = e.length();
                let inward = -DVec2::new(e.y, -e.x) / len;
                (va + e * *t + inward * (delta * len), *delta)
            }
        })
        .filter(|(p, _)| cage.contains(*p))
        .collect()
}

/// A valid closed mesh: convex (octahedron, box, icosphere under a random affine map with
/// positive determinant) or star-shaped (an icosphere with random radii), with its name.
pub fn random_mesh() -> impl Strategy<Value = (String, Vec<DVec3>, Vec<[usize; 3]>, bool)> {
    let affine = (rotation(), rotation(), (0.3f64..3.0, 0.3f64..3.0, 0.3f64..3.0), (-5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0))
        .prop_map(|(q1, q2, (a, b, c), (x, y, z))| (DMat3::from_quat(q1) * DMat3::from_diagonal(DVec3::new(a, b, c)) * DMat3::from_quat(q2), DVec3::new(x, y, z)));
    (0usize..4, affine, prop::collection::vec(0.75f64..1.25, 42)).prop_map(|(which, (m, t), radii)| {
        let (name, v, f, convex) = match which {
            0 => {
                let (v, f) = octahedron();
                ("octahedron", v, f, true)
            }
            1 => {
                let c = cube(DVec3::ZERO, DVec3::ONE);
                ("box", c.verts, c.faces, true)
            }
            2 => {
                let c = icosphere(1);
                ("icosphere", c.verts, c.faces, true)
            }
            _ => {
                let c = icosphere(1);
                let v = c.verts.iter().zip(&radii).map(|(p, r)| *p * *r).collect();
                ("star-shaped icosphere", v, c.faces, false)
            }
        };
        (name.to_string(), v.iter().map(|p| m * *p + t).collect(), f, convex)
    })
}

/// A torus (genus 1) with `nu × nv` quads split into triangles, radii `big` and `small`.
pub fn torus(nu: usize, nv: usize, big: f64, small: f64) -> (Vec<DVec3>, Vec<[usize; 3]>) {
    let mut v = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            let (a, b) = (2.0 * PI * i as f64 / nu as f64, 2.0 * PI * j as f64 / nv as f64);
            v.push(DVec3::new((big + small * b.cos()) * a.cos(), (big + small * b.cos()) * a.sin(), small * b.sin()));
        }
    }
    let id = |i: usize, j: usize| (i % nu) * nv + (j % nv);
    let mut f = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            let q = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
            f.push([q[0], q[1], q[2]]);
            f.push([q[0], q[2], q[3]]);
        }
    }
    (v, f)
}

pub fn octahedron() -> (Vec<DVec3>, Vec<[usize; 3]>) {
    let v = vec![DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z];
    let mut f = Vec::new();
    for (a, b) in [(0, 2), (2, 1), (1, 3), (3, 0)] {
        f.push([a, b, 4]);
        f.push([b, a, 5]);
    }
    (v, f)
}

/// A test point of a 3D cage, before it is placed: a random point of the bounding box, or a
/// point at `delta × face size` inside from a random point of a random face, from a random
/// point of a random edge (along the bisector of its two faces' normals), or from a random
/// vertex (along the angle-weighted pseudo-normal).
#[derive(Debug, Clone)]
pub enum Probe3 {
    Random(f64, f64, f64),
    NearFace { face: prop::sample::Index, s: f64, t: f64, delta: f64 },
    NearEdge { face: prop::sample::Index, edge: usize, t: f64, delta: f64 },
    NearVertex { vertex: prop::sample::Index, delta: f64 },
}

/// Random and near-face probes.
pub fn probe3(deltas: &'static [f64]) -> BoxedStrategy<Probe3> {
    use prop::sample::{select, Index};
    prop_oneof![
        (0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0).prop_map(|(u, v, w)| Probe3::Random(u, v, w)),
        (any::<Index>(), 0.0f64..1.0, 0.0f64..1.0, select(deltas)).prop_map(|(face, s, t, delta)| Probe3::NearFace { face, s, t, delta }),
    ]
    .boxed()
}

/// Random and near-face probes at `face` distances, near-edge and near-vertex ones at `corner`.
pub fn probe3_all(face: &'static [f64], corner: &'static [f64]) -> BoxedStrategy<Probe3> {
    use prop::sample::{select, Index};
    prop_oneof![
        2 => probe3(face),
        1 => (any::<Index>(), 0usize..3, 0.05f64..0.95, select(corner)).prop_map(|(face, edge, t, delta)| Probe3::NearEdge { face, edge, t, delta }),
        1 => (any::<Index>(), select(corner)).prop_map(|(vertex, delta)| Probe3::NearVertex { vertex, delta }),
    ]
    .boxed()
}

/// Places the probes that fall strictly inside the cage: (point, δ or NaN for random points).
pub fn place3(cage: &Cage3, probes: &[Probe3]) -> Vec<(DVec3, f64)> {
    let (lo, hi) = bounds3(&cage.verts);
    let normals = cage.normals_of(&cage.verts);
    probes
        .iter()
        .map(|pr| match pr {
            Probe3::Random(u, v, w) => (lo + (hi - lo) * DVec3::new(*u, *v, *w), f64::NAN),
            Probe3::NearFace { face, s, t, delta } => {
                let k = face.index(cage.face_count());
                let [a, b, c] = cage.faces[k].map(|i| cage.verts[i]);
                let s = s.sqrt();
                let y = a * (1.0 - s) + b * (s * (1.0 - t)) + c * (s * t);
                (y - normals[k] * (delta * face_size(cage, k)), *delta)
            }
            Probe3::NearEdge { face, edge, t, delta } => {
                let k = face.index(cage.face_count());
                let (i, j) = (cage.faces[k][*edge], cage.faces[k][(*edge + 1) % 3]);
                let g = cage.faces.iter().enumerate().position(|(g, f)| g != k && f.contains(&i) && f.contains(&j)).unwrap_or(k);
                let y = cage.verts[i] * (1.0 - t) + cage.verts[j] * *t;
                let dir = -(normals[k] + normals[g]).normalize_or(normals[k]);
                (y + dir * (delta * face_size(cage, k).max(face_size(cage, g))), *delta)
            }
            Probe3::NearVertex { vertex, delta } => {
                let vi = vertex.index(cage.len());
                let (mut pn, mut size) = (DVec3::ZERO, 0.0f64);
                for (k, f) in cage.faces.iter().enumerate() {
                    if let Some(p) = f.iter().position(|&q| q == vi) {
                        let a = cage.verts[f[(p + 1) % 3]] - cage.verts[vi];
                        let b = cage.verts[f[(p + 2) % 3]] - cage.verts[vi];
                        pn += normals[k] * a.angle_between(b);
                        size = size.max(face_size(cage, k));
                    }
                }
                (cage.verts[vi] - pn.normalize() * (delta * size), *delta)
            }
        })
        .filter(|(p, _)| cage.contains(*p))
        .collect()
}

/// A 2D cage: a fixed test polygon or a random convex or star-shaped one, in either
/// orientation.
pub fn cage2() -> impl Strategy<Value = (String, Cage2)> {
    let fixed = (0usize..4).prop_map(|i| {
        let (name, v) = crate::common::polygons().swap_remove(i);
        (name.to_string(), v)
    });
    let shape = prop_oneof![fixed, convex_polygon(12).prop_map(|v| ("random convex".to_string(), v)), star_polygon(12).prop_map(|v| ("random star-shaped".to_string(), v))];
    (shape, any::<bool>()).prop_map(|((name, mut v), reverse)| {
        if reverse {
            v.reverse();
        }
        let c = Cage2::new(&flat2(&v)).unwrap_or_else(|e| panic!("{name}: {e}"));
        (name, c)
    })
}

pub fn jitter(n: usize, r: f64) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-r..r, n)
}

pub fn samples3(n: usize) -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    prop::collection::vec((0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0), n)
}

pub fn similarity2() -> impl Strategy<Value = Sim2> {
    let angle = prop_oneof![4 => -3.1f64..3.1, 1 => Just(PI)];
    (0.3f64..3.0, angle, -5.0f64..5.0, -5.0f64..5.0).prop_map(|(s, angle, x, y)| Sim2 { s, angle, t: DVec2::new(x, y) })
}

/// A similarity with scale in [0.3, 3], a random rotation (sometimes exactly a half turn),
/// and a shift in [−5, 5]³.
pub fn similarity3() -> impl Strategy<Value = Sim3> {
    let q = prop_oneof![4 => rotation(), 1 => rotation().prop_map(|q| DQuat::from_axis_angle(q.xyz().normalize_or(DVec3::Z), PI))];
    (0.3f64..3.0, q, -5.0f64..5.0, -5.0f64..5.0, -5.0f64..5.0).prop_map(|(s, q, x, y, z)| Sim3 { s, q, t: DVec3::new(x, y, z) })
}

pub fn points2(cage: &Cage2, probes: &[Probe2]) -> Vec<f64> {
    place2(cage, probes).iter().flat_map(|(p, _)| [p.x, p.y]).collect()
}
