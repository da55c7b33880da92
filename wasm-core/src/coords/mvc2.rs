//! 2D mean value coordinates.
//!
//! `w_i = (tan(α_{i−1}/2) + tan(α_i/2)) / |v_i − x|`, normalized, where `α_i` is the signed
//! angle at x of the triangle `(x, v_i, v_{i+1})`; `tan(α/2)` is evaluated as
//! `(d_i × d_{i+1}) / (|d_i||d_{i+1}| + d_i·d_{i+1})` (Hormann & Floater 2006), which is
//! stable everywhere but on the edge itself, where the coordinates reduce to linear
//! interpolation. Defined outside the cage too. The result does not depend on the cage's
//! orientation.
//!
//! # References
//! M. S. Floater, *Mean value coordinates*, Computer Aided Geometric Design 20(1), 2003.
//! K. Hormann, M. S. Floater, *Mean value coordinates for arbitrary planar polygons*,
//! ACM Transactions on Graphics 25(4), 2006.

use glam::DVec2;

/// Writes the `V` mean value coordinates of `x` for the polygon `verts` (either orientation).
///
/// ```
/// use somigliana_core::coords::mvc2::mvc2_point;
/// use glam::DVec2;
/// let sq = [DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0), DVec2::new(0.0, 1.0)];
/// let mut w = [0.0; 4];
/// mvc2_point(&sq, DVec2::new(0.5, 0.0), &mut w); // on edge 0–1: linear interpolation
/// assert_eq!(w, [0.5, 0.5, 0.0, 0.0]);
/// ```
pub fn mvc2_point(verts: &[DVec2], x: DVec2, out: &mut [f64]) {
    let n = verts.len();
    assert_eq!(out.len(), n);
    out.fill(0.0);
    let mut scale: f64 = 0.0;
    for v in verts {
        scale = scale.max((*v - x).length());
    }
    let eps = 1e-14 * scale.max(f64::MIN_POSITIVE);
    // On a vertex or an edge: interpolate.
    for i in 0..n {
        let j = (i + 1) % n;
        let (di, dj) = (verts[i] - x, verts[j] - x);
        let (ri, rj) = (di.length(), dj.length());
        if ri <= eps {
            out[i] = 1.0;
            return;
        }
        if di.perp_dot(dj).abs() <= 1e-14 * ri * rj && di.dot(dj) < 0.0 {
            out[i] = rj / (ri + rj);
            out[j] = ri / (ri + rj);
            return;
        }
    }
    let mut tans = vec![0.0; n];
    for i in 0..n {
        let j = (i + 1) % n;
        let (di, dj) = (verts[i] - x, verts[j] - x);
        tans[i] = di.perp_dot(dj) / (di.length() * dj.length() + di.dot(dj));
    }
    let mut sum = 0.0;
    for i in 0..n {
        let prev = (i + n - 1) % n;
        let w = (tans[prev] + tans[i]) / (verts[i] - x).length();
        out[i] = w;
        sum += w;
    }
    for w in out.iter_mut() {
        *w /= sum;
    }
}
