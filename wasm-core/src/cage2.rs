//! Validated 2D cages: one simple polygon.
//!
//! Conventions (docs/math.md#conventions): edges are `(v_k, v_{k+1 mod n})` in the input order; the cage is
//! used counter-clockwise. A clockwise input is not rewritten: the vertex indices stay those
//! of the input, and each edge is traversed backwards (`reoriented == true`), which is the
//! same as reading the loop backwards. The outward unit normal of an edge `a -> b` is
//! `(e.y, -e.x) / |e|` with `e = b - a`.

use crate::error::CageError;
use glam::DVec2;

/// A validated simple polygon, oriented counter-clockwise through [`Cage2::edge`].
#[derive(Debug, Clone)]
pub struct Cage2 {
    /// Vertex positions in input order.
    pub verts: Vec<DVec2>,
    /// `true` when the input was clockwise and every edge is traversed backwards.
    pub reoriented: bool,
    /// Length of the bounding box diagonal.
    pub diameter: f64,
}

/// Outward unit normal of the edge `a -> b` of a counter-clockwise polygon (zero for a
/// collapsed edge of a deformed cage, so that it contributes nothing instead of NaN).
#[inline]
pub fn edge_normal(a: DVec2, b: DVec2) -> DVec2 {
    let e = b - a;
    DVec2::new(e.y, -e.x).normalize_or_zero()
}

/// Twice the signed area of the polygon (positive when counter-clockwise).
pub fn twice_signed_area(v: &[DVec2]) -> f64 {
    let n = v.len();
    (0..n).map(|i| v[i].perp_dot(v[(i + 1) % n])).sum()
}

fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// Do the closed segments `p1p2` and `q1q2` intersect?
fn segments_intersect(p1: DVec2, p2: DVec2, q1: DVec2, q2: DVec2) -> bool {
    let d1 = orient(q1, q2, p1);
    let d2 = orient(q1, q2, p2);
    let d3 = orient(p1, p2, q1);
    let d4 = orient(p1, p2, q2);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |a: DVec2, b: DVec2, c: DVec2, d: f64| {
        d == 0.0
            && c.x >= a.x.min(b.x)
            && c.x <= a.x.max(b.x)
            && c.y >= a.y.min(b.y)
            && c.y <= a.y.max(b.y)
    };
    on(q1, q2, p1, d1) || on(q1, q2, p2, d2) || on(p1, p2, q1, d3) || on(p1, p2, q2, d4)
}

/// Reads a flat `[x0, y0, x1, y1, …]` array into points, checking length and finiteness.
pub fn read_points2(positions: &[f64]) -> Result<Vec<DVec2>, CageError> {
    if !positions.len().is_multiple_of(2) {
        return Err(CageError::BadLength { what: "2D cage positions", len: positions.len(), multiple: 2 });
    }
    let v: Vec<DVec2> = positions.chunks_exact(2).map(|c| DVec2::new(c[0], c[1])).collect();
    if let Some(i) = v.iter().position(|p| !p.is_finite()) {
        return Err(CageError::NonFinite { vertex: i });
    }
    Ok(v)
}

impl Cage2 {
    /// Validates a polygon given as flat `[x0, y0, x1, y1, …]`, in boundary order.
    ///
    /// Errors name the offending elements: fewer than 3 vertices, non-finite coordinates,
    /// zero-length edges, self-intersections. A clockwise polygon is accepted and marked
    /// `reoriented` (a warning for the caller to report).
    ///
    /// ```
    /// use somigliana_core::cage2::Cage2;
    /// let cw = Cage2::new(&[0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0]).unwrap();
    /// assert!(cw.reoriented);
    /// assert_eq!(cw.edge(0), (1, 0)); // traversed backwards
    /// let err = Cage2::new(&[0.0, 0.0, 1.0, 0.0]).unwrap_err();
    /// assert_eq!(err.code(), "too-few-vertices");
    /// ```
    pub fn new(positions: &[f64]) -> Result<Cage2, CageError> {
        let verts = read_points2(positions)?;
        let n = verts.len();
        if n < 3 {
            return Err(CageError::TooFewVertices { count: n, min: 3 });
        }
        let (mut lo, mut hi) = (verts[0], verts[0]);
        for p in &verts {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let diameter = (hi - lo).length();
        for i in 0..n {
            let j = (i + 1) % n;
            if (verts[j] - verts[i]).length() <= 1e-12 * diameter.max(f64::MIN_POSITIVE) {
                return Err(CageError::ZeroLengthEdge { a: i, b: j });
            }
        }
        // Self-intersection: every pair of non-adjacent edges must be disjoint, and
        // adjacent edges may share only their common vertex.
        for i in 0..n {
            let (a1, a2) = (verts[i], verts[(i + 1) % n]);
            for j in (i + 1)..n {
                let (b1, b2) = (verts[j], verts[(j + 1) % n]);
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                let hit = if adjacent {
                    // Shared vertex s; the edges overlap iff they are collinear and fold back.
                    let (s, p, q) = if j == i + 1 { (a2, a1, b2) } else { (a1, a2, b1) };
                    let (u, w) = (p - s, q - s);
                    n > 3 && u.perp_dot(w).abs() <= 1e-14 * u.length() * w.length() && u.dot(w) > 0.0
                        || n == 3 && u.perp_dot(w) == 0.0
                } else {
                    segments_intersect(a1, a2, b1, b2)
                };
                if hit {
                    return Err(CageError::SelfIntersection {
                        edge_a: (i, (i + 1) % n),
                        edge_b: (j, (j + 1) % n),
                    });
                }
            }
        }
        let reoriented = twice_signed_area(&verts) < 0.0;
        Ok(Cage2 { verts, reoriented, diameter })
    }

    /// Number of vertices (= number of edges).
    pub fn len(&self) -> usize {
        self.verts.len()
    }

    /// Always `false` for a validated cage.
    pub fn is_empty(&self) -> bool {
        self.verts.is_empty()
    }

    /// Vertex indices `(a, b)` of edge `k`, oriented counter-clockwise.
    #[inline]
    pub fn edge(&self, k: usize) -> (usize, usize) {
        let n = self.verts.len();
        if self.reoriented {
            ((k + 1) % n, k)
        } else {
            (k, (k + 1) % n)
        }
    }

    /// The two edges at vertex `i`: `(incoming, outgoing)` in counter-clockwise order.
    #[inline]
    pub fn vertex_edges(&self, i: usize) -> (usize, usize) {
        let n = self.verts.len();
        let prev = (i + n - 1) % n;
        if self.reoriented {
            (i, prev)
        } else {
            (prev, i)
        }
    }

    /// Edge lengths of the cage `v` (same connectivity).
    pub fn lengths_of(&self, v: &[DVec2]) -> Vec<f64> {
        (0..self.len()).map(|k| {
            let (a, b) = self.edge(k);
            (v[b] - v[a]).length()
        }).collect()
    }

    /// Outward unit normals of the cage `v` (same connectivity).
    pub fn normals_of(&self, v: &[DVec2]) -> Vec<DVec2> {
        (0..self.len()).map(|k| {
            let (a, b) = self.edge(k);
            edge_normal(v[a], v[b])
        }).collect()
    }

    /// Signed area of the cage `v` with this cage's orientation (positive for the rest cage).
    pub fn area_of(&self, v: &[DVec2]) -> f64 {
        let a = 0.5 * twice_signed_area(v);
        if self.reoriented {
            -a
        } else {
            a
        }
    }

    /// Winding number of the polygon around `x` (1 inside, 0 outside for a simple CCW polygon).
    pub fn winding_number(&self, x: DVec2) -> i32 {
        let n = self.len();
        let mut w = 0;
        for k in 0..n {
            let (ia, ib) = self.edge(k);
            let (a, b) = (self.verts[ia], self.verts[ib]);
            if a.y <= x.y {
                if b.y > x.y && orient(a, b, x) > 0.0 {
                    w += 1;
                }
            } else if b.y <= x.y && orient(a, b, x) < 0.0 {
                w -= 1;
            }
        }
        w
    }

    /// Distance from `x` to the polygon boundary.
    pub fn boundary_distance(&self, x: DVec2) -> f64 {
        let n = self.len();
        let mut best = f64::INFINITY;
        for k in 0..n {
            let (a, b) = (self.verts[k], self.verts[(k + 1) % n]);
            let e = b - a;
            let t = ((x - a).dot(e) / e.length_squared()).clamp(0.0, 1.0);
            best = best.min((a + e * t - x).length());
        }
        best
    }

    /// Is `x` strictly inside (not on the boundary, within `1e-12 ×` the diameter)?
    pub fn contains(&self, x: DVec2) -> bool {
        x.is_finite() && self.winding_number(x) != 0 && self.boundary_distance(x) > 1e-12 * self.diameter
    }

    /// Reads a deformed pose of this cage from flat `[x0, y0, …]`, checking count and finiteness.
    pub fn read_pose(&self, positions: &[f64]) -> Result<Vec<DVec2>, CageError> {
        let v = read_points2(positions)?;
        if v.len() != self.len() {
            return Err(CageError::VertexCountMismatch { expected: self.len(), got: v.len() });
        }
        Ok(v)
    }
}
