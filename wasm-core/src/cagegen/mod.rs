//! Automatic cages: a coarse closed triangle cage around any triangle mesh.
//!
//! The mesh may have holes, several components, non-manifold or self-intersecting parts;
//! only its triangles' positions matter. The result is closed, edge-manifold, outward (faces
//! counter-clockwise seen from outside, as [`crate::cage3`] stores them), free of
//! self-intersections, and every mesh vertex lies strictly inside it; it has about the
//! requested number of faces, keeps the handles of the mesh that are wider than a few
//! cells, and gives separate parts to components that lie apart.
//!
//! Stages, one module each:
//! 1. [`grid`]: occupancy on a grid sized from the target face count: conservative
//!    voxelization, dilation by the offset, flood fill of the outside;
//! 2. [`surface`]: the boundary of the occupied cells by marching tetrahedra on the Kuhn
//!    split of the cells (closed and edge-manifold by construction);
//! 3. [`simplify`]: quadric-error edge collapses down to the target face count, each
//!    accepted only if the surface stays manifold, unflipped, out of the occupied cells and
//!    free of intersections;
//! 4. [`check`]: [`crate::cage3::Cage3::new`] must accept the result, and every mesh vertex
//!    is shown strictly inside.
//!
//! The occupancy is (at least) twice as fine as the grid the surface is extracted on, and
//! the extracted surface starts a *gap* of one extraction cell out from it, so that the
//! simplification has room to cut corners. The gap also closes tunnels and joins parts
//! narrower than about twice its width: it grows (1, 2, 3, 4, 6, 8 cells) while the
//! extracted topology needs more faces than the target (8 per part, 20 more per handle), and
//! after an attempt whose simplification could not reach the target; the extraction cells
//! grow while the extracted surface is too large to simplify quickly. After the last
//! collapse the vertices are pulled in as far as the constraints allow.
//!
//! Deterministic: the same input gives the same cage bit for bit (no dependence on hash
//! order, no threads, ties broken by index). [`CageJob`] runs in slices, like
//! [`crate::precompute::Precompute`], so a caller can report progress and cancel;
//! [`generate_cage`] runs it in one go with an optional progress callback.
//!
//! # References
//! - L. Sacht, E. Vouga, A. Jacobson, *Nested Cages*, ACM TOG 34(6) (SIGGRAPH Asia), 2015.
//! - C. Xian, H. Lin, S. Gao, *Automatic generation of coarse bounding cages from dense
//!   meshes*, Shape Modeling International (SMI) 2012; Computers & Graphics 36(5).
//! - M. Garland, P. S. Heckbert, *Surface simplification using quadric error metrics*,
//!   SIGGRAPH 1997.
//! - W. E. Lorensen, H. E. Cline, *Marching cubes*, SIGGRAPH 1987; A. Doi, A. Koide,
//!   *An efficient method of triangulating equi-valued surfaces by using tetrahedral
//!   cells*, IEICE Trans. E74(1), 1991 (marching tetrahedra).
//! - T. Akenine-Möller, *Fast 3D triangle-box overlap testing*, JGT 6(1), 2001.

pub mod check;
pub mod grid;
pub mod simplify;
pub mod surface;

use glam::DVec3;
use grid::Grid;
use simplify::Simplifier;
use std::fmt;

/// Options of [`generate_cage`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CageOptions {
    /// Target face count, 20 … 5 000 (the result is within ±20 % of it where the mesh allows).
    pub faces: usize,
    /// Extra distance between mesh and cage, as a fraction of the mesh's bounding-box
    /// diagonal, 0 … 0.25 (0: as tight as the grid allows).
    pub offset: f64,
}

impl Default for CageOptions {
    fn default() -> Self {
        CageOptions { faces: 200, offset: 0.0 }
    }
}

/// What a generated cage is made of, for reports and benchmarks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CageStats {
    /// Extraction grid cells along the mesh's longest side (the occupancy grid is twice as fine).
    pub resolution: usize,
    /// Occupancy cell size.
    pub cell: f64,
    /// Dilation of the occupancy by the offset, in (fine) occupancy cells.
    pub dilation: usize,
    /// Gap between the occupancy and the extracted surface, in extraction cells (last attempt).
    pub gap: usize,
    /// Extraction cells are this many occupancy cells wide (last attempt).
    pub factor: usize,
    /// Faces of the extracted surface before simplification (last attempt).
    pub surface_faces: usize,
    /// Attempts made (the dilation grows after an attempt that cannot reach the target).
    pub attempts: usize,
}

/// A generated cage: flat xyz positions and flat outward triangles (0-based).
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedCage {
    pub positions: Vec<f64>,
    pub faces: Vec<u32>,
    pub stats: CageStats,
}

/// Why no cage could be made. Indices are 0-based.
#[derive(Debug, Clone, PartialEq)]
pub enum CageGenError {
    /// `positions` is not a multiple of 3 long, or `indices` not a multiple of 3.
    BadLength { what: &'static str, len: usize },
    /// A mesh vertex has a NaN or infinite coordinate.
    NonFinite { vertex: usize },
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange { face: usize, index: u32, vertex_count: usize },
    /// No triangles.
    EmptyMesh,
    /// All vertices of the triangles at one point.
    DegenerateMesh,
    /// An option out of its range.
    InvalidOption { name: &'static str, value: f64, range: &'static str },
    /// The caller cancelled.
    Cancelled,
    /// The result failed the final check (a bug: reported rather than returned).
    Failed { message: String },
}

impl CageGenError {
    /// Stable machine-readable code.
    pub fn code(&self) -> &'static str {
        match self {
            CageGenError::BadLength { .. } => "bad-length",
            CageGenError::NonFinite { .. } => "non-finite",
            CageGenError::IndexOutOfRange { .. } => "index-out-of-range",
            CageGenError::EmptyMesh => "empty-mesh",
            CageGenError::DegenerateMesh => "degenerate-mesh",
            CageGenError::InvalidOption { .. } => "invalid-parameter",
            CageGenError::Cancelled => "cancelled",
            CageGenError::Failed { .. } => "generation-failed",
        }
    }
}

impl fmt::Display for CageGenError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CageGenError::BadLength { what, len } => write!(f, "mesh {what} has length {len}, which is not a multiple of 3"),
            CageGenError::NonFinite { vertex } => write!(f, "mesh vertex {vertex} has a non-finite coordinate"),
            CageGenError::IndexOutOfRange { face, index, vertex_count } => {
                write!(f, "mesh triangle {face} refers to vertex {index}, but the mesh has {vertex_count} vertices")
            }
            CageGenError::EmptyMesh => write!(f, "the mesh has no triangles"),
            CageGenError::DegenerateMesh => write!(f, "the mesh's triangles all lie at one point"),
            CageGenError::InvalidOption { name, value, range } => {
                write!(f, "option {name} = {value} is out of range; expected {range}")
            }
            CageGenError::Cancelled => write!(f, "cage generation cancelled"),
            CageGenError::Failed { message } => write!(f, "cage generation failed: {message}"),
        }
    }
}

impl std::error::Error for CageGenError {}

/// Simplification attempts at most; each one starts the surface farther out ([`next_gap`]).
const MAX_ATTEMPTS: usize = 4;
/// The widest gap between occupancy and extracted surface, in extraction cells.
const MAX_GAP: usize = 8;

/// The gap of the next attempt: 1, 2, 3, 4, 6, 8.
fn next_gap(g: usize) -> usize {
    (g + (g / 2).max(1)).min(MAX_GAP)
}

/// The coarsest extraction cells, in occupancy cells.
const MAX_FACTOR: usize = 8;

/// The largest dilation, in occupancy cells.
const MAX_DILATION: usize = 12;
/// The occupancy grid is this many times finer than the grid the surface is extracted on,
/// so the simplified surface has room between its start and the occupied cells.
const FACTOR: usize = 2;

enum Stage {
    Voxelize { next: usize },
    Fill,
    Simplify(Box<Simplifier>),
    Check(Vec<f64>, Vec<u32>),
    Done(GeneratedCage),
    Taken,
}

/// An incremental cage generation: call [`CageJob::step`] until it returns `true`,
/// reporting [`CageJob::progress`] or cancelling in between, then [`CageJob::finish`].
pub struct CageJob {
    verts: Vec<DVec3>,
    tris: Vec<[usize; 3]>,
    target: usize,
    diag: f64,
    /// The fine occupancy the cage keeps out of.
    grid: Grid,
    resolution: usize,
    /// Dilation of the occupancy (fine cells), from the offset.
    dilation: usize,
    /// Extraction cells are this many occupancy cells wide.
    factor: usize,
    /// Gap (coarse cells) between the occupancy and the extracted surface.
    gap: usize,
    attempts: usize,
    surface_faces: usize,
    stage: Stage,
    error: Option<CageGenError>,
}

impl CageJob {
    /// Validates the mesh (flat xyz `positions`, flat triangle `indices`) and the options.
    pub fn new(positions: &[f64], indices: &[u32], options: CageOptions) -> Result<CageJob, CageGenError> {
        if !positions.len().is_multiple_of(3) {
            return Err(CageGenError::BadLength { what: "positions", len: positions.len() });
        }
        if !indices.len().is_multiple_of(3) {
            return Err(CageGenError::BadLength { what: "indices", len: indices.len() });
        }
        if !(20..=5000).contains(&options.faces) {
            return Err(CageGenError::InvalidOption { name: "faces", value: options.faces as f64, range: "20 … 5000" });
        }
        if !(options.offset.is_finite() && (0.0..=0.25).contains(&options.offset)) {
            return Err(CageGenError::InvalidOption { name: "offset", value: options.offset, range: "0 … 0.25" });
        }
        let verts: Vec<DVec3> = positions.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
        if let Some(i) = verts.iter().position(|p| !p.is_finite()) {
            return Err(CageGenError::NonFinite { vertex: i });
        }
        let nv = verts.len();
        let mut tris = Vec::with_capacity(indices.len() / 3);
        for (k, t) in indices.chunks_exact(3).enumerate() {
            if let Some(&i) = t.iter().find(|&&i| i as usize >= nv) {
                return Err(CageGenError::IndexOutOfRange { face: k, index: i, vertex_count: nv });
            }
            tris.push([t[0] as usize, t[1] as usize, t[2] as usize]);
        }
        if tris.is_empty() {
            return Err(CageGenError::EmptyMesh);
        }
        // The box of the vertices that triangles use (stray vertices do not count).
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for t in &tris {
            for &i in t {
                lo = lo.min(verts[i]);
                hi = hi.max(verts[i]);
            }
        }
        let ext = hi - lo;
        let diag = ext.length();
        let longest = ext.max_element();
        if longest.is_nan() || longest <= 0.0 || !diag.is_finite() {
            return Err(CageGenError::DegenerateMesh);
        }
        let resolution = resolution_for(options.faces);
        // A large offset needs no fine cells (it rounds the cage anyway): the occupancy cells
        // grow so that the dilation stays within MAX_DILATION cells, which bounds the grid.
        let h = (longest / (resolution * FACTOR) as f64).max(options.offset * diag / MAX_DILATION as f64);
        let dilation = (options.offset * diag / h).round() as usize;
        // A large offset rounds the cage anyway: extract on cells of about a third of it, so
        // the surface to simplify does not grow with the offset.
        let factor = FACTOR.max(dilation / 3).min(MAX_FACTOR);
        let grid = Grid::new(lo, hi, h, dilation + 3);
        Ok(CageJob {
            verts,
            tris,
            target: options.faces,
            diag,
            grid,
            resolution,
            dilation,
            factor,
            gap: 1,
            attempts: 0,
            surface_faces: 0,
            stage: Stage::Voxelize { next: 0 },
            error: None,
        })
    }

    /// Runs a slice of about `budget` units of work (triangles voxelized, collapses tried);
    /// returns `true` when the cage is ready (or the job failed: see [`CageJob::finish`]).
    pub fn step(&mut self, budget: usize) -> bool {
        let budget = budget.max(1);
        match &mut self.stage {
            Stage::Voxelize { next } => {
                let end = (*next + budget).min(self.tris.len());
                let range = *next..end;
                self.grid.voxelize(&self.verts, &self.tris[range]);
                *next = end;
                if end == self.tris.len() {
                    self.stage = Stage::Fill;
                }
            }
            Stage::Fill => {
                self.attempts += 1;
                if self.attempts == 1 {
                    self.grid.fill(self.dilation);
                    self.grid.index_solid();
                }
                // Handles and parts narrower than the gap close; where the topology left
                // cannot be simplified to the target at all, widen the gap before simplifying.
                // A surface too large to simplify in good time (a large target on a bulky
                // mesh) is extracted on coarser cells.
                let budget = (80 * self.target).max(100_000);
                let mut s;
                loop {
                    let mut coarse = self.grid.coarsened(self.factor, self.gap + 2);
                    coarse.fill(self.gap);
                    s = surface::extract(&coarse);
                    if s.faces.len() > budget && self.factor < MAX_FACTOR {
                        self.factor += 1;
                    } else if self.gap < MAX_GAP && surface::min_faces(&s) as f64 > self.target as f64 {
                        self.gap = next_gap(self.gap);
                    } else {
                        break;
                    }
                }
                self.surface_faces = s.faces.len();
                self.stage = Stage::Simplify(Box::new(Simplifier::new(s.verts, s.faces, &self.grid, self.target, self.diag)));
            }
            Stage::Simplify(simp) => {
                simp.run(&self.grid, budget);
                if simp.done {
                    let reached = simp.live_faces as f64 <= 1.2 * self.target as f64;
                    if !reached && self.attempts < MAX_ATTEMPTS && self.gap < MAX_GAP {
                        self.gap = next_gap(self.gap);
                        self.stage = Stage::Fill;
                    } else {
                        simp.shrink(&self.grid, self.factor as f64 * self.grid.h, 3);
                        let (v, f) = simp.compact();
                        let positions: Vec<f64> = v.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
                        let faces: Vec<u32> = f.iter().flat_map(|t| *t).collect();
                        self.stage = Stage::Check(positions, faces);
                    }
                }
            }
            Stage::Check(positions, faces) => {
                let (positions, faces) = (std::mem::take(positions), std::mem::take(faces));
                let mut used = vec![false; self.verts.len()];
                for t in &self.tris {
                    for &i in t {
                        used[i] = true;
                    }
                }
                let mesh: Vec<DVec3> = self.verts.iter().zip(&used).filter(|(_, u)| **u).map(|(p, _)| *p).collect();
                match check::check(&self.grid, &positions, &faces, &mesh) {
                    Ok(()) => {
                        let stats = CageStats {
                            resolution: self.resolution,
                            cell: self.grid.h,
                            dilation: self.dilation,
                            gap: self.gap,
                            factor: self.factor,
                            surface_faces: self.surface_faces,
                            attempts: self.attempts,
                        };
                        self.stage = Stage::Done(GeneratedCage { positions, faces, stats });
                    }
                    Err(e) => {
                        self.error = Some(e);
                        self.stage = Stage::Taken;
                    }
                }
            }
            Stage::Done(_) | Stage::Taken => {}
        }
        matches!(self.stage, Stage::Done(_) | Stage::Taken)
    }

    /// Fraction of the work done, in `[0, 1]`, never decreasing (voxelization 0–0.1,
    /// simplification 0.1–0.95 with each retry in the upper half of what is left, final
    /// check 0.95–1).
    pub fn progress(&self) -> f64 {
        match &self.stage {
            Stage::Voxelize { next } => 0.1 * *next as f64 / self.tris.len() as f64,
            // Before attempt `attempts + 1`.
            Stage::Fill => 0.1 + 0.85 * (1.0 - 0.5f64.powi(self.attempts as i32)),
            Stage::Simplify(s) => {
                let span = (s.initial_faces.saturating_sub(s.target)).max(1) as f64;
                let done = (s.initial_faces.saturating_sub(s.live_faces)) as f64;
                // Attempt a covers [1 − 2^(1−a), 1 − 2^−a] of the band, so a retry never
                // reports less than the attempt before it.
                let a = self.attempts.max(1) as i32;
                let start = 1.0 - 0.5f64.powi(a - 1);
                0.1 + 0.85 * (start + 0.5f64.powi(a) * (done / span).min(1.0))
            }
            Stage::Check(..) => 0.95,
            Stage::Done(_) | Stage::Taken => 1.0,
        }
    }

    /// The name of the current stage: `"occupancy"`, `"surface"`, `"simplify"`, `"check"`
    /// or `"done"`.
    pub fn stage(&self) -> &'static str {
        match self.stage {
            Stage::Voxelize { .. } => "occupancy",
            Stage::Fill => "surface",
            Stage::Simplify(_) => "simplify",
            Stage::Check(..) => "check",
            Stage::Done(_) | Stage::Taken => "done",
        }
    }

    /// The cage, once [`CageJob::step`] returned `true`.
    pub fn finish(mut self) -> Result<GeneratedCage, CageGenError> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        match std::mem::replace(&mut self.stage, Stage::Taken) {
            Stage::Done(c) => Ok(c),
            _ => Err(CageGenError::Failed { message: "finish called before the last step".into() }),
        }
    }
}

/// Grid cells along the mesh's longest side for a target face count: a cage of `F` faces
/// resolves features of about `1/√F` of its size, and the grid is a few times finer.
pub fn resolution_for(faces: usize) -> usize {
    ((5.0 * (faces as f64).sqrt()).round() as usize).clamp(40, 112)
}

/// Generates a cage in one go; `progress(fraction)` is called between slices, and
/// returning `false` cancels with [`CageGenError::Cancelled`].
///
/// ```
/// use somigliana_core::cagegen::{generate_cage, CageOptions};
/// // An octahedron: its cage has about 40 faces and holds every vertex.
/// let pos = [1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0];
/// let tri = [0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5];
/// let cage = generate_cage(&pos, &tri, CageOptions { faces: 40, offset: 0.0 }, None).unwrap();
/// let n = cage.faces.len() / 3;
/// assert!((32..=48).contains(&n), "{n} faces");
/// let c = somigliana_core::cage3::Cage3::new(&cage.positions, &cage.faces).unwrap();
/// assert!(pos.chunks(3).all(|p| c.contains(glam::DVec3::new(p[0], p[1], p[2]))));
/// ```
pub fn generate_cage(
    positions: &[f64],
    indices: &[u32],
    options: CageOptions,
    mut progress: Option<&mut dyn FnMut(f64) -> bool>,
) -> Result<GeneratedCage, CageGenError> {
    let mut job = CageJob::new(positions, indices, options)?;
    loop {
        let done = job.step(2048);
        if let Some(cb) = progress.as_mut() {
            if !cb(job.progress()) && !done {
                return Err(CageGenError::Cancelled);
            }
        }
        if done {
            return job.finish();
        }
    }
}
