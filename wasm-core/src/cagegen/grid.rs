//! Occupancy on a regular grid: the cells a cage must keep out of.
//!
//! 1. *Core*: every cell whose box, grown by `ε = 0.01 h` (h the cell size), meets a mesh
//!    triangle (a conservative voxelization by the separating-axis test of Akenine-Möller,
//!    *Fast 3D triangle-box overlap testing*, JGT 6(1), 2001). Any point within `ε` of the
//!    mesh therefore lies in the interior of the union of core cells, so a surface that keeps
//!    out of them clears every mesh vertex by at least `ε`.
//! 2. *Dilation* by the offset: cells whose centre is within `k` cells (Euclidean) of a core
//!    cell.
//! 3. *Flood fill* of the outside from the grid border (the grid has empty padding) through
//!    the cells not yet occupied, 6-connected. Everything the fill does not reach is *solid*:
//!    the dilated core and whatever it encloses. Holes in the mesh narrower than the dilation
//!    are closed this way, and triangle soups or self-intersecting parts need no orientation
//!    (the occupancy route of Xian, Lin and Gao, *Automatic generation of coarse bounding
//!    cages from dense meshes*, 2012, and of Sacht et al., *Nested Cages*, 2015).

use glam::DVec3;

/// A regular grid of `n[0] × n[1] × n[2]` cells of size `h` from `origin`, with the solid
/// (non-outside) cells marked.
#[derive(Debug, Clone)]
pub struct Grid {
    pub origin: DVec3,
    pub h: f64,
    pub n: [usize; 3],
    /// Cells that meet the mesh (grown by `ε`).
    pub core: Vec<bool>,
    /// Cells the cage must keep out of: the dilated core and everything it encloses.
    pub solid: Vec<bool>,
    /// Bricks of `BRICK³` cells holding at least one solid cell (a coarse level that lets
    /// [`Grid::triangle_hits_solid`] skip empty space).
    bricks: Vec<bool>,
    nb: [usize; 3],
    /// One cell centre per connected part of the solid cells (26-connected), with the part's
    /// box.
    pub parts: Vec<(DVec3, DVec3, DVec3)>,
}

/// Brick edge in cells.
const BRICK: usize = 4;

impl Grid {
    /// A grid over the box `lo..hi` with cell size `h` and `pad` empty cells on every side.
    pub fn new(lo: DVec3, hi: DVec3, h: f64, pad: usize) -> Grid {
        let ext = hi - lo;
        let cells = |e: f64| (e / h).ceil().max(1.0) as usize + 2 * pad;
        let n = [cells(ext.x), cells(ext.y), cells(ext.z)];
        // Centre the mesh box in the grid.
        let size = DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64) * h;
        let origin = 0.5 * (lo + hi) - 0.5 * size;
        let total = n[0] * n[1] * n[2];
        Grid { origin, h, n, core: vec![false; total], solid: vec![false; total], bricks: Vec::new(), nb: [0; 3], parts: Vec::new() }
    }

    /// A grid of cells `factor` times larger, with `pad` more empty cells on every side, whose
    /// core is the cells holding any solid cell of this one (call [`Grid::fill`] on it next).
    pub fn coarsened(&self, factor: usize, pad: usize) -> Grid {
        let n = self.n.map(|k| k.div_ceil(factor) + 2 * pad);
        let hc = self.h * factor as f64;
        let mut g = Grid::new_raw(self.origin - DVec3::splat(pad as f64 * hc), hc, n);
        for z in 0..self.n[2] {
            for y in 0..self.n[1] {
                for x in 0..self.n[0] {
                    if self.solid[self.index(x, y, z)] {
                        let i = g.index(x / factor + pad, y / factor + pad, z / factor + pad);
                        g.core[i] = true;
                    }
                }
            }
        }
        g
    }

    fn new_raw(origin: DVec3, h: f64, n: [usize; 3]) -> Grid {
        let total = n[0] * n[1] * n[2];
        Grid { origin, h, n, core: vec![false; total], solid: vec![false; total], bricks: Vec::new(), nb: [0; 3], parts: Vec::new() }
    }

    /// Bricks and connected parts of the solid cells (after [`Grid::fill`]).
    pub fn index_solid(&mut self) {
        let [nx, ny, nz] = self.n;
        self.nb = self.n.map(|k| k.div_ceil(BRICK));
        self.bricks = vec![false; self.nb[0] * self.nb[1] * self.nb[2]];
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    if self.solid[self.index(x, y, z)] {
                        let b = x / BRICK + self.nb[0] * (y / BRICK + self.nb[1] * (z / BRICK));
                        self.bricks[b] = true;
                    }
                }
            }
        }
        let mut seen = vec![false; self.solid.len()];
        let mut stack = Vec::new();
        self.parts.clear();
        for start in 0..self.solid.len() {
            if !self.solid[start] || seen[start] {
                continue;
            }
            let (x, y, z) = (start % nx, (start / nx) % ny, start / (nx * ny));
            let rep = self.cell_lo(x, y, z) + DVec3::splat(0.5 * self.h);
            let (mut lo, mut hi) = ([x, y, z], [x, y, z]);
            seen[start] = true;
            stack.push(start);
            while let Some(i) = stack.pop() {
                let c = [i % nx, (i / nx) % ny, i / (nx * ny)];
                for k in 0..3 {
                    lo[k] = lo[k].min(c[k]);
                    hi[k] = hi[k].max(c[k]);
                }
                for dz in -1i64..=1 {
                    for dy in -1i64..=1 {
                        for dx in -1i64..=1 {
                            let (a, b, cc) = (c[0] as i64 + dx, c[1] as i64 + dy, c[2] as i64 + dz);
                            if a < 0 || b < 0 || cc < 0 || a >= nx as i64 || b >= ny as i64 || cc >= nz as i64 {
                                continue;
                            }
                            let j = self.index(a as usize, b as usize, cc as usize);
                            if self.solid[j] && !seen[j] {
                                seen[j] = true;
                                stack.push(j);
                            }
                        }
                    }
                }
            }
            let blo = self.cell_lo(lo[0], lo[1], lo[2]);
            let bhi = self.cell_lo(hi[0] + 1, hi[1] + 1, hi[2] + 1);
            self.parts.push((rep, blo, bhi));
        }
    }

    #[inline]
    pub fn index(&self, x: usize, y: usize, z: usize) -> usize {
        x + self.n[0] * (y + self.n[1] * z)
    }

    /// The cell range `[lo, hi]` (inclusive, clamped to the grid) that the box `a..b` covers.
    pub fn cell_range(&self, a: DVec3, b: DVec3) -> ([usize; 3], [usize; 3]) {
        let mut lo = [0usize; 3];
        let mut hi = [0usize; 3];
        for k in 0..3 {
            let fa = ((a[k] - self.origin[k]) / self.h).floor();
            let fb = ((b[k] - self.origin[k]) / self.h).floor();
            let max = (self.n[k] - 1) as f64;
            lo[k] = fa.clamp(0.0, max) as usize;
            hi[k] = fb.clamp(0.0, max) as usize;
        }
        (lo, hi)
    }

    /// Lower corner of cell `(x, y, z)`.
    #[inline]
    pub fn cell_lo(&self, x: usize, y: usize, z: usize) -> DVec3 {
        self.origin + DVec3::new(x as f64, y as f64, z as f64) * self.h
    }

    /// Marks the core cells of the triangles `tris[range]`.
    pub fn voxelize(&mut self, verts: &[DVec3], tris: &[[usize; 3]]) {
        let eps = 0.01 * self.h;
        let half = DVec3::splat(0.5 * self.h + eps);
        for t in tris {
            let (a, b, c) = (verts[t[0]], verts[t[1]], verts[t[2]]);
            let (lo, hi) = self.cell_range(a.min(b).min(c) - DVec3::splat(eps), a.max(b).max(c) + DVec3::splat(eps));
            for z in lo[2]..=hi[2] {
                for y in lo[1]..=hi[1] {
                    for x in lo[0]..=hi[0] {
                        let i = self.index(x, y, z);
                        if self.core[i] {
                            continue;
                        }
                        let centre = self.cell_lo(x, y, z) + DVec3::splat(0.5 * self.h);
                        if triangle_box_overlap(centre, half, [a, b, c]) {
                            self.core[i] = true;
                        }
                    }
                }
            }
        }
    }

    /// Dilates the core by `k` cells (Euclidean) and flood-fills the outside; sets `solid`.
    pub fn fill(&mut self, k: usize) {
        let [nx, ny, nz] = self.n;
        let mut occ = self.core.clone();
        if k > 0 {
            // Squared distance (in cells) from each cell centre to the nearest core cell centre,
            // by the separable transform of Felzenszwalb and Huttenlocher (*Distance transforms
            // of sampled functions*, Theory of Computing 8, 2012), one axis after the other.
            let mut d: Vec<f64> = self.core.iter().map(|&c| if c { 0.0 } else { 1e30 }).collect();
            let strides = [1, nx, nx * ny];
            for axis in 0..3 {
                let len = self.n[axis];
                let stride = strides[axis];
                let mut line = vec![0.0; len];
                let mut out = vec![0.0; len];
                let mut v = vec![0usize; len];
                let mut z = vec![0.0; len + 1];
                let others: Vec<usize> = (0..nx * ny * nz).filter(|&i| (i / stride) % len == 0).collect();
                for base in others {
                    for (j, l) in line.iter_mut().enumerate() {
                        *l = d[base + j * stride];
                    }
                    edt_1d(&line, &mut out, &mut v, &mut z);
                    for (j, o) in out.iter().enumerate() {
                        d[base + j * stride] = *o;
                    }
                }
            }
            let r2 = (k * k) as f64;
            for (o, di) in occ.iter_mut().zip(&d) {
                if *di <= r2 {
                    *o = true;
                }
            }
        }
        // Flood fill of the outside from every border cell that is free.
        let mut outside = vec![false; occ.len()];
        let mut stack = Vec::new();
        for z in 0..nz {
            for y in 0..ny {
                for x in 0..nx {
                    if x == 0 || y == 0 || z == 0 || x == nx - 1 || y == ny - 1 || z == nz - 1 {
                        let i = self.index(x, y, z);
                        if !occ[i] && !outside[i] {
                            outside[i] = true;
                            stack.push(i);
                        }
                    }
                }
            }
        }
        let (sy, sz) = (nx, nx * ny);
        while let Some(i) = stack.pop() {
            let x = i % nx;
            let y = (i / sy) % ny;
            let z = i / sz;
            let mut visit = |j: usize, stack: &mut Vec<usize>| {
                if !occ[j] && !outside[j] {
                    outside[j] = true;
                    stack.push(j);
                }
            };
            if x > 0 {
                visit(i - 1, &mut stack);
            }
            if x + 1 < nx {
                visit(i + 1, &mut stack);
            }
            if y > 0 {
                visit(i - sy, &mut stack);
            }
            if y + 1 < ny {
                visit(i + sy, &mut stack);
            }
            if z > 0 {
                visit(i - sz, &mut stack);
            }
            if z + 1 < nz {
                visit(i + sz, &mut stack);
            }
        }
        self.solid = outside.iter().map(|o| !o).collect();
    }

    /// Does the closed triangle meet a solid cell (closed box)? Needs [`Grid::index_solid`].
    pub fn triangle_hits_solid(&self, t: [DVec3; 3]) -> bool {
        let (lo, hi) = self.cell_range(t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
        let half = DVec3::splat(0.5 * self.h);
        let bh = DVec3::splat(0.5 * self.h * BRICK as f64);
        for bz in lo[2] / BRICK..=hi[2] / BRICK {
            for by in lo[1] / BRICK..=hi[1] / BRICK {
                for bx in lo[0] / BRICK..=hi[0] / BRICK {
                    if !self.bricks[bx + self.nb[0] * (by + self.nb[1] * bz)] {
                        continue;
                    }
                    let bc = self.cell_lo(bx * BRICK, by * BRICK, bz * BRICK) + bh;
                    if !triangle_box_overlap(bc, bh, t) {
                        continue;
                    }
                    for z in (bz * BRICK).max(lo[2])..=(bz * BRICK + BRICK - 1).min(hi[2]) {
                        for y in (by * BRICK).max(lo[1])..=(by * BRICK + BRICK - 1).min(hi[1]) {
                            for x in (bx * BRICK).max(lo[0])..=(bx * BRICK + BRICK - 1).min(hi[0]) {
                                if self.solid[self.index(x, y, z)]
                                    && triangle_box_overlap(self.cell_lo(x, y, z) + half, half, t)
                                {
                                    return true;
                                }
                            }
                        }
                    }
                }
            }
        }
        false
    }
}

/// The 1D squared distance transform `out[q] = min_p (q − p)² + f[p]` (lower envelope of
/// parabolas, Felzenszwalb–Huttenlocher).
fn edt_1d(f: &[f64], out: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    let mut k = 0usize;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        loop {
            let p = v[k];
            let s = ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            // z[0] = −∞, so k never drops below 0.
            if s <= z[k] {
                k -= 1;
                continue;
            }
            k += 1;
            v[k] = q;
            z[k] = s;
            z[k + 1] = f64::INFINITY;
            break;
        }
    }
    k = 0;
    for q in 0..n {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        out[q] = (q as f64 - p as f64).powi(2) + f[p];
    }
}

/// Separating-axis test of a closed triangle against the closed box `centre ± half`
/// (Akenine-Möller 2001: the box's 3 axes, the triangle's normal, and the 9 cross products
/// of box axes with triangle edges). Axes of zero length separate nothing and are skipped.
pub fn triangle_box_overlap(centre: DVec3, half: DVec3, t: [DVec3; 3]) -> bool {
    let v = [t[0] - centre, t[1] - centre, t[2] - centre];
    for k in 0..3 {
        let mn = v[0][k].min(v[1][k]).min(v[2][k]);
        let mx = v[0][k].max(v[1][k]).max(v[2][k]);
        if mn > half[k] || mx < -half[k] {
            return false;
        }
    }
    let e = [v[1] - v[0], v[2] - v[1], v[0] - v[2]];
    let axes = [DVec3::X, DVec3::Y, DVec3::Z];
    let sep = |a: DVec3| -> bool {
        if a == DVec3::ZERO {
            return false;
        }
        let p = [a.dot(v[0]), a.dot(v[1]), a.dot(v[2])];
        let r = half.x * a.x.abs() + half.y * a.y.abs() + half.z * a.z.abs();
        p[0].min(p[1]).min(p[2]) > r || p[0].max(p[1]).max(p[2]) < -r
    };
    for ed in &e {
        for ax in &axes {
            if sep(ax.cross(*ed)) {
                return false;
            }
        }
    }
    !sep(e[0].cross(e[1]))
}
