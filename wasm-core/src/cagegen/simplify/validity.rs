//! The conditions a collapse (or a vertex move of [`Simplifier::shrink`]) must pass besides
//! intersection-freedom: the link condition, the shape of the changed faces, and the
//! occupancy.

use crate::cagegen::grid::Grid;
use super::Simplifier;
use crate::cage3::solid_angle;
use glam::DVec3;

/// Minimum quality `4√3 A / (l₁² + l₂² + l₃²)` (1 for an equilateral triangle) of a face
/// made by a collapse.
const MIN_QUALITY: f64 = 0.02;
/// A changed face's unit normal must keep at least this component along its old one.
const MIN_NORMAL_COS: f64 = 0.2;

impl Simplifier {
    /// The link condition (see the module documentation of `simplify`): the two faces on
    /// the edge `u v` when the collapse keeps the surface an edge-manifold of the same
    /// topology, else `None`.
    pub(super) fn link_condition(&self, u: usize, v: usize) -> Option<Vec<u32>> {
        // The two faces on the edge and their opposite vertices.
        let edge_faces: Vec<u32> =
            self.vfaces[u].iter().copied().filter(|&f| self.faces[f as usize].contains(&(v as u32))).collect();
        if edge_faces.len() != 2 {
            return None;
        }
        let opp: Vec<u32> = edge_faces
            .iter()
            .map(|&f| *self.faces[f as usize].iter().find(|&&w| w as usize != u && w as usize != v).unwrap())
            .collect();
        let nu = self.neighbours(u);
        let nv = self.neighbours(v);
        let common: Vec<u32> = nu.iter().copied().filter(|w| nv.contains(w)).collect();
        if common.len() != 2 || !common.contains(&opp[0]) || !common.contains(&opp[1]) || opp[0] == opp[1] {
            return None;
        }
        if nu.len() + nv.len() - 4 < 3 {
            return None;
        }
        Some(edge_faces)
    }

    #[allow(clippy::too_many_arguments)]
    pub(super) fn collapse_ok(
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
}
