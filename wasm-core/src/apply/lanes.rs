//! Explicit 4-lane f32 vectors: simd128 in wasm, SSE2 on x86-64 (both always present for
//! the builds we ship), with a scalar fallback elsewhere, so that the kernels of
//! [`super::somigliana3`] and the f32 dot products vectorize predictably.

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod imp {
    use core::arch::wasm32::*;
    pub type V = v128;
    pub const ENABLED: bool = true;
    #[inline(always)]
    pub fn zero() -> V {
        f32x4_splat(0.0)
    }
    /// # Safety
    /// `p` must point to 4 readable f32.
    #[inline(always)]
    pub unsafe fn load(p: *const f32) -> V {
        v128_load(p as *const v128)
    }
    #[inline(always)]
    pub fn madd(acc: V, a: V, b: V) -> V {
        f32x4_add(acc, f32x4_mul(a, b))
    }
    #[inline(always)]
    pub fn add(a: V, b: V) -> V {
        f32x4_add(a, b)
    }
    #[inline(always)]
    pub fn sub(a: V, b: V) -> V {
        f32x4_sub(a, b)
    }
    #[inline(always)]
    pub fn mul(a: V, b: V) -> V {
        f32x4_mul(a, b)
    }
    #[inline(always)]
    pub fn hsum(v: V) -> f64 {
        (f32x4_extract_lane::<0>(v) as f64 + f32x4_extract_lane::<1>(v) as f64)
            + (f32x4_extract_lane::<2>(v) as f64 + f32x4_extract_lane::<3>(v) as f64)
    }
}
#[cfg(target_arch = "x86_64")]
mod imp {
    use core::arch::x86_64::*;
    pub type V = __m128;
    pub const ENABLED: bool = true;
    #[inline(always)]
    pub fn zero() -> V {
        unsafe { _mm_setzero_ps() }
    }
    /// # Safety
    /// `p` must point to 4 readable f32.
    #[inline(always)]
    pub unsafe fn load(p: *const f32) -> V {
        _mm_loadu_ps(p)
    }
    #[inline(always)]
    pub fn madd(acc: V, a: V, b: V) -> V {
        unsafe { _mm_add_ps(acc, _mm_mul_ps(a, b)) }
    }
    #[inline(always)]
    pub fn add(a: V, b: V) -> V {
        unsafe { _mm_add_ps(a, b) }
    }
    #[inline(always)]
    pub fn sub(a: V, b: V) -> V {
        unsafe { _mm_sub_ps(a, b) }
    }
    #[inline(always)]
    pub fn mul(a: V, b: V) -> V {
        unsafe { _mm_mul_ps(a, b) }
    }
    #[inline(always)]
    pub fn hsum(v: V) -> f64 {
        let mut a = [0f32; 4];
        unsafe { _mm_storeu_ps(a.as_mut_ptr(), v) };
        (a[0] as f64 + a[1] as f64) + (a[2] as f64 + a[3] as f64)
    }
}
#[cfg(not(any(all(target_arch = "wasm32", target_feature = "simd128"), target_arch = "x86_64")))]
mod imp {
    pub type V = [f32; 4];
    pub const ENABLED: bool = false;
    pub fn zero() -> V {
        [0.0; 4]
    }
    pub unsafe fn load(p: *const f32) -> V {
        [*p, *p.add(1), *p.add(2), *p.add(3)]
    }
    pub fn madd(acc: V, a: V, b: V) -> V {
        [acc[0] + a[0] * b[0], acc[1] + a[1] * b[1], acc[2] + a[2] * b[2], acc[3] + a[3] * b[3]]
    }
    pub fn add(a: V, b: V) -> V {
        [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]]
    }
    pub fn sub(a: V, b: V) -> V {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]]
    }
    pub fn mul(a: V, b: V) -> V {
        [a[0] * b[0], a[1] * b[1], a[2] * b[2], a[3] * b[3]]
    }
    pub fn hsum(v: V) -> f64 {
        (v[0] as f64 + v[1] as f64) + (v[2] as f64 + v[3] as f64)
    }
}
pub use imp::*;

/// Three dot products of `x` with `c0`, `c1`, `c2` in one pass, 8 floats per step.
#[inline(always)]
pub fn dot3(x: &[f32], c0: &[f32], c1: &[f32], c2: &[f32]) -> (f64, f64, f64) {
    let n = x.len();
    assert!(c0.len() >= n && c1.len() >= n && c2.len() >= n);
    let (mut a0, mut b0, mut a1, mut b1, mut a2, mut b2) = (zero(), zero(), zero(), zero(), zero(), zero());
    let n8 = n / 8 * 8;
    let mut j = 0;
    while j < n8 {
        // SAFETY: j + 8 <= n <= every slice's length.
        unsafe {
            let (x0, x1) = (load(x.as_ptr().add(j)), load(x.as_ptr().add(j + 4)));
            a0 = madd(a0, x0, load(c0.as_ptr().add(j)));
            b0 = madd(b0, x1, load(c0.as_ptr().add(j + 4)));
            a1 = madd(a1, x0, load(c1.as_ptr().add(j)));
            b1 = madd(b1, x1, load(c1.as_ptr().add(j + 4)));
            a2 = madd(a2, x0, load(c2.as_ptr().add(j)));
            b2 = madd(b2, x1, load(c2.as_ptr().add(j + 4)));
        }
        j += 8;
    }
    let (mut t0, mut t1, mut t2) = (hsum(a0) + hsum(b0), hsum(a1) + hsum(b1), hsum(a2) + hsum(b2));
    for i in n8..n {
        t0 += (x[i] * c0[i]) as f64;
        t1 += (x[i] * c1[i]) as f64;
        t2 += (x[i] * c2[i]) as f64;
    }
    (t0, t1, t2)
}

/// One dot product, 16 floats per step in four independent accumulators.
#[inline(always)]
pub fn dot16(x: &[f32], c: &[f32]) -> f64 {
    let n = x.len();
    assert!(c.len() >= n);
    let (mut a0, mut a1, mut a2, mut a3) = (zero(), zero(), zero(), zero());
    let n16 = n / 16 * 16;
    let mut j = 0;
    while j < n16 {
        // SAFETY: j + 16 <= n <= c.len().
        unsafe {
            let (px, pc) = (x.as_ptr().add(j), c.as_ptr().add(j));
            a0 = madd(a0, load(px), load(pc));
            a1 = madd(a1, load(px.add(4)), load(pc.add(4)));
            a2 = madd(a2, load(px.add(8)), load(pc.add(8)));
            a3 = madd(a3, load(px.add(12)), load(pc.add(12)));
        }
        j += 16;
    }
    let mut t = (hsum(a0) + hsum(a1)) + (hsum(a2) + hsum(a3));
    for i in n16..n {
        t += (x[i] * c[i]) as f64;
    }
    t
}
