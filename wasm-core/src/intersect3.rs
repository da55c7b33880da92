//! Self-intersection of a triangle cage (docs/math.md#conventions): which pairs of faces
//! cross, touch or fold onto each other.
//!
//! A cage bounds a domain only if its faces meet nowhere but along the edges and at the
//! vertices they share. Three cases, by what the two faces share:
//! - nothing: any contact is an intersection (crossing, or touching within the tolerance);
//! - one vertex `p`: their planes meet in a line through `p`, and the faces overlap beyond `p`
//!   exactly when the edge of one opposite `p` meets the other face (if the common segment
//!   from `p` ends on an edge, that edge is an opposite edge of one face and the end point
//!   lies in the other face). The same holds when the faces are coplanar;
//! - one edge: non-coplanar faces meet only along it; they overlap when they are folded onto
//!   each other (coplanar, apexes on the same side of the edge).
//!
//! Candidates come from a sweep over the faces' bounding boxes sorted along the cage's
//! longest axis (sort and sweep), so only faces whose boxes overlap are tested; a cage's
//! faces are small next to the cage, so this is close to `O(F log F)`.
//!
//! Written here rather than taken from a crate: the project needs tolerances relative to the
//! cage's size and the shared-vertex/shared-edge rules above, which general triangle-triangle
//! tests (exact predicates or Möller's test) do not provide, and no dependency is added to the
//! math crate.

use glam::DVec3;

/// Faces that intersect, as `(f, g)` with `f < g`, in the order found (at most `max` of them),
/// and the total number of intersecting pairs. `tol` is the touching distance (absolute).
pub fn face_intersections(verts: &[DVec3], faces: &[[usize; 3]], tol: f64, max: usize) -> (Vec<(usize, usize)>, usize) {
    let nf = faces.len();
    if nf == 0 {
        return (Vec::new(), 0);
    }
    let boxes: Vec<(DVec3, DVec3)> = faces
        .iter()
        .map(|f| {
            let (a, b, c) = (verts[f[0]], verts[f[1]], verts[f[2]]);
            (a.min(b).min(c) - DVec3::splat(tol), a.max(b).max(c) + DVec3::splat(tol))
        })
        .collect();
    let (mut lo, mut hi) = boxes[0];
    for b in &boxes {
        lo = lo.min(b.0);
        hi = hi.max(b.1);
    }
    let ext = hi - lo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mut order: Vec<usize> = (0..nf).collect();
    order.sort_by(|&a, &b| boxes[a].0[axis].total_cmp(&boxes[b].0[axis]).then(a.cmp(&b)));

    let mut pairs = Vec::new();
    let mut count = 0usize;
    for (i, &f) in order.iter().enumerate() {
        let (flo, fhi) = boxes[f];
        for &g in &order[i + 1..] {
            let (glo, ghi) = boxes[g];
            if glo[axis] > fhi[axis] {
                break;
            }
            if glo.cmple(fhi).all() && flo.cmple(ghi).all() && faces_intersect(verts, faces[f], faces[g], tol) {
                count += 1;
                if pairs.len() < max {
                    pairs.push((f.min(g), f.max(g)));
                }
            }
        }
    }
    pairs.sort_unstable();
    (pairs, count)
}

/// Do faces `f` and `g` meet other than along what they share (see the module docs)?
pub fn faces_intersect(verts: &[DVec3], f: [usize; 3], g: [usize; 3], tol: f64) -> bool {
    let shared: Vec<(usize, usize)> =
        (0..3).flat_map(|i| (0..3).map(move |j| (i, j))).filter(|&(i, j)| f[i] == g[j]).collect();
    let tri = |t: [usize; 3]| [verts[t[0]], verts[t[1]], verts[t[2]]];
    let (tf, tg) = (tri(f), tri(g));
    match shared.len() {
        0 => triangles_meet(tf, tg, tol),
        1 => {
            // The edges opposite the shared vertex.
            let (i, j) = shared[0];
            let ef = [tf[(i + 1) % 3], tf[(i + 2) % 3]];
            let eg = [tg[(j + 1) % 3], tg[(j + 2) % 3]];
            segment_meets_triangle(ef, tg, tol) || segment_meets_triangle(eg, tf, tol)
        }
        2 => {
            let (i0, j0) = shared[0];
            let (i1, _) = shared[1];
            let p = tf[i0];
            let q = tf[i1];
            let a = tf[3 - i0 - i1];
            let b = tg[3 - j0 - shared[1].1];
            folded(p, q, a, b, tol)
        }
        // The same three vertices: the same face twice.
        _ => true,
    }
}

/// Faces `(p, q, a)` and `(q, p, b)` sharing the edge `p q` lie folded onto each other: `b` in
/// the plane of the first face (within `tol`) on the same side of the edge as `a`.
fn folded(p: DVec3, q: DVec3, a: DVec3, b: DVec3, tol: f64) -> bool {
    let e = (q - p).normalize();
    let ua = (a - p) - e * e.dot(a - p);
    let ub = (b - p) - e * e.dot(b - p);
    let n = e.cross(ua).normalize();
    n.dot(b - p).abs() <= tol && ua.dot(ub) > 0.0
}

/// Two triangles cross or come within `tol` of each other.
fn triangles_meet(a: [DVec3; 3], b: [DVec3; 3], tol: f64) -> bool {
    (0..3).any(|k| segment_meets_triangle([a[k], a[(k + 1) % 3]], b, tol) || segment_meets_triangle([b[k], b[(k + 1) % 3]], a, tol))
}

/// A segment crosses a triangle or comes within `tol` of it. Every contact of two triangles
/// involves an edge of one of them, so this decides [`triangles_meet`].
fn segment_meets_triangle(s: [DVec3; 2], t: [DVec3; 3], tol: f64) -> bool {
    let n = (t[1] - t[0]).cross(t[2] - t[0]);
    let len = n.length();
    if len == 0.0 {
        return false;
    }
    let n = n / len;
    let (d0, d1) = (n.dot(s[0] - t[0]), n.dot(s[1] - t[0]));
    if d0 * d1 < 0.0 {
        // The segment crosses the plane at one point: inside the triangle?
        let x = s[0] + (s[1] - s[0]) * (d0 / (d0 - d1));
        if point_triangle_distance(x, t) <= tol {
            return true;
        }
    }
    // No crossing (or the crossing point is outside): the closest approach is at an end
    // point against the face, or between the segment and an edge of the triangle.
    point_triangle_distance(s[0], t) <= tol
        || point_triangle_distance(s[1], t) <= tol
        || (0..3).any(|k| segment_segment_distance(s, [t[k], t[(k + 1) % 3]]) <= tol)
}

/// Distance from `p` to the triangle `t` (Ericson, *Real-Time Collision Detection*, 5.1.5).
pub fn point_triangle_distance(p: DVec3, t: [DVec3; 3]) -> f64 {
    let [a, b, c] = t;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (p - a).length();
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (p - b).length();
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (p - (a + ab * v)).length();
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (p - c).length();
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (p - (a + ac * w)).length();
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (p - (b + (c - b) * w)).length();
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    (p - (a + ab * v + ac * w)).length()
}

/// Distance between two segments (Ericson, 5.1.9).
pub fn segment_segment_distance(s: [DVec3; 2], t: [DVec3; 2]) -> f64 {
    let (d1, d2) = (s[1] - s[0], t[1] - t[0]);
    let r = s[0] - t[0];
    let (a, e, f) = (d1.length_squared(), d2.length_squared(), d2.dot(r));
    let (sp, tp);
    if a <= f64::MIN_POSITIVE && e <= f64::MIN_POSITIVE {
        return r.length();
    }
    if a <= f64::MIN_POSITIVE {
        sp = 0.0;
        tp = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(r);
        if e <= f64::MIN_POSITIVE {
            tp = 0.0;
            sp = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 0.0 { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            sp = s0;
            tp = t0;
        }
    }
    ((s[0] + d1 * sp) - (t[0] + d2 * tp)).length()
}
