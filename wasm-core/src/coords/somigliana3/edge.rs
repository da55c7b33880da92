//! The integrals of one triangle edge (docs/math.md#edge-integrals) and where a face finds
//! them: computed, or read from the memo its edge's other face wrote for the same point.

use crate::coords::lane2::{log1p_nonneg, Lane};

/// The integrals of one edge `[l_p, l_q]`, `l_q = l_p + len`, with squared line distance
/// `d2` and endpoint distances `rp, rq`: `[E10, E30, E11, E31, E32]`
/// (`E_pk = ∫ l^k r^(−p) dl`). Each branch of the module documentation is formed with
/// selects (no cancellation in any) before its one division, so both lanes run the same
/// operations.
#[inline(always)]
pub(super) fn edge_integrals<T: Lane>(lp: T, lq: T, len: T, d2: T, rp: T, rq: T) -> [T; 5] {
    let zero = T::splat(0.0);
    let before = lp.ge(zero); // foot beyond P: r + l has no cancellation
    let after = lq.le(zero); // foot beyond Q: r − l has no cancellation
    let e11 = (lp + lq) * len / (rp + rq); // r_Q − r_P
    // Foot between the ends: E10 = log((r_Q + l_Q)(r_P − l_P)/D²), as log1p of a ratio of
    // sums of non-negative terms, `z = (l_Q r_P − l_P r_Q)/D²`.
    let cross = lq * rp - lp * rq;
    let rr = rp * rq;
    let (lp2, lq2) = (lp * lp, lq * lq);
    let mid_num = lp2 * lq2 + d2 * (lp2 + lq2) + (cross - lp * lq) * (rr + d2);
    let mid_den = d2 * (rr + d2);
    let out_num = T::select(before, e11 + len, -e11 + len);
    let out_den = T::select(before, rp + lp, rq - lq);
    let outer = T::or(before, after);
    let e10 = log1p_nonneg(T::select(outer, out_num, mid_num) / T::select(outer, out_den, mid_den));
    let zn = T::select(outer, (lp + lq) * len, cross);
    let zd = T::select(outer, lq * rp + lp * rq, d2);
    let inv_rr = T::splat(1.0) / rr;
    let e30 = zn / zd * inv_rr;
    let e31 = e11 * inv_rr;
    [e10, e30, e11, e31, e10 - d2 * e30]
}

/// Where a face finds the integrals `[E10, E30, E11, E31, E32]` of its edges
/// ([`edge_integrals`]), which the two faces of an edge share (`E11`, `E31`, odd in `l`,
/// change sign with the edge's direction).
pub(super) trait EdgeCache<T> {
    fn get(&mut self, e: usize) -> Option<[T; 5]>;
    fn put(&mut self, e: usize, v: [T; 5]);
}

pub(super) struct NoEdgeCache;

impl<T> EdgeCache<T> for NoEdgeCache {
    #[inline(always)]
    fn get(&mut self, _: usize) -> Option<[T; 5]> {
        None
    }
    #[inline(always)]
    fn put(&mut self, _: usize, _: [T; 5]) {}
}

/// The edges of one face in a point's memo of [`Prepared`]: the first face of an edge (in
/// face order) computes its integrals, the later one reads them.
///
/// [`Prepared`]: super::Prepared
pub(super) struct FaceEdges<'a, T> {
    pub(super) edges: &'a [FaceEdge; 3],
    pub(super) memo: &'a mut [[T; 5]],
}

impl<T: Lane> EdgeCache<T> for FaceEdges<'_, T> {
    #[inline(always)]
    fn get(&mut self, e: usize) -> Option<[T; 5]> {
        let FaceEdge { id, first, sign } = self.edges[e];
        (!first).then(|| {
            let [e10, e30, e11, e31, e32] = self.memo[id as usize];
            [e10, e30, e11 * sign, e31 * sign, e32]
        })
    }
    #[inline(always)]
    fn put(&mut self, e: usize, v: [T; 5]) {
        self.memo[self.edges[e].id as usize] = v;
    }
}

/// A face's edge: the undirected cage edge, whether this face comes first among its faces,
/// and `±1` as it runs along or against the edge's direction in that first face.
#[derive(Debug, Clone, Copy)]
pub(super) struct FaceEdge {
    pub(super) id: u32,
    pub(super) first: bool,
    pub(super) sign: f64,
}
