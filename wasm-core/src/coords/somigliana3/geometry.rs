//! The point-independent numbers of one triangle: its frame, edges and hat-function
//! gradients ([`FaceGeometry`]), the same in the lane type ([`Consts`]), and the per-point,
//! per-vertex offsets `r = v − x` ([`CornerR`]).

use crate::coords::lane2::Lane;
use glam::DVec3;

/// Point-independent geometry of one triangle: its frame `(e1, e2, n)`, its edges in that
/// frame and the gradients of its hat functions.
#[derive(Clone, Copy, Debug)]
pub struct FaceGeometry {
    p: [DVec3; 3],
    e1: DVec3,
    e2: DVec3,
    n: DVec3,
    inv_two_area: f64,
    two_area: f64,
    /// Edge `e` runs from corner `e+1` to corner `e+2` (opposite corner `e`):
    /// unit direction `(tx, ty)` in the frame, and length.
    t: [[f64; 2]; 3],
    len: [f64; 3],
}

impl FaceGeometry {
    /// Geometry of the triangle `(a, b, c)` (counter-clockwise seen from outside).
    pub fn new(a: DVec3, b: DVec3, c: DVec3) -> Self {
        let p = [a, b, c];
        let nn = (b - a).cross(c - a);
        let two_area = nn.length();
        let n = nn / two_area;
        // Edge 2 runs from a to b: it gives e1, and (1, 0) in the frame.
        let ab = b - a;
        let len2 = ab.length();
        let e1 = ab / len2;
        let e2 = n.cross(e1);
        let mut t = [[1.0, 0.0]; 3];
        let mut len = [0.0, 0.0, len2];
        for e in 0..2 {
            let d = p[(e + 2) % 3] - p[(e + 1) % 3];
            let l = d.length();
            len[e] = l;
            t[e] = [d.dot(e1) / l, d.dot(e2) / l];
        }
        FaceGeometry { p, e1, e2, n, inv_two_area: 1.0 / two_area, two_area, t, len }
    }

    /// Unit outward normal.
    pub fn normal(&self) -> DVec3 {
        self.n
    }
}

/// Symmetric 2×2 matrix stored as `[s11, s12, s22]`.
pub(super) type Sym2<T = f64> = [T; 3];

#[inline(always)]
pub(super) fn dot_t<T: Lane>(a: &[T; 3], b: &[T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// One face edge's constants for [`face_contribution_by`], as numbers of the lane type.
///
/// [`face_contribution_by`]: super::face::face_contribution_by
#[derive(Clone, Copy, Debug)]
pub(super) struct EdgeConsts<T> {
    /// Unit direction in the face frame, its in-plane outward normal `m = (t_y, −t_x)`, length.
    pub(super) t: [T; 2],
    pub(super) m: [T; 2],
    pub(super) len: T,
    /// `m mᵀ`, `sym(m tᵀ)`, `t tᵀ` as `[s11, s12, s22]`.
    pub(super) mm: Sym2<T>,
    pub(super) mt: Sym2<T>,
    pub(super) tt: Sym2<T>,
}

/// `r = v − x` from a cage vertex `v` to the point(s), and `|r|`: the same for every face at
/// the vertex, so computed once per point and vertex.
#[derive(Clone, Copy, Debug)]
pub(super) struct CornerR<T> {
    pub(super) r: [T; 3],
    pub(super) len: T,
}

impl<T: Lane> CornerR<T> {
    #[inline(always)]
    pub(super) fn new(v: [T; 3], x: [T; 3]) -> CornerR<T> {
        let r = [v[0] - x[0], v[1] - x[1], v[2] - x[2]];
        CornerR { r, len: dot_t(&r, &r).sqrt() }
    }
}

/// A face's point-independent numbers ([`FaceGeometry`] and what follows from it) in the
/// lane type: for [`F2`] each is already in both lanes, so the hot loop multiplies vectors
/// it loads instead of splatting scalars.
///
/// [`F2`]: crate::coords::lane2::F2
#[derive(Clone, Copy, Debug)]
pub(super) struct Consts<T> {
    pub(super) p: [[T; 3]; 3],
    pub(super) e1: [T; 3],
    pub(super) e2: [T; 3],
    pub(super) n: [T; 3],
    pub(super) two_area: T,
    pub(super) edge: [EdgeConsts<T>; 3],
    /// Per corner `j`: `k = len_j / 2A` and the hat function's gradient `(−t_y k, t_x k)`.
    pub(super) hat: [[T; 3]; 3],
}

impl<T: Lane> Consts<T> {
    pub(super) fn new(f: &FaceGeometry) -> Consts<T> {
        let v = |d: DVec3| [T::splat(d.x), T::splat(d.y), T::splat(d.z)];
        let sp = |a: [f64; 3]| a.map(T::splat);
        Consts {
            p: f.p.map(v),
            e1: v(f.e1),
            e2: v(f.e2),
            n: v(f.n),
            two_area: T::splat(f.two_area),
            edge: std::array::from_fn(|e| {
                let [tx, ty] = f.t[e];
                EdgeConsts {
                    t: [T::splat(tx), T::splat(ty)],
                    m: [T::splat(ty), T::splat(-tx)],
                    len: T::splat(f.len[e]),
                    mm: sp([ty * ty, -tx * ty, tx * tx]),
                    mt: sp([tx * ty, 0.5 * (ty * ty - tx * tx), -tx * ty]),
                    tt: sp([tx * tx, tx * ty, ty * ty]),
                }
            }),
            hat: std::array::from_fn(|j| {
                let k = f.len[j] * f.inv_two_area;
                let [tx, ty] = f.t[j];
                sp([k, -ty * k, tx * k])
            }),
        }
    }
}
