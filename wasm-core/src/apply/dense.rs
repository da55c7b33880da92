//! The general kernel: one dot product of each stored row with each of the `width`
//! coefficient columns of a [`Dense`] (16 f32 lanes through [`super::lanes`] where they
//! exist, three columns in one pass for rows of at most 1024 numbers); the `M` columns skip
//! the face numbers, which add nothing to `M`.

use super::{finish_point, lanes, OutScalar};
use crate::deform::step7::{Dense, PoseCoefficients};

/// Storage element type.
pub trait StoreScalar: Copy + Default + std::ops::Mul<Output = Self> + std::ops::Add<Output = Self> {
    fn to_f64(self) -> f64;
    /// Three columns in one pass where the type has a kernel for it (short rows only).
    #[inline(always)]
    fn dot3_fused(_row: &[Self], _coef_cm: &[Self], _n: usize, _width: usize, _acc: &mut [f64; 12]) -> bool {
        false
    }
    /// Dot product of two equally long slices (vectorized where the type allows).
    #[inline(always)]
    fn dot(x: &[Self], c: &[Self]) -> f64 {
        dot_unrolled(x, c)
    }
}

impl StoreScalar for f32 {
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn dot3_fused(row: &[f32], coef_cm: &[f32], n: usize, width: usize, acc: &mut [f64; 12]) -> bool {
        // One pass over short rows; long rows (large cages) are faster as three passes,
        // whose working set of one column stays in cache.
        if !lanes::ENABLED || width != 3 || n > 1024 {
            return false;
        }
        let (a, b, c) = lanes::dot3(row, &coef_cm[..n], &coef_cm[n..2 * n], &coef_cm[2 * n..3 * n]);
        acc[0] = a;
        acc[1] = b;
        acc[2] = c;
        true
    }
    #[inline(always)]
    fn dot(x: &[f32], c: &[f32]) -> f64 {
        if lanes::ENABLED {
            lanes::dot16(x, c)
        } else {
            dot_unrolled(x, c)
        }
    }
}

impl StoreScalar for f64 {
    fn to_f64(self) -> f64 {
        self
    }
}

const LANES: usize = 16;

/// Dot product with 16 independent accumulators, so that it vectorizes (SSE natively,
/// simd128 in wasm) without reassociating floating-point sums.
#[inline(always)]
fn dot_unrolled<S: StoreScalar>(x: &[S], c: &[S]) -> f64 {
    let (xs, xr) = x.as_chunks::<LANES>();
    let (cs, cr) = c[..x.len()].as_chunks::<LANES>();
    let mut acc = [S::default(); LANES];
    for (a, b) in xs.iter().zip(cs) {
        for k in 0..LANES {
            acc[k] = acc[k] + a[k] * b[k];
        }
    }
    let mut t = 0.0f64;
    for v in acc {
        t += v.to_f64();
    }
    for (a, b) in xr.iter().zip(cr) {
        t += (*a * *b).to_f64();
    }
    t
}

/// All `width` outputs of one point: one dot product of the row with each coefficient
/// column (the row stays in L1 between them). The `M` columns (after the first `dim`) read
/// only the first `m_len` numbers.
#[inline(always)]
fn point_outputs<S: StoreScalar>(row: &[S], coef_cm: &[S], n: usize, dense: &Dense, dim: usize, acc: &mut [f64; 12]) {
    if S::dot3_fused(row, coef_cm, n, dense.width, acc) {
        return;
    }
    for (w, a) in acc.iter_mut().enumerate().take(dense.width) {
        let len = if w < dim { n } else { dense.m_len };
        *a = S::dot(&row[..len], &coef_cm[w * n..w * n + len]);
    }
}

/// Deformed points of `data` (rows of `n` numbers) with the dense columns `coef_cm` of `dense`.
pub fn apply_rows<S: StoreScalar, O: OutScalar>(data: &[S], coef_cm: &[S], n: usize, dense: &Dense, pc: &PoseCoefficients, out: &mut [O]) {
    let d = pc.dim;
    let count = out.len() / d;
    let mut acc = [0.0f64; 12];
    for i in 0..count {
        let row = &data[i * n..(i + 1) * n];
        point_outputs(row, coef_cm, n, dense, d, &mut acc);
        finish_point(&acc[..dense.width], pc, &mut out[i * d..(i + 1) * d]);
    }
}