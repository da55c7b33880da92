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
//!
//! This file holds the state and the driver loop (queue pops, placement, bookkeeping of a
//! collapse, the shrink pass); `quadric.rs` the error metric and the queue, `validity.rs`
//! the link, shape and occupancy conditions, `intersection.rs` the self-intersection test
//! and `buckets.rs` its candidate grid.

mod buckets;
mod intersection;
mod quadric;
mod validity;

use super::grid::Grid;
use buckets::Buckets;
use glam::DVec3;
use quadric::{Cand, Quadric};
use std::collections::BinaryHeap;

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
        let Some(edge_faces) = self.link_condition(u, v) else {
            return false;
        };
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
