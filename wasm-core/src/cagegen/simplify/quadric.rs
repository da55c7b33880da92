//! The quadric error metric of Garland and Heckbert (1997) and the queue of candidate
//! collapses it orders.

use super::Simplifier;
use glam::DVec3;
use std::cmp::Ordering;

/// A symmetric 4×4 quadric `[A b; bᵀ c]` (A 3×3 symmetric, stored as 6 numbers).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Quadric {
    a: [f64; 6], // xx, xy, xz, yy, yz, zz
    b: DVec3,
    c: f64,
}

impl Quadric {
    pub(super) fn plane(n: DVec3, d: f64, w: f64) -> Quadric {
        Quadric {
            a: [n.x * n.x * w, n.x * n.y * w, n.x * n.z * w, n.y * n.y * w, n.y * n.z * w, n.z * n.z * w],
            b: n * (d * w),
            c: d * d * w,
        }
    }
    pub(super) fn add(&self, o: &Quadric) -> Quadric {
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
    pub(super) fn eval(&self, p: DVec3) -> f64 {
        (p.dot(self.mul_a(p)) + 2.0 * self.b.dot(p) + self.c).max(0.0)
    }
    /// Minimizer of `Q(p) + λ |p − m|²` with a small λ (so a flat or ridge quadric, whose
    /// minimum is not unique, picks the point nearest the midpoint `m`).
    pub(super) fn minimize(&self, m: DVec3) -> Option<DVec3> {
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
pub(super) struct Cand {
    pub(super) cost: f64,
    pub(super) u: u32,
    pub(super) v: u32,
    pub(super) su: u32,
    pub(super) sv: u32,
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

/// Weight of the edge-length term of the collapse cost.
const EDGE_WEIGHT: f64 = 1e-3;

impl Simplifier {
    pub(super) fn fill_queue(&mut self) {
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

    pub(super) fn push_edge(&mut self, u: u32, v: u32) {
        let (u, v) = (u.min(v), u.max(v));
        let q = self.quad[u as usize].add(&self.quad[v as usize]);
        let (pu, pv) = (self.pos[u as usize], self.pos[v as usize]);
        let m = 0.5 * (pu + pv);
        // Plus a small length term (same units, length⁴) so that where the quadric error
        // is zero (flat regions) short edges go first and the triangles stay well shaped.
        let cost = q.minimize(m).map(|p| q.eval(p)).unwrap_or_else(|| q.eval(m)) + EDGE_WEIGHT * (pu - pv).length_squared().powi(2);
        self.heap.push(Cand { cost, u, v, su: self.stamp[u as usize], sv: self.stamp[v as usize] });
    }
}
