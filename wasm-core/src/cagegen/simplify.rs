//! Edge-collapse simplification with quadric error metrics under the cage's constraints.
//!
//! Edges are collapsed cheapest first by the quadric error of M. Garland, P. S. Heckbert,
//! *Surface simplification using quadric error metrics*, SIGGRAPH 1997 (area-weighted face
//! plane quadrics summed at the vertices; the new vertex at the quadric's minimum, slightly
//! regularized towards the edge midpoint, else the midpoint or an end point). A collapse is
//! made only if the surface stays a cage around the mesh, as in the constrained decimation
//! of Sacht et al., *Nested Cages*, SIGGRAPH Asia 2015, and Xian et al., 2012:
//! - the *link condition* (the two end points share exactly the two opposite vertices of
//!   the edge, and the result keeps at least four vertices around), so the surface stays
//!   an edge-manifold of the same topology (T. K. Dey, H. Edelsbrunner, S. Guha,
//!   D. V. Nekhayev, *Topology preserving edge contraction*, 1999);
//! - no face turns over (its normal keeps a positive component along the old one) or
//!   becomes degenerate or a sliver;
//! - no changed face meets a solid cell of the occupancy ([`Grid::solid`]), and no connected
//!   part of the solid cells changes sides (the winding number of one of its cell centres
//!   with respect to the closed surface "new faces minus old faces" is 0), so the surface
//!   never passes over a part of the mesh: a part that the swept region holds only in part
//!   would meet the new faces;
//! - no changed face meets another face (the pair test of [`crate::intersect3`], with the
//!   candidates from a uniform bucket grid over the face boxes).

use super::grid::Grid;
use crate::cage3::solid_angle;
use crate::intersect3::faces_intersect;
use glam::DVec3;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A symmetric 4×4 quadric `[A b; bᵀ c]` (A 3×3 symmetric, stored as 6 numbers).
#[derive(Clone, Copy, Debug, Default)]
struct Quadric {
    a: [f64; 6], // xx, xy, xz, yy, yz, zz
    b: DVec3,
    c: f64,
}

impl Quadric {
    fn plane(n: DVec3, d: f64, w: f64) -> Quadric {
        Quadric {
            a: [n.x * n.x * w, n.x * n.y * w, n.x * n.z * w, n.y * n.y * w, n.y * n.z * w, n.z * n.z * w],
            b: n * (d * w),
            c: d * d * w,
        }
    }
    fn add(&self, o: &Quadric) -> Quadric {
        let mut a = self.a;
        for k in 0..6 {
            a[k] += o.a[k];
        }
        Quadric { a, b: self.b + o.b, c: self.c + o.c }
    }
    fn mul_a(&self, p: DVec3) -> DVec3 {
        let a = &self.a;
        DVec3::new(a[0] * p.x + a[1] * p.y + a[2] * p.z, a[1] * p.x + a[3] * p.y + a[4] * p.z, a[2] * p.x + a[4] * p.y + a[5] * p.z)
    }
    fn eval(&self, p: DVec3) -> f64 {
        (p.dot(self.mul_a(p)) + 2.0 * self.b.dot(p) + self.c).max(0.0)
    }
    /// Minimizer of `Q(p) + λ |p − m|²` with a small λ (so a flat or ridge quadric, whose
    /// minimum is not unique, picks the point nearest the midpoint `m`).
    fn minimize(&self, m: DVec3) -> Option<DVec3> {
        let a = &self.a;
        let lam = 1e-3 * (a[0] + a[3] + a[5]) / 3.0 + 1e-300;
        let (xx, xy, xz, yy, yz, zz) = (a[0] + lam, a[1], a[2], a[3] + lam, a[4], a[5] + lam);
        let r = -self.b + m * lam;
        let c00 = yy * zz - yz * yz;
        let c01 = xz * yz - xy * zz;
        let c02 = xy * yz - xz * yy;
        let det = xx * c00 + xy * c01 + xz * c02;
        if det.is_nan() || det.abs() <= 1e-300 {
            return None;
        }
        let c11 = xx * zz - xz * xz;
        let c12 = xy * xz - xx * yz;
        let c22 = xx * yy - xy * xy;
        let p = DVec3::new(
            c00 * r.x + c01 * r.y + c02 * r.z,
            c01 * r.x + c11 * r.y + c12 * r.z,
            c02 * r.x + c12 * r.y + c22 * r.z,
        ) / det;
        p.is_finite().then_some(p)
    }
}

/// A candidate collapse in the queue, cheapest first (ties by vertex indices).
#[derive(Clone, Copy, Debug)]
struct Cand {
    cost: f64,
    u: u32,
    v: u32,
    su: u32,
    sv: u32,
}
impl PartialEq for Cand {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Cand {}
impl PartialOrd for Cand {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cand {
    fn cmp(&self, o: &Self) -> Ordering {
        // BinaryHeap is a max-heap: reverse so the smallest cost comes out first.
        o.cost.total_cmp(&self.cost).then(o.u.cmp(&self.u)).then(o.v.cmp(&self.v))
    }
}

/// Uniform buckets over face boxes (each face is listed in every bucket its box touches).
struct Buckets {
    origin: DVec3,
    size: f64,
    n: [usize; 3],
    lists: Vec<Vec<u32>>,
}

impl Buckets {
    fn range(&self, a: DVec3, b: DVec3) -> ([usize; 3], [usize; 3]) {
        let mut lo = [0; 3];
        let mut hi = [0; 3];
        for k in 0..3 {
            let max = (self.n[k] - 1) as f64;
            lo[k] = ((a[k] - self.origin[k]) / self.size).floor().clamp(0.0, max) as usize;
            hi[k] = ((b[k] - self.origin[k]) / self.size).floor().clamp(0.0, max) as usize;
        }
        (lo, hi)
    }
    fn each(&self, r: ([usize; 3], [usize; 3]), mut f: impl FnMut(usize)) {
        for z in r.0[2]..=r.1[2] {
            for y in r.0[1]..=r.1[1] {
                for x in r.0[0]..=r.1[0] {
                    f(x + self.n[0] * (y + self.n[1] * z));
                }
            }
        }
    }
}

/// Minimum quality `4√3 A / (l₁² + l₂² + l₃²)` (1 for an equilateral triangle) of a face
/// made by a collapse.
const MIN_QUALITY: f64 = 0.02;
/// Weight of the edge-length term of the collapse cost.
const EDGE_WEIGHT: f64 = 1e-3;
/// A changed face's unit normal must keep at least this component along its old one.
const MIN_NORMAL_COS: f64 = 0.2;

/// A quick rejection before the full pair test, after [`one_side`] (the plane test of
/// Möller's triangle test) failed: a plane through an edge of `t`, perpendicular to `t`,
/// separates the unshared vertices of `g` from `t` by more than `tol`, so the faces meet at
/// most in what they share.
fn separated(pos: &[DVec3], t: [u32; 3], g: [u32; 3], tol: f64) -> bool {
    let (a, b, c) = (pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]);
    let n = (b - a).cross(c - a);
    let len = n.length();
    if len == 0.0 {
        return false;
    }
    let n = n / len;
    let others = g.iter().filter(|w| !t.contains(w)).count();
    // A plane through an edge of `t`, perpendicular to `t`, with `t` on one side and the
    // unshared vertices of `g` strictly on the other (for faces that are nearly coplanar).
    // With a shared vertex, only the edges of `t` through it can separate.
    let tv = [a, b, c];
    for k in 0..3 {
        let (p, q, o) = (tv[k], tv[(k + 1) % 3], tv[(k + 2) % 3]);
        if others < 3 && !(g.contains(&t[k]) || g.contains(&t[(k + 1) % 3])) {
            continue;
        }
        if others < 2 {
            break;
        }
        let m = n.cross(q - p);
        let ml = m.length();
        if ml == 0.0 {
            continue;
        }
        let m = m / ml;
        let side = m.dot(o - p).signum();
        if g.iter().filter(|w| !t.contains(w)).all(|&w| side * m.dot(pos[w as usize] - p) < -tol) {
            return true;
        }
    }
    false
}

/// The vertices of `g` not in `shared` lie strictly on one side of the plane through `o`
/// with unit normal `n`, farther than `tol` (a zero normal decides nothing).
#[inline]
fn one_side(n: DVec3, o: DVec3, g: [u32; 3], shared: &[u32; 3], pos: &[DVec3], tol: f64) -> bool {
    if n == DVec3::ZERO {
        return false;
    }
    let (mut plus, mut minus, mut others) = (0, 0, 0);
    for &w in &g {
        if shared.contains(&w) {
            continue;
        }
        others += 1;
        let d = n.dot(pos[w as usize] - o);
        if d > tol {
            plus += 1;
        } else if d < -tol {
            minus += 1;
        }
    }
    others > 0 && (plus == others || minus == others)
}

/// The simplifier's state; [`Simplifier::run`] works in slices.
pub struct Simplifier {
    pub pos: Vec<DVec3>,
    pub faces: Vec<[u32; 3]>,
    pub face_alive: Vec<bool>,
    vfaces: Vec<Vec<u32>>,
    v_alive: Vec<bool>,
    quad: Vec<Quadric>,
    stamp: Vec<u32>,
    heap: BinaryHeap<Cand>,
    buckets: Buckets,
    face_bucket: Vec<([usize; 3], [usize; 3])>,
    /// Unit normal of each face as last listed in the buckets.
    normal: Vec<DVec3>,
    mark: Vec<u32>,
    mark_id: u32,
    pub live_faces: usize,
    /// Size of the region the buckets cover (from the grid origin).
    extent: DVec3,
    /// Live faces when the buckets were last sized.
    bucket_faces: usize,
    pub initial_faces: usize,
    pub target: usize,
    tol: f64,
    min_area: f64,
    /// Queue pops so far.
    pops: usize,
    /// Collapses made since the queue was last rebuilt.
    progress_in_round: usize,
    rounds: usize,
    pub done: bool,
}

impl Simplifier {
    /// Starts from a closed surface; `diag` (the mesh's bounding-box diagonal) sets the
    /// tolerances: faces nearer than `1e-7 · diag` count as touching.
    pub fn new(verts: Vec<DVec3>, faces: Vec<[u32; 3]>, grid: &Grid, target: usize, diag: f64) -> Simplifier {
        let nv = verts.len();
        let mut vfaces = vec![Vec::new(); nv];
        let mut quad = vec![Quadric::default(); nv];
        for (k, f) in faces.iter().enumerate() {
            let (a, b, c) = (verts[f[0] as usize], verts[f[1] as usize], verts[f[2] as usize]);
            let n = (b - a).cross(c - a);
            let area = 0.5 * n.length();
            let nn = n.normalize_or_zero();
            let q = Quadric::plane(nn, -nn.dot(a), area);
            for &i in f {
                vfaces[i as usize].push(k as u32);
                quad[i as usize] = quad[i as usize].add(&q);
            }
        }
        let buckets = Buckets { origin: grid.origin, size: 1.0, n: [1, 1, 1], lists: Vec::new() };
        let extent = DVec3::new(grid.n[0] as f64, grid.n[1] as f64, grid.n[2] as f64) * grid.h;
        let nf = faces.len();
        let mut s = Simplifier {
            pos: verts,
            faces,
            face_alive: vec![true; nf],
            vfaces,
            v_alive: vec![true; nv],
            quad,
            stamp: vec![0; nv],
            heap: BinaryHeap::new(),
            buckets,
            face_bucket: vec![([0; 3], [0; 3]); nf],
            normal: vec![DVec3::ZERO; nf],
            mark: vec![0; nf],
            mark_id: 0,
            live_faces: nf,
            bucket_faces: nf,
            extent: DVec3::ZERO,
            initial_faces: nf,
            target,
            tol: 1e-7 * diag,
            min_area: 1e-10 * diag * diag,
            pops: 0,
            progress_in_round: 0,
            rounds: 0,
            done: nf <= target,
        };
        s.extent = extent;
        s.rebuild_buckets();
        s.fill_queue();
        s
    }

    fn tri(&self, f: [u32; 3]) -> [DVec3; 3] {
        [self.pos[f[0] as usize], self.pos[f[1] as usize], self.pos[f[2] as usize]]
    }

    /// Sizes the buckets to the faces (edge about 2.5 mean face edges, at most 96 per axis)
    /// and lists every live face again. Called at the start and whenever the face count
    /// has halved, so a query meets a few dozen faces whatever their size.
    fn rebuild_buckets(&mut self) {
        let (mut area, mut count) = (0.0, 0usize);
        for f in 0..self.faces.len() {
            if self.face_alive[f] {
                let t = self.tri(self.faces[f]);
                area += 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length();
                count += 1;
            }
        }
        let edge = (4.0 / 3f64.sqrt() * area / count.max(1) as f64).sqrt();
        let size = (2.5 * edge).max(self.extent.max_element() / 96.0);
        let n = [0, 1, 2].map(|k| ((self.extent[k] / size).ceil() as usize).max(1));
        self.buckets = Buckets { origin: self.buckets.origin, size, n, lists: vec![Vec::new(); n[0] * n[1] * n[2]] };
        for f in 0..self.faces.len() {
            if self.face_alive[f] {
                self.bucket_insert(f);
            }
        }
        self.bucket_faces = self.live_faces;
    }

    fn bucket_insert(&mut self, f: usize) {
        let t = self.tri(self.faces[f]);
        self.normal[f] = (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero();
        let d = DVec3::splat(self.tol);
        let r = self.buckets.range(t[0].min(t[1]).min(t[2]) - d, t[0].max(t[1]).max(t[2]) + d);
        self.face_bucket[f] = r;
        let mut ids = Vec::new();
        self.buckets.each(r, |b| ids.push(b));
        for b in ids {
            self.buckets.lists[b].push(f as u32);
        }
    }

    fn bucket_remove(&mut self, f: usize) {
        let mut ids = Vec::new();
        self.buckets.each(self.face_bucket[f], |b| ids.push(b));
        for b in ids {
            let l = &mut self.buckets.lists[b];
            if let Some(i) = l.iter().position(|&g| g as usize == f) {
                l.swap_remove(i);
            }
        }
    }

    fn fill_queue(&mut self) {
        self.heap.clear();
        for f in 0..self.faces.len() {
            if !self.face_alive[f] {
                continue;
            }
            let t = self.faces[f];
            for s in 0..3 {
                let (a, b) = (t[s], t[(s + 1) % 3]);
                if a < b {
                    self.push_edge(a, b);
                }
            }
        }
    }

    fn push_edge(&mut self, u: u32, v: u32) {
        let (u, v) = (u.min(v), u.max(v));
        let q = self.quad[u as usize].add(&self.quad[v as usize]);
        let (pu, pv) = (self.pos[u as usize], self.pos[v as usize]);
        let m = 0.5 * (pu + pv);
        // Plus a small length term (same units, length⁴) so that where the quadric error
        // is zero (flat regions) short edges go first and the triangles stay well shaped.
        let cost = q.minimize(m).map(|p| q.eval(p)).unwrap_or_else(|| q.eval(m)) + EDGE_WEIGHT * (pu - pv).length_squared().powi(2);
        self.heap.push(Cand { cost, u, v, su: self.stamp[u as usize], sv: self.stamp[v as usize] });
    }

    fn neighbours(&self, v: usize) -> Vec<u32> {
        let mut out: Vec<u32> = Vec::new();
        for &f in &self.vfaces[v] {
            for &w in &self.faces[f as usize] {
                if w as usize != v && !out.contains(&w) {
                    out.push(w);
                }
            }
        }
        out
    }

    /// Runs up to `budget` queue pops; sets `done` when the target is reached or no
    /// collapse is possible any more.
    pub fn run(&mut self, grid: &Grid, budget: usize) {
        let mut pops = 0;
        while !self.done && pops < budget {
            pops += 1;
            self.pops += 1;
            // A bound on the work: a surface that resists (every collapse blocked) stops.
            if self.pops > 12 * self.initial_faces {
                self.done = true;
                break;
            }
            let Some(c) = self.heap.pop() else {
                // Rebuild the queue while the previous round still made progress: a
                // collapse that failed may be possible after its neighbourhood changed.
                self.rounds += 1;
                if self.progress_in_round == 0 || self.rounds > 3 {
                    self.done = true;
                } else {
                    self.progress_in_round = 0;
                    self.fill_queue();
                }
                continue;
            };
            let (u, v) = (c.u as usize, c.v as usize);
            if !self.v_alive[u] || !self.v_alive[v] || self.stamp[u] != c.su || self.stamp[v] != c.sv {
                continue;
            }
            if self.try_collapse(grid, u, v) {
                self.progress_in_round += 1;
                if 2 * self.live_faces <= self.bucket_faces {
                    self.rebuild_buckets();
                }
                if self.live_faces <= self.target {
                    self.done = true;
                }
            }
        }
    }

    fn try_collapse(&mut self, grid: &Grid, u: usize, v: usize) -> bool {
        // The two faces on the edge and their opposite vertices.
        let edge_faces: Vec<u32> =
            self.vfaces[u].iter().copied().filter(|&f| self.faces[f as usize].contains(&(v as u32))).collect();
        if edge_faces.len() != 2 {
            return false;
        }
        let opp: Vec<u32> = edge_faces
            .iter()
            .map(|&f| *self.faces[f as usize].iter().find(|&&w| w as usize != u && w as usize != v).unwrap())
            .collect();
        let nu = self.neighbours(u);
        let nv = self.neighbours(v);
        let common: Vec<u32> = nu.iter().copied().filter(|w| nv.contains(w)).collect();
        if common.len() != 2 || !common.contains(&opp[0]) || !common.contains(&opp[1]) || opp[0] == opp[1] {
            return false;
        }
        if nu.len() + nv.len() - 4 < 3 {
            return false;
        }
        // Keep the lower index; the other is removed.
        let (keep, gone) = (u.min(v), u.max(v));
        let q = self.quad[u].add(&self.quad[v]);
        let (pu, pv) = (self.pos[u], self.pos[v]);
        let m = 0.5 * (pu + pv);
        let mut places: Vec<(f64, DVec3)> = Vec::with_capacity(4);
        if let Some(p) = q.minimize(m) {
            places.push((q.eval(p), p));
        }
        for p in [m, pu, pv] {
            places.push((q.eval(p), p));
        }
        places.sort_by(|a, b| a.0.total_cmp(&b.0));

        let mut changed: Vec<u32> = Vec::new();
        for &f in self.vfaces[u].iter().chain(self.vfaces[v].iter()) {
            if !edge_faces.contains(&f) && !changed.contains(&f) {
                changed.push(f);
            }
        }
        let old_faces: Vec<u32> = changed.iter().chain(edge_faces.iter()).copied().collect();
        let remap = |f: [u32; 3]| f.map(|w| if w as usize == gone { keep as u32 } else { w });

        for &(_, p) in &places {
            if self.collapse_ok(grid, keep, gone, p, &changed, &old_faces, &edge_faces, remap) {
                self.apply(keep, gone, p, q, &changed, &edge_faces);
                return true;
            }
        }
        false
    }

    #[allow(clippy::too_many_arguments)]
    fn collapse_ok(
        &mut self,
        grid: &Grid,
        keep: usize,
        gone: usize,
        p: DVec3,
        changed: &[u32],
        old_faces: &[u32],
        edge_faces: &[u32],
        remap: impl Fn([u32; 3]) -> [u32; 3],
    ) -> bool {
        let at = |pos: &[DVec3], w: u32| if w as usize == keep || w as usize == gone { p } else { pos[w as usize] };
        // Shape: no flip, no sliver, not degenerate.
        let mut new_tris: Vec<[u32; 3]> = Vec::with_capacity(changed.len());
        for &f in changed {
            let old = self.faces[f as usize];
            let (a, b, c) = (self.pos[old[0] as usize], self.pos[old[1] as usize], self.pos[old[2] as usize]);
            let n_old = (b - a).cross(c - a).normalize_or_zero();
            let (a2, b2, c2) = (at(&self.pos, old[0]), at(&self.pos, old[1]), at(&self.pos, old[2]));
            let n = (b2 - a2).cross(c2 - a2);
            let area2 = n.length();
            if area2 * 0.5 <= self.min_area || n.dot(n_old) <= MIN_NORMAL_COS * area2 {
                return false;
            }
            let l2 = (b2 - a2).length_squared() + (c2 - b2).length_squared() + (a2 - c2).length_squared();
            if 2.0 * 3f64.sqrt() * area2 < MIN_QUALITY * l2 {
                return false;
            }
            new_tris.push(remap(old));
        }
        // Occupancy: the new faces stay out of the solid cells, and nothing solid is swept.
        for t in &new_tris {
            if grid.triangle_hits_solid([at(&self.pos, t[0]), at(&self.pos, t[1]), at(&self.pos, t[2])]) {
                return false;
            }
        }
        // A part of the solid region wholly inside the swept region would change sides: its
        // winding number with respect to the closed surface (new faces − old faces) is ±1.
        let (mut lo, mut hi) = (p, p);
        for &f in old_faces {
            for q in self.tri(self.faces[f as usize]) {
                lo = lo.min(q);
                hi = hi.max(q);
            }
        }
        for &(rep, _, _) in &grid.parts {
            if rep.cmplt(lo).any() || rep.cmpgt(hi).any() {
                continue;
            }
            let mut w = 0.0;
            for t in &new_tris {
                w += solid_angle(at(&self.pos, t[0]) - rep, at(&self.pos, t[1]) - rep, at(&self.pos, t[2]) - rep);
            }
            for &f in old_faces {
                let t = self.tri(self.faces[f as usize]);
                w -= solid_angle(t[0] - rep, t[1] - rep, t[2] - rep);
            }
            if w.abs() > 2.0 * std::f64::consts::PI {
                return false;
            }
        }
        // Self-intersection against the faces nearby, with the new position in place.
        let saved = self.pos[keep];
        self.pos[keep] = p;
        let ok = self.no_intersection(&new_tris, changed, edge_faces);
        self.pos[keep] = saved;
        ok
    }

    fn no_intersection(&mut self, new_tris: &[[u32; 3]], changed: &[u32], edge_faces: &[u32]) -> bool {
        for i in 0..new_tris.len() {
            for j in i + 1..new_tris.len() {
                let (a, b) = (new_tris[i], new_tris[j]);
                let (ta, tb) = (self.tri(a), self.tri(b));
                let na = (ta[1] - ta[0]).cross(ta[2] - ta[0]).normalize_or_zero();
                let nb = (tb[1] - tb[0]).cross(tb[2] - tb[0]).normalize_or_zero();
                if one_side(na, ta[0], b, &a, &self.pos, self.tol) || one_side(nb, tb[0], a, &b, &self.pos, self.tol) {
                    continue;
                }
                if !separated(&self.pos, a, b, self.tol)
                    && !separated(&self.pos, b, a, self.tol)
                    && faces_intersect(&self.pos, a.map(|w| w as usize), b.map(|w| w as usize), self.tol)
                {
                    return false;
                }
            }
        }
        for t in new_tris {
            self.mark_id = self.mark_id.wrapping_add(1);
            if self.mark_id == 0 {
                self.mark.iter_mut().for_each(|m| *m = 0);
                self.mark_id = 1;
            }
            let id = self.mark_id;
            for &f in changed.iter().chain(edge_faces) {
                self.mark[f as usize] = id;
            }
            let tr = self.tri(*t);
            let d = DVec3::splat(self.tol);
            let (lo, hi) = (tr[0].min(tr[1]).min(tr[2]) - d, tr[0].max(tr[1]).max(tr[2]) + d);
            let r = self.buckets.range(lo, hi);
            let mut cands: Vec<u32> = Vec::new();
            let (mark, lists) = (&mut self.mark, &self.buckets.lists);
            self.buckets.each(r, |b| {
                for &g in &lists[b] {
                    if mark[g as usize] != id {
                        mark[g as usize] = id;
                        cands.push(g);
                    }
                }
            });
            let nt = (tr[1] - tr[0]).cross(tr[2] - tr[0]).normalize_or_zero();
            for g in cands {
                let gf = self.faces[g as usize];
                let gt = self.tri(gf);
                if !(gt[0].min(gt[1]).min(gt[2]).cmple(hi).all() && lo.cmple(gt[0].max(gt[1]).max(gt[2])).all()) {
                    continue;
                }
                // Quick plane tests first: the unshared vertices of one face strictly on one
                // side of the other's plane (normals cached; `g` does not hold the moved vertex).
                if one_side(nt, tr[0], gf, t, &self.pos, self.tol) || one_side(self.normal[g as usize], gt[0], *t, &gf, &self.pos, self.tol) {
                    continue;
                }
                if !separated(&self.pos, *t, gf, self.tol)
                    && !separated(&self.pos, gf, *t, self.tol)
                    && faces_intersect(&self.pos, t.map(|w| w as usize), gf.map(|w| w as usize), self.tol)
                {
                    return false;
                }
            }
        }
        true
    }

    fn apply(&mut self, keep: usize, gone: usize, p: DVec3, q: Quadric, changed: &[u32], edge_faces: &[u32]) {
        for &f in edge_faces {
            let f = f as usize;
            self.bucket_remove(f);
            self.face_alive[f] = false;
            for &w in &self.faces[f] {
                let w = w as usize;
                if w != gone {
                    self.vfaces[w].retain(|&g| g as usize != f);
                }
            }
        }
        for &f in changed {
            self.bucket_remove(f as usize);
        }
        self.pos[keep] = p;
        self.quad[keep] = q;
        self.v_alive[gone] = false;
        let moved: Vec<u32> = std::mem::take(&mut self.vfaces[gone]);
        for f in moved {
            let fu = f as usize;
            if !self.face_alive[fu] {
                continue;
            }
            for w in self.faces[fu].iter_mut() {
                if *w as usize == gone {
                    *w = keep as u32;
                }
            }
            self.vfaces[keep].push(f);
        }
        self.vfaces[keep].sort_unstable();
        for &f in changed {
            self.bucket_insert(f as usize);
        }
        self.live_faces -= 2;
        self.stamp[keep] = self.stamp[keep].wrapping_add(1);
        for w in self.neighbours(keep) {
            self.push_edge(keep as u32, w);
        }
    }

    /// Pulls the vertices in: each live vertex moves against its area-weighted normal by the
    /// largest of `step`, `step/2`, `step/4`, `step/8` that keeps every constraint of a
    /// collapse (no flip or sliver, out of the solid cells, no part of the solid changing
    /// sides, no intersection), `passes` times over all vertices in index order. The
    /// quadric fit keeps the surface near where it was extracted, a cell or so out from the
    /// occupancy; this closes most of that gap (a step of the shrinking flow of Sacht et al.
    /// 2015, done as constrained vertex moves).
    pub fn shrink(&mut self, grid: &Grid, step: f64, passes: usize) {
        for _ in 0..passes {
            for v in 0..self.pos.len() {
                if !self.v_alive[v] {
                    continue;
                }
                let mut n = DVec3::ZERO;
                for &f in &self.vfaces[v] {
                    let t = self.tri(self.faces[f as usize]);
                    n += (t[1] - t[0]).cross(t[2] - t[0]);
                }
                let Some(n) = n.try_normalize() else { continue };
                let ring = self.vfaces[v].clone();
                for k in 0..4 {
                    let p = self.pos[v] - n * (step * 0.5f64.powi(k));
                    if self.collapse_ok(grid, v, v, p, &ring, &ring, &[], |f| f) {
                        for &f in &ring {
                            self.bucket_remove(f as usize);
                        }
                        self.pos[v] = p;
                        for &f in &ring {
                            self.bucket_insert(f as usize);
                        }
                        break;
                    }
                }
            }
        }
    }

    /// The live surface, compacted: positions and faces.
    pub fn compact(&self) -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let mut map = vec![u32::MAX; self.pos.len()];
        let mut verts = Vec::new();
        let mut faces = Vec::new();
        for (f, t) in self.faces.iter().enumerate() {
            if !self.face_alive[f] {
                continue;
            }
            faces.push(t.map(|w| {
                let w = w as usize;
                if map[w] == u32::MAX {
                    map[w] = verts.len() as u32;
                    verts.push(self.pos[w]);
                }
                map[w]
            }));
        }
        (verts, faces)
    }
}
