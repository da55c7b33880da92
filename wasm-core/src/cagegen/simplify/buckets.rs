//! The uniform bucket grid over the face boxes that gives the candidates of the
//! self-intersection test, and its upkeep as faces move.

use super::Simplifier;
use glam::DVec3;

/// Uniform buckets over face boxes (each face is listed in every bucket its box touches).
pub(super) struct Buckets {
    pub(super) origin: DVec3,
    pub(super) size: f64,
    pub(super) n: [usize; 3],
    pub(super) lists: Vec<Vec<u32>>,
}

impl Buckets {
    pub(super) fn range(&self, a: DVec3, b: DVec3) -> ([usize; 3], [usize; 3]) {
        let mut lo = [0; 3];
        let mut hi = [0; 3];
        for k in 0..3 {
            let max = (self.n[k] - 1) as f64;
            lo[k] = ((a[k] - self.origin[k]) / self.size).floor().clamp(0.0, max) as usize;
            hi[k] = ((b[k] - self.origin[k]) / self.size).floor().clamp(0.0, max) as usize;
        }
        (lo, hi)
    }
    pub(super) fn each(&self, r: ([usize; 3], [usize; 3]), mut f: impl FnMut(usize)) {
        for z in r.0[2]..=r.1[2] {
            for y in r.0[1]..=r.1[1] {
                for x in r.0[0]..=r.1[0] {
                    f(x + self.n[0] * (y + self.n[1] * z));
                }
            }
        }
    }
}

impl Simplifier {
    /// Sizes the buckets to the faces (edge about 2.5 mean face edges, at most 96 per axis)
    /// and lists every live face again. Called at the start and whenever the face count
    /// has halved, so a query meets a few dozen faces whatever their size.
    pub(super) fn rebuild_buckets(&mut self) {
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

    pub(super) fn bucket_insert(&mut self, f: usize) {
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

    pub(super) fn bucket_remove(&mut self, f: usize) {
        let mut ids = Vec::new();
        self.buckets.each(self.face_bucket[f], |b| ids.push(b));
        for b in ids {
            let l = &mut self.buckets.lists[b];
            if let Some(i) = l.iter().position(|&g| g as usize == f) {
                l.swap_remove(i);
            }
        }
    }
}
