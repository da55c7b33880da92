//! Tests of the closed-form 3D Somigliana coordinates (`coords::somigliana3`) against the
//! adaptive quadrature oracle (`kernels::quad3`), the pointwise Kelvin kernels
//! (`kernels::kelvin`) and the exact properties of docs/math.md#coordinates (partition of unity,
//! reproduction of the identity map, similarity covariance).
//!
//! Distances of test points are given as multiples δ of the *local face size*, the
//! longest edge of the face (or of the faces) the point is placed next to.

#![allow(clippy::needless_range_loop)]

use glam::{DMat3, DVec3};
use somigliana_core::coords::somigliana3::{
    face_kn, recombine, somigliana3_point, FACE_STRIDE, VERTEX_STRIDE,
};
use somigliana_core::kernels::kelvin::{displacement3, rest_traction, traction3};
use somigliana_core::kernels::quad3::{
    integrate_triangle, somigliana3_point_quad, QuadOptions, TriangleRule,
};
use std::collections::HashMap;
use std::f64::consts::PI;

mod common;
use common::shapes3;
use common::Rng;
use somigliana_core::cage3::Cage3;

// ---------------------------------------------------------------------------------------
// Cages.

struct Cage {
    name: &'static str,
    v: Vec<DVec3>,
    f: Vec<[usize; 3]>,
}

impl Cage {
    fn tri(&self, k: usize) -> [DVec3; 3] {
        let f = self.f[k];
        [self.v[f[0]], self.v[f[1]], self.v[f[2]]]
    }
    fn normal(&self, k: usize) -> DVec3 {
        let [a, b, c] = self.tri(k);
        (b - a).cross(c - a).normalize()
    }
    fn face_size(&self, k: usize) -> f64 {
        let [a, b, c] = self.tri(k);
        (b - a).length().max((c - b).length()).max((a - c).length())
    }
    fn diameter(&self) -> f64 {
        let mut d: f64 = 0.0;
        for a in &self.v {
            for b in &self.v {
                d = d.max((*a - *b).length());
            }
        }
        d
    }
    /// Winding number by an independent solid-angle sum (Van Oosterom–Strackee).
    fn winding(&self, x: DVec3) -> f64 {
        let mut s = 0.0;
        for k in 0..self.f.len() {
            let [a, b, c] = self.tri(k);
            let (ra, rb, rc) = (a - x, b - x, c - x);
            let (la, lb, lc) = (ra.length(), rb.length(), rc.length());
            let num = ra.dot(rb.cross(rc));
            let den = la * lb * lc + ra.dot(rb) * lc + rb.dot(rc) * la + rc.dot(ra) * lb;
            s += 2.0 * num.atan2(den);
        }
        s / (4.0 * PI)
    }
    /// Distance from x to the cage (brute force over faces).
    fn distance(&self, x: DVec3) -> f64 {
        (0..self.f.len()).map(|k| point_triangle_distance(x, self.tri(k))).fold(f64::MAX, f64::min)
    }
    /// Edges with their two faces.
    fn edges(&self) -> Vec<(usize, usize, usize, usize)> {
        let mut map: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
        for (k, f) in self.f.iter().enumerate() {
            for e in 0..3 {
                let (a, b) = (f[e], f[(e + 1) % 3]);
                map.entry((a.min(b), a.max(b))).or_default().push(k);
            }
        }
        let mut out: Vec<_> = map
            .into_iter()
            .map(|((a, b), fs)| {
                assert_eq!(fs.len(), 2, "{}: edge ({a}, {b}) is not manifold", self.name);
                (a, b, fs[0], fs[1])
            })
            .collect();
        out.sort();
        out
    }
}

fn point_triangle_distance(x: DVec3, t: [DVec3; 3]) -> f64 {
    let [a, b, c] = t;
    let n = (b - a).cross(c - a).normalize();
    let p = x - n * n.dot(x - a);
    let inside = [(a, b), (b, c), (c, a)].iter().all(|(u, v)| (*v - *u).cross(p - *u).dot(n) >= 0.0);
    if inside {
        return (x - p).length();
    }
    let seg = |u: DVec3, v: DVec3| {
        let d = v - u;
        let t = ((x - u).dot(d) / d.length_squared()).clamp(0.0, 1.0);
        (x - (u + d * t)).length()
    };
    seg(a, b).min(seg(b, c)).min(seg(c, a))
}

/// Closed surface of a union of unit voxels, each boundary square split in two triangles
/// (diagonal direction alternating with the parity of the square), outward orientation.
fn voxel_cage(name: &'static str, voxels: &[[i32; 3]], scale: f64, offset: DVec3) -> Cage {
    let set: std::collections::HashSet<[i32; 3]> = voxels.iter().copied().collect();
    let mut index: HashMap<[i32; 3], usize> = HashMap::new();
    let mut v = Vec::new();
    let mut f = Vec::new();
    let mut vid = |p: [i32; 3], v: &mut Vec<DVec3>| -> usize {
        *index.entry(p).or_insert_with(|| {
            v.push(DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64) * scale + offset);
            v.len() - 1
        })
    };
    for c in voxels {
        for axis in 0..3 {
            for side in [0i32, 1] {
                let mut nb = *c;
                nb[axis] += 2 * side - 1;
                if set.contains(&nb) {
                    continue;
                }
                let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
                let mut corner = |du: i32, dw: i32, v: &mut Vec<DVec3>| {
                    let mut p = *c;
                    p[axis] += side;
                    p[u] += du;
                    p[w] += dw;
                    vid(p, v)
                };
                let q = [corner(0, 0, &mut v), corner(1, 0, &mut v), corner(1, 1, &mut v), corner(0, 1, &mut v)];
                let parity = (c[0] + c[1] + c[2] + side).rem_euclid(2) == 0;
                let tris = if parity {
                    [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
                } else {
                    [[q[0], q[1], q[3]], [q[1], q[2], q[3]]]
                };
                let mut out_dir = DVec3::ZERO;
                out_dir[axis] = (2 * side - 1) as f64;
                for t in tris {
                    let nrm = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
                    f.push(if nrm.dot(out_dir) > 0.0 { t } else { [t[0], t[2], t[1]] });
                }
            }
        }
    }
    Cage { name, v, f }
}

impl Cage {
    /// The vertices and faces of a validated cage, used as they are.
    fn from3(name: &'static str, c: Cage3) -> Cage {
        Cage { name, v: c.verts, f: c.faces }
    }
}

fn cube() -> Cage {
    Cage::from3("unit cube (12 triangles)", shapes3::cube(DVec3::splat(-0.5), DVec3::splat(0.5)))
}

fn icosphere() -> Cage {
    Cage::from3("icosphere (80 triangles)", shapes3::icosphere(1))
}

/// Non-convex: a 2×2×1 slab with a unit cube on one quarter of its top. The vertical
/// edge of the top cube over the slab's centre lies on a line that crosses the interior.
fn stepped_block() -> Cage {
    let vox = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1]];
    voxel_cage("stepped block (non-convex)", &vox, 0.5, DVec3::new(-0.5, -0.5, -0.25))
}

/// Non-convex, genus 1: a ring of 8 voxels around a hole.
fn ring() -> Cage {
    let mut vox = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            if (i, j) != (1, 1) {
                vox.push([i, j, 0]);
            }
        }
    }
    voxel_cage("voxel ring (genus 1)", &vox, 1.0 / 3.0, DVec3::new(-0.5, -0.5, -1.0 / 6.0))
}

// ---------------------------------------------------------------------------------------
// Evaluation helpers.

struct Coords {
    v: Vec<f64>,
    f: Vec<f64>,
}

fn closed(c: &Cage, x: DVec3) -> Coords {
    let mut v = vec![0.0; VERTEX_STRIDE * c.v.len()];
    let mut f = vec![0.0; FACE_STRIDE * c.f.len()];
    somigliana3_point(&c.v, &c.f, x, &mut v, &mut f);
    Coords { v, f }
}

fn quad(c: &Cage, x: DVec3, tol: f64) -> Coords {
    let mut v = vec![0.0; VERTEX_STRIDE * c.v.len()];
    let mut f = vec![0.0; FACE_STRIDE * c.f.len()];
    somigliana3_point_quad(&c.v, &c.f, x, &mut v, &mut f, tol);
    Coords { v, f }
}

/// (‖Σ T_i − I‖_F, ‖Σ T_i v_i + Σ K_k c_d n_k − x‖ / diameter).
fn pou_and_reproduction(c: &Cage, x: DVec3, co: &Coords, nu: f64, diam: f64) -> (f64, f64) {
    let mut sum = DMat3::ZERO;
    let mut rep = DVec3::ZERO;
    for i in 0..c.v.len() {
        let t = recombine(&co.v[VERTEX_STRIDE * i..VERTEX_STRIDE * (i + 1)], nu);
        sum += t;
        rep += t * c.v[i];
    }
    let cd = rest_traction(3, nu);
    for k in 0..c.f.len() {
        rep += face_kn(&co.f[FACE_STRIDE * k..FACE_STRIDE * (k + 1)], c.normal(k), nu) * cd;
    }
    let d = sum - DMat3::IDENTITY;
    let pou = (d.x_axis.length_squared() + d.y_axis.length_squared() + d.z_axis.length_squared()).sqrt();
    (pou, (rep - x).length() / diam)
}

fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// Relative differences of the dimensionless (Q, w) and the length-valued (a, g) outputs,
/// each scaled by the largest oracle entry of its kind.
fn rel_err(a: &Coords, b: &Coords) -> (f64, f64) {
    (max_diff(&a.v, &b.v) / max_abs(&b.v).max(1e-300), max_diff(&a.f, &b.f) / max_abs(&b.f).max(1e-300))
}

// ---------------------------------------------------------------------------------------
// (a) Single triangles against the quadrature oracle.

fn single(t: [DVec3; 3]) -> Cage {
    Cage { name: "triangle", v: t.to_vec(), f: vec![[0, 1, 2]] }
}

/// Points around a triangle: far, near its interior on both sides, above vertices and
/// edges, in its plane outside it, on and near the lines carrying its edges.
fn triangle_probe_points(t: [DVec3; 3], rng: &mut Rng) -> Vec<(String, DVec3)> {
    let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
    let size = (t[1] - t[0]).length().max((t[2] - t[1]).length()).max((t[0] - t[2]).length());
    let c = (t[0] + t[1] + t[2]) / 3.0;
    let mut pts = Vec::new();
    for d in [2.0, 5.0, 20.0] {
        for _ in 0..3 {
            pts.push((format!("far, distance {d} x size"), c + rng.unit() * d * size));
        }
    }
    for delta in [0.3, 1e-2, 1e-4] {
        for side in [-1.0, 1.0] {
            let b = rng.bary();
            let y = t[0] * b[0] + t[1] * b[1] + t[2] * b[2];
            pts.push((format!("above interior, h = {side} * {delta:e} x size"), y + n * side * delta * size));
        }
        for i in 0..3 {
            pts.push((format!("above vertex {i}, h = {delta:e} x size"), t[i] - n * delta * size));
            let s = rng.range(0.1, 0.9);
            let y = t[i] * (1.0 - s) + t[(i + 1) % 3] * s;
            pts.push((format!("above edge {i}, h = {delta:e} x size"), y + n * delta * size));
            // In plane, outside, at distance delta from edge i.
            let e = (t[(i + 1) % 3] - t[i]).normalize();
            let m = e.cross(n);
            pts.push((format!("in plane, outside edge {i} at {delta:e} x size"), y + m * delta * size));
            // On the line carrying edge i, beyond its end, and slightly off it.
            let beyond = t[(i + 1) % 3] + (t[(i + 1) % 3] - t[i]) * delta;
            pts.push((format!("on the line of edge {i}, {delta:e} x length beyond its end"), beyond));
            pts.push((format!("near the line of edge {i}, beyond its end, off by 1e-3"), beyond + n * 1e-3 * size));
        }
    }
    for _ in 0..4 {
        let b = [rng.range(-1.0, 2.0), rng.range(-1.0, 2.0), 0.0];
        let y = t[0] * (1.0 - b[0] - b[1]) + t[1] * b[0] + t[2] * b[1];
        if point_triangle_distance(y, t) > 1e-3 * size {
            pts.push(("in plane, random, outside".into(), y));
        }
    }
    pts
}

#[test]
fn a_single_triangles_match_quadrature_seed_0x51() {
    let mut rng = Rng(0x51);
    let tris = [
        [DVec3::new(0.1, -0.2, 0.3), DVec3::new(1.2, 0.1, 0.0), DVec3::new(0.3, 0.9, 0.4)],
        // obtuse and skinny
        [DVec3::new(0.0, 0.0, 0.0), DVec3::new(2.0, 0.0, 0.1), DVec3::new(1.7, 0.25, -0.05)],
        // small, far from the origin
        [DVec3::new(3.0, 2.0, -1.0), DVec3::new(3.01, 2.0, -1.0), DVec3::new(3.0, 2.004, -0.993)],
    ];
    let mut worst = (0.0f64, 0.0f64);
    for t in tris {
        let cage = single(t);
        for (name, x) in triangle_probe_points(t, &mut rng) {
            let a = closed(&cage, x);
            let b = quad(&cage, x, 1e-13);
            let (ev, ef) = rel_err(&a, &b);
            worst = (worst.0.max(ev), worst.1.max(ef));
            if ev > 1e-12 || ef > 1e-12 {
                println!("  {name}: {ev:.2e} {ef:.2e}");
            }
            assert!(
                ev <= 1e-9 && ef <= 1e-9,
                "triangle {t:?}, point {name} ({x:?}): relative error Q,w {ev:.3e}, a,g {ef:.3e}"
            );
        }
    }
    println!("single triangles: worst relative error Q,w {:.2e}, a,g {:.2e}", worst.0, worst.1);
}

/// Explicit limits: on the supporting plane outside the face Q and g vanish exactly in
/// the limit, and on the face's plane inside it, the jump of the double layer is 2π.
#[test]
fn a_plane_limits() {
    let t = [DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.2, 0.8, 0.0)];
    let cage = single(t);
    // In plane, outside: n·r = 0, so Q = 0 and g = 0.
    let c = closed(&cage, DVec3::new(1.5, 0.7, 0.0));
    assert!(max_abs(&c.v[..6]) < 1e-15 && max_abs(&c.f[1..4]) < 1e-15, "{:?}", c.v);
    // Just behind the interior (h → 0+): Σ_j tr Q_j → 2π.
    let c = closed(&cage, DVec3::new(0.4, 0.3, -1e-9));
    let tr: f64 = (0..3).map(|j| c.v[9 * j] + c.v[9 * j + 1] + c.v[9 * j + 2]).sum();
    assert!((tr - 2.0 * PI).abs() < 1e-7, "trace sum {tr}");
    // Σ_j Q_j = h ∫ r rᵀ / r⁵ tends to (2π/3) I for h → 0+ (the delta-function limit:
    // h³ ∫ r⁻⁵ → 2π/3 and h ∫ ρρᵀ / r⁵ → (2π/3) (I − n nᵀ)).
    let qzz: f64 = (0..3).map(|j| c.v[9 * j + 2]).sum();
    let qxx: f64 = (0..3).map(|j| c.v[9 * j]).sum();
    let qxy: f64 = (0..3).map(|j| c.v[9 * j + 3]).sum();
    assert!((qzz - 2.0 * PI / 3.0).abs() < 1e-7 && (qxx - 2.0 * PI / 3.0).abs() < 1e-7 && qxy.abs() < 1e-7, "{qxx} {qzz} {qxy}");
}

// ---------------------------------------------------------------------------------------
// (b) Partition of unity and reproduction on closed cages.

/// Test points of a cage: (label, point, δ), δ the requested distance in local face sizes
/// (None for bulk points).
fn cage_points(c: &Cage, rng: &mut Rng, per_kind: usize) -> Vec<(String, DVec3)> {
    let mut pts = Vec::new();
    let lo = c.v.iter().fold(DVec3::splat(f64::MAX), |m, v| m.min(*v));
    let hi = c.v.iter().fold(DVec3::splat(f64::MIN), |m, v| m.max(*v));
    let diam = c.diameter();
    let mut tries = 0;
    while pts.len() < per_kind && tries < 100 * per_kind {
        tries += 1;
        let x = DVec3::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y), rng.range(lo.z, hi.z));
        if c.winding(x) > 0.5 && c.distance(x) > 0.02 * diam {
            pts.push(("bulk".to_string(), x));
        }
    }
    let edges = c.edges();
    for delta in [1e-2, 1e-4] {
        for _ in 0..per_kind {
            // Near a face: inward from a random point of a random face.
            let k = rng.index(c.f.len());
            let t = c.tri(k);
            let b = rng.bary();
            let y = t[0] * b[0] + t[1] * b[1] + t[2] * b[2];
            pts.push((format!("near face, inward {delta:e} x face size (face {k})"), y - c.normal(k) * delta * c.face_size(k)));
            // Near an edge: inward along the bisector of the two face normals.
            let (i, j, f1, f2) = edges[rng.index(edges.len())];
            let s = rng.range(0.05, 0.95);
            let y = c.v[i] * (1.0 - s) + c.v[j] * s;
            let dir = -(c.normal(f1) + c.normal(f2)).normalize();
            let size = c.face_size(f1).max(c.face_size(f2));
            pts.push((format!("near edge, inward {delta:e} x face size (edge {i}-{j})"), y + dir * delta * size));
            // Near a vertex: inward along the angle-weighted pseudo-normal.
            let vi = rng.index(c.v.len());
            let mut pn = DVec3::ZERO;
            let mut size: f64 = 0.0;
            for (k, f) in c.f.iter().enumerate() {
                if let Some(p) = f.iter().position(|&q| q == vi) {
                    let a = c.v[f[(p + 1) % 3]] - c.v[vi];
                    let b = c.v[f[(p + 2) % 3]] - c.v[vi];
                    pn += c.normal(k) * a.angle_between(b);
                    size = size.max(c.face_size(k));
                }
            }
            pts.push((format!("near vertex, inward {delta:e} x face size (vertex {vi})"), c.v[vi] - pn.normalize() * delta * size));
        }
    }
    pts
}

// Partition of unity and reproduction at random interior points, near faces, edges and
// vertices of the cube, icosphere, L-block and torus cages: prop_coords.rs
// (somigliana3_partition_of_unity_and_reproduction, on proptest).

/// Interior points of the stepped block on planes of faces (h = 0 for those faces) and on
/// the line carrying a cage edge (the vertical edge of the top cube, extended down into
/// the slab): individually singular-looking terms must vanish there.
#[test]
fn b_stepped_block_points_on_face_planes_and_edge_lines() {
    let c = stepped_block();
    let diam = c.diameter();
    // Top cube [-0.5, 0]² × [0.25, 0.75]; slab [-0.5, 0.5]² × [-0.25, 0.25].
    let pts = [
        DVec3::new(0.0, 0.0, 0.1),   // on the line of the edge (0, 0, 0.25)-(0, 0, 0.75)
        DVec3::new(0.0, 0.0, -0.2),  // same line, near the bottom
        DVec3::new(0.0, 0.3, 0.0),   // on the plane x = 0 of the top cube's side face
        DVec3::new(-0.2, -0.3, 0.25), // under the top cube, on the plane z = 0.25 of the slab's top faces
        DVec3::new(0.0, 0.0, 0.25 - 1e-4),
    ];
    for x in pts {
        assert!((c.winding(x) - 1.0).abs() < 1e-9);
        let co = closed(&c, x);
        assert!(co.v.iter().chain(&co.f).all(|v| v.is_finite()), "non-finite output at {x:?}");
        let q = quad(&c, x, 1e-12);
        let (ev, ef) = rel_err(&co, &q);
        assert!(ev < 1e-9 && ef < 1e-9, "{x:?}: vs quadrature {ev:.2e} {ef:.2e}");
        for nu in [0.0, 0.3, 0.45] {
            let (pou, rep) = pou_and_reproduction(&c, x, &co, nu, diam);
            assert!(pou < 1e-11 && rep < 1e-11, "{x:?} nu {nu}: {pou:.2e} {rep:.2e}");
        }
    }
}

/// Whole-cage comparison with the oracle at a few points (all outputs at once).
#[test]
fn b_cage_outputs_match_quadrature_seed_0x9a() {
    let mut rng = Rng(0x9A);
    for c in [cube(), stepped_block(), icosphere(), ring()] {
        for (label, x) in cage_points(&c, &mut rng, 1) {
            let (ev, ef) = rel_err(&closed(&c, x), &quad(&c, x, 1e-12));
            assert!(ev < 1e-9 && ef < 1e-9, "{} seed 0x9a, {label}: {ev:.2e} {ef:.2e}", c.name);
        }
    }
}

/// The output slices are overwritten, not accumulated into.
#[test]
fn b_outputs_are_overwritten() {
    let c = cube();
    let x = DVec3::new(0.1, 0.2, -0.3);
    let fresh = closed(&c, x);
    let mut v = vec![7.5; VERTEX_STRIDE * c.v.len()];
    let mut f = vec![-3.0; FACE_STRIDE * c.f.len()];
    somigliana3_point(&c.v, &c.f, x, &mut v, &mut f);
    assert_eq!(v, fresh.v);
    assert_eq!(f, fresh.f);
}

// ---------------------------------------------------------------------------------------
// (c) Similarity covariance.

// Similarity covariance of the stored numbers: prop_coords.rs
// (somigliana3_coordinates_are_similarity_covariant, on proptest).

// ---------------------------------------------------------------------------------------
// (d) Recombined Kelvin coordinates against quadrature of the pointwise kernels.

#[test]
fn d_recombine_and_face_kn_match_kelvin_quadrature_seed_0xd() {
    let mut rng = Rng(0xD);
    let c = stepped_block();
    let opts = QuadOptions::for_tol(1e-12);
    let rule = TriangleRule::collapsed(opts.order);
    let pts = [
        DVec3::new(0.1, 0.2, -0.1),
        DVec3::new(-0.2, -0.3, 0.5),
        // 1e-3 below the top face of the slab (face size 0.5·√2)
        DVec3::new(0.3, 0.1, 0.25 - 1e-3),
        rng.unit() * 0.2,
    ];
    for x in pts {
        let co = closed(&c, x);
        for nu in [0.0, 0.3, 0.45] {
            let mut tq = vec![DMat3::ZERO; c.v.len()];
            let mut worst_k: f64 = 0.0;
            let mut scale_k: f64 = 0.0;
            for k in 0..c.f.len() {
                let n = c.normal(k);
                let mut f = |y: DVec3, lam: [f64; 3]| -> [f64; 30] {
                    let t = traction3(y - x, n, nu).to_cols_array();
                    let kn = displacement3(y - x, nu) * n;
                    let mut o = [0.0; 30];
                    for j in 0..3 {
                        for e in 0..9 {
                            o[9 * j + e] = lam[j] * t[e];
                        }
                    }
                    o[27] = kn.x;
                    o[28] = kn.y;
                    o[29] = kn.z;
                    o
                };
                let v = integrate_triangle(c.tri(k), x, &mut f, &rule, &opts);
                for j in 0..3 {
                    let mut a = [0.0; 9];
                    a.copy_from_slice(&v[9 * j..9 * j + 9]);
                    tq[c.f[k][j]] += DMat3::from_cols_array(&a);
                }
                let kn = face_kn(&co.f[4 * k..4 * k + 4], n, nu);
                let kq = DVec3::new(v[27], v[28], v[29]);
                worst_k = worst_k.max((kn - kq).length());
                scale_k = scale_k.max(kq.length());
            }
            assert!(worst_k <= 1e-10 * scale_k, "x {x:?} nu {nu}: K_k n_k error {worst_k:.2e} (scale {scale_k:.2e})");
            let scale_t = tq.iter().fold(0.0f64, |m, t| m.max(t.to_cols_array().iter().fold(0.0f64, |a, b| a.max(b.abs()))));
            for (i, t) in tq.iter().enumerate() {
                let tc = recombine(&co.v[9 * i..9 * i + 9], nu);
                let err = max_diff(&tc.to_cols_array(), &t.to_cols_array());
                assert!(err <= 1e-10 * scale_t, "x {x:?} nu {nu}, vertex {i}: T_i error {err:.2e} (scale {scale_t:.2e})");
            }
        }
    }
}

/// The identity behind the face coordinates (docs/math.md#closed-form-in-3d): Σ_k A_k n_k = 0 and, with the rest
/// traction c_d n_k, the face terms alone carry the non-affine part (a sanity check that
/// the reproduction test is not vacuous: dropping the face terms breaks it).
#[test]
fn d_reproduction_needs_the_face_terms() {
    let c = cube();
    let x = DVec3::new(0.1, -0.2, 0.15);
    let co = closed(&c, x);
    let mut rep = DVec3::ZERO;
    for i in 0..c.v.len() {
        rep += recombine(&co.v[9 * i..9 * i + 9], 0.3) * c.v[i];
    }
    assert!((rep - x).length() > 1e-3, "vertex terms alone reproduce x: test would be vacuous");
}

// ---------------------------------------------------------------------------------------
// The oracle itself (so that agreement with it means something).

/// Two very different oracle settings agree, and the oracle alone satisfies Gauss's law
/// (Σ_i tr Q_i = ∫ (n·r)/r³ = 4π inside) and the partition of unity.
#[test]
fn oracle_self_convergence_and_gauss_law() {
    let c = cube();
    let rule_a = TriangleRule::collapsed(14);
    let rule_b = TriangleRule::collapsed(22);
    let opts_a = QuadOptions { kappa: 1.5, order: 14, max_depth: 48 };
    let opts_b = QuadOptions { kappa: 3.0, order: 22, max_depth: 48 };
    // 1e-4 below the top face, above the diagonal edge of its two triangles.
    let x = DVec3::new(0.1, 0.1, 0.5 - 1e-4);
    let tri = c.tri(0);
    let n = c.normal(0);
    let mut f = |y: DVec3, lam: [f64; 3]| -> [f64; 4] {
        let r = y - x;
        let l = r.length();
        [lam[0] * n.dot(r) / (l * l * l), 1.0 / l, lam[2] * r.x * n.dot(r) / l.powi(5), r.y / (l * l * l)]
    };
    let a = integrate_triangle(tri, x, &mut f, &rule_a, &opts_a);
    let b = integrate_triangle(tri, x, &mut f, &rule_b, &opts_b);
    let scale = max_abs(&b);
    assert!(max_diff(&a, &b) < 1e-12 * scale, "{a:?} vs {b:?}");
    let q = quad(&c, x, 1e-12);
    let flux: f64 = (0..c.v.len()).map(|i| q.v[9 * i] + q.v[9 * i + 1] + q.v[9 * i + 2]).sum();
    assert!((flux - 4.0 * PI).abs() < 1e-11, "oracle flux {flux}");
    let (pou, rep) = pou_and_reproduction(&c, x, &q, 0.3, c.diameter());
    assert!(pou < 1e-11 && rep < 1e-11, "oracle: PoU {pou:.2e}, reproduction {rep:.2e}");
}

/// Points at 1e-6 of the face size, a check of every moment (docs/math.md#closed-form-in-3d):
/// the problem's own conditioning (∂/∂x ~ 1/distance) limits both sides to about 1e-10 here.
#[test]
fn a_single_triangle_at_1e_6_seed_0x66() {
    let mut rng = Rng(0x66);
    let t = [DVec3::new(0.1, -0.2, 0.3), DVec3::new(1.2, 0.1, 0.0), DVec3::new(0.3, 0.9, 0.4)];
    let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
    let cage = single(t);
    let b = rng.bary();
    let mut pts = vec![t[0] * b[0] + t[1] * b[1] + t[2] * b[2] + n * 1e-6];
    for i in 0..3 {
        pts.push(t[i] - n * 1e-6);
        let s = rng.range(0.1, 0.9);
        pts.push(t[i] * (1.0 - s) + t[(i + 1) % 3] * s + n * 1e-6);
    }
    for x in pts {
        let (ev, ef) = rel_err(&closed(&cage, x), &quad(&cage, x, 1e-13));
        assert!(ev < 1e-8 && ef < 1e-8, "{x:?}: {ev:.2e} {ef:.2e}");
    }
}

/// Two points at once (the lanes of `somigliana3_points2_with`) give bit for bit what one
/// point at a time gives, for points deep inside, near faces, edges and vertices, and for the
/// same point in both lanes.
#[test]
fn two_points_at_once_match_one_at_a_time_bit_for_bit() {
    use somigliana_core::coords::somigliana3::{somigliana3_point_with, somigliana3_points2_with, Prepared};
    let mut rng = Rng(0x2a2a);
    for cage in [shapes3::icosphere(1), shapes3::l_block(1), shapes3::bar_cage()] {
        let (nv, nf) = (cage.verts.len(), cage.faces.len());
        let mut prep = Prepared::new(&cage.verts, &cage.faces);
        let (lo, hi) = common::bounds3(&cage.verts);
        let mut pts = Vec::new();
        while pts.len() < 60 {
            let x = rng.vec_in(lo, hi);
            if cage.contains(x) {
                pts.push(x);
            }
        }
        for delta in [1e-2, 1e-6, 1e-10] {
            for _ in 0..10 {
                pts.push(shapes3::near_face_point(&cage, &mut rng, delta));
            }
        }
        pts.push(pts[0]);
        let one = |prep: &mut Prepared, x: DVec3| {
            let (mut v, mut f) = (vec![0.0; VERTEX_STRIDE * nv], vec![0.0; FACE_STRIDE * nf]);
            somigliana3_point_with(prep, &cage.faces, x, &mut v, &mut f);
            (v, f)
        };
        for w in pts.windows(2) {
            let (mut v0, mut f0) = (vec![1.0; VERTEX_STRIDE * nv], vec![1.0; FACE_STRIDE * nf]);
            let (mut v1, mut f1) = (vec![1.0; VERTEX_STRIDE * nv], vec![1.0; FACE_STRIDE * nf]);
            somigliana3_points2_with(&mut prep, &cage.faces, [w[0], w[1]], [&mut v0, &mut v1], [&mut f0, &mut f1]);
            let bits = |a: &[f64]| a.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            for (k, (v, f)) in [(v0, f0), (v1, f1)].into_iter().enumerate() {
                let (ev, ef) = one(&mut prep, w[k]);
                assert_eq!(bits(&v), bits(&ev), "vertex numbers of {:?} (lane {k})", w[k]);
                assert_eq!(bits(&f), bits(&ef), "face numbers of {:?} (lane {k})", w[k]);
            }
        }
    }
}
