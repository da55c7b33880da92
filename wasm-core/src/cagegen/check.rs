//! The final check of a generated cage.
//!
//! 1. [`Cage3::new`] accepts it: closed, edge-manifold, consistently oriented, no face
//!    crossing, touching or folding onto another (the validator of [`crate::intersect3`]);
//!    and it is outward (not reoriented).
//! 2. No face meets a solid cell of the occupancy.
//! 3. One cell centre of every connected part of the solid cells (26-connected: closed cells
//!    that share a corner touch) is inside the cage by its winding number.
//! 4. Every mesh vertex lies in a solid cell.
//!
//! By 2, each connected part of the closed solid region lies entirely inside or entirely
//! outside the cage; by 3 it is inside; the mesh vertices lie in it (4) at least `0.01 h`
//! from the cage (the core cells are grown by that much, see [`super::grid`]), so every
//! mesh vertex is strictly inside. This avoids `O(V·F)` winding numbers for the mesh
//! vertices; where that product is small, they are also checked one by one
//! ([`Cage3::contains`]).

use super::grid::Grid;
use super::CageGenError;
use crate::cage3::Cage3;
use glam::DVec3;

/// Checks the cage `positions`/`faces` against the grid and the mesh vertices.
pub fn check(grid: &Grid, positions: &[f64], faces: &[u32], mesh: &[DVec3]) -> Result<(), CageGenError> {
    let fail = |m: String| Err(CageGenError::Failed { message: m });
    let cage = match Cage3::new(positions, faces) {
        Ok(c) => c,
        Err(e) => return fail(format!("the generated cage is not valid: {e}")),
    };
    if cage.reoriented {
        return fail("the generated cage is inside-out".into());
    }
    for (k, f) in cage.faces.iter().enumerate() {
        if grid.triangle_hits_solid([cage.verts[f[0]], cage.verts[f[1]], cage.verts[f[2]]]) {
            return fail(format!("cage face {k} enters the occupied cells"));
        }
    }
    for (k, &(rep, _, _)) in grid.parts.iter().enumerate() {
        if cage.winding_number(rep) <= 0.5 {
            return fail(format!("part {k} of the occupied region (around {rep}) is outside the cage"));
        }
    }
    for (i, p) in mesh.iter().enumerate() {
        let (lo, _) = grid.cell_range(*p, *p);
        if !grid.solid[grid.index(lo[0], lo[1], lo[2])] {
            return fail(format!("mesh vertex {i} is not in an occupied cell"));
        }
    }
    if mesh.len() * cage.faces.len() <= 2_000_000 {
        if let Some(i) = mesh.iter().position(|p| !cage.contains(*p)) {
            return fail(format!("mesh vertex {i} is not strictly inside the cage"));
        }
    }
    Ok(())
}
