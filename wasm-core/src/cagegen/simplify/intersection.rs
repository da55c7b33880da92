//! The self-intersection test of a collapse: no changed face meets another face.

use super::Simplifier;
use crate::intersect3::faces_intersect;
use glam::DVec3;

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
impl Simplifier {
    pub(super) fn no_intersection(&mut self, new_tris: &[[u32; 3]], changed: &[u32], edge_faces: &[u32]) -> bool {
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
}
