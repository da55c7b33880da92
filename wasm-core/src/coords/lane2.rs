//! Two f64 numbers computed together: the number type of the two-point 3D Somigliana
//! precompute ([`crate::coords::somigliana3`]). In wasm with simd128 one `f64x2` vector,
//! elsewhere a pair; every operation is lane-wise IEEE arithmetic (no fused or reordered
//! operations), so each lane is bit for bit what the one-point code computes.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// The operations the closed form needs, for `f64` (one point) and [`F2`] (two points).
pub trait Lane:
    Copy
    + Add<Output = Self>
    + Add<f64, Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<f64, Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
{
    fn splat(x: f64) -> Self;
    fn sqrt(self) -> Self;
    /// A lane-wise truth value.
    type Mask: Copy;
    /// `self > o`, lane by lane (false where either is NaN).
    fn gt(self, o: Self) -> Self::Mask;
    /// `self < o`, lane by lane (false where either is NaN).
    fn lt(self, o: Self) -> Self::Mask;
    /// `self >= o`, lane by lane (false where either is NaN).
    fn ge(self, o: Self) -> Self::Mask;
    /// `self <= o`, lane by lane (false where either is NaN).
    fn le(self, o: Self) -> Self::Mask;
    /// `a || b`, lane by lane.
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// `a` where `m` holds, else `b`, lane by lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    fn abs(self) -> Self;
    /// For `y ≥ 1` (finite): `(k, m)` with `y = 2^k m`, `m ∈ [√2/2, √2)`, `k` as a float
    /// (exact bit manipulation, the argument reduction of [`log1p_nonneg`]).
    fn split_exp(self) -> (Self, Self);
}

// The two transcendental functions of the closed form, written once over `Lane` with
// selects instead of branches, so that the f64x2 lanes run the very operations of the
// one-point path. The method and polynomial coefficients are those of fdlibm's `log1p` and
// `atan` (Sun Microsystems, 1993; about 1 ulp); the argument reductions are rearranged so
// that each needs one division (two for `log1p`).
const LG: [f64; 7] = [
    f64::from_bits(0x3FE5_5555_5555_5593),
    f64::from_bits(0x3FD9_9999_9997_FA04),
    f64::from_bits(0x3FD2_4924_9422_9359),
    f64::from_bits(0x3FCC_71C5_1D8E_78AF),
    f64::from_bits(0x3FC7_4664_96CB_03DE),
    f64::from_bits(0x3FC3_9A09_D078_C69F),
    f64::from_bits(0x3FC2_F112_DF3E_5244),
];
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);

/// `ln(1 + u)` for `u ≥ 0` (finite), lane by lane, within a few ulp.
#[inline(always)]
pub fn log1p_nonneg<T: Lane>(u: T) -> T {
    let y = u + 1.0;
    let (dk, m) = y.split_exp();
    let one = T::splat(1.0);
    // The rounding error of 1 + u, relative to y (fdlibm's correction term c).
    let c = T::select(dk.gt(T::splat(1.5)), one - (y - u), u - (y - one)) / y;
    let f = m - one;
    let hfsq = f * f * 0.5;
    let s = f / (f + 2.0);
    let z = s * s;
    let w = z * z;
    let t1 = w * ((w * ((w * LG[5]) + LG[3])) + LG[1]);
    let t2 = z * ((w * ((w * ((w * LG[6]) + LG[4])) + LG[2])) + LG[0]);
    let r = t2 + t1;
    s * (hfsq + r) + (dk * LN2_LO + c) - hfsq + f + dk * LN2_HI
}

const AT: [f64; 11] = [
    f64::from_bits(0x3FD5_5555_5555_550D),
    f64::from_bits(0xBFC9_9999_9998_EBC4),
    f64::from_bits(0x3FC2_4924_9200_83FF),
    f64::from_bits(0xBFBC_71C6_FE23_1671),
    f64::from_bits(0x3FB7_45CD_C54C_206E),
    f64::from_bits(0xBFB3_B0F2_AF74_9A6D),
    f64::from_bits(0x3FB1_0D66_A0D0_3D51),
    f64::from_bits(0xBFAD_DE2D_52DE_FD9A),
    f64::from_bits(0x3FA9_7B4B_2476_0DEB),
    f64::from_bits(0xBFA2_B444_2C6A_6C2F),
    f64::from_bits(0x3F90_AD3A_E322_DA11),
];
const PIO4_HI: f64 = f64::from_bits(0x3FE9_21FB_5444_2D18);
const PIO4_LO: f64 = f64::from_bits(0x3C81_A626_3314_5C07);
const PIO2_HI: f64 = f64::from_bits(0x3FF9_21FB_5444_2D18);
const PIO2_LO: f64 = f64::from_bits(0x3C91_A626_3314_5C07);
const PI_HI: f64 = f64::from_bits(0x4009_21FB_5444_2D18);
const PI_LO: f64 = f64::from_bits(0x3CA1_A626_3314_5C07);

/// `atan2(y, x)` lane by lane, within a few ulp (0 for `y = x = 0`). The ratio of the smaller
/// to the larger of `|y|, |x|` is reduced to `|t| ≤ √2 − 1` (`t` or `(t − 1)/(t + 1)`,
/// formed before the one division) for the polynomial.
#[inline(always)]
pub fn atan2<T: Lane>(y: T, x: T) -> T {
    let (ay, ax) = (y.abs(), x.abs());
    let swap = ay.gt(ax);
    let lo = T::select(swap, ax, ay);
    let hi = T::select(swap, ay, ax);
    let big = lo.gt(hi * std::f64::consts::SQRT_2 - hi);
    let num = T::select(big, lo - hi, lo);
    let den = T::select(big, lo + hi, hi);
    let zero = T::splat(0.0);
    let t = T::select(den.gt(zero), num / den, zero);
    let z = t * t;
    let w = z * z;
    let s1 = z * ((w * ((w * ((w * ((w * ((w * AT[10]) + AT[8])) + AT[6])) + AT[4])) + AT[2])) + AT[0]);
    let s2 = w * ((w * ((w * ((w * ((w * AT[9]) + AT[7])) + AT[5])) + AT[3])) + AT[1]);
    let ts = t * (s1 + s2);
    let r = T::select(big, -(((ts + (-PIO4_LO)) - t) + (-PIO4_HI)), t - ts);
    let r = T::select(swap, (-r + PIO2_HI) + PIO2_LO, r);
    let r = T::select(x.lt(zero), (-r + PI_HI) + PI_LO, r);
    T::select(y.lt(zero), -r, r)
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    type Mask = bool;
    #[inline(always)]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn or(a: bool, b: bool) -> bool {
        a | b
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn split_exp(self) -> (Self, Self) {
        let (k, m) = split_exp_bits(self.to_bits());
        (f64::from_bits(k) - K_BIAS, f64::from_bits(m))
    }
}

/// `0x1p52 + 1023`: [`split_exp_bits`]'s `k` bits as a float, less this, is the exponent.
const K_BIAS: f64 = 4503599627370496.0 + 1023.0;
/// Adds to the bits of `y ≥ 1` so that the exponent field counts from `√2/2` instead of 1
/// (fdlibm's `0x3ff00000 − 0x3fe6a09e`, in the high word).
const SPLIT_ADD: u64 = 0x0009_5f62_0000_0000;
const MANT: u64 = 0x000f_ffff_ffff_ffff;
const SPLIT_BASE: u64 = 0x3fe6_a09e_0000_0000;
const K_BITS: u64 = 0x4330_0000_0000_0000;

/// Bits of `(k + 0x1p52 + 1023, m)` for the bits of `y ≥ 1`: see [`Lane::split_exp`].
#[inline(always)]
fn split_exp_bits(b: u64) -> (u64, u64) {
    let h = b.wrapping_add(SPLIT_ADD);
    ((h >> 52) | K_BITS, (h & MANT) + SPLIT_BASE)
}

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod imp {
    use core::arch::wasm32::*;

    /// Two lanes of f64.
    #[derive(Clone, Copy, Debug)]
    pub struct F2(pub v128);

    impl F2 {
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> F2 {
            F2(f64x2(a, b))
        }
        #[inline(always)]
        pub fn lanes(self) -> [f64; 2] {
            [f64x2_extract_lane::<0>(self.0), f64x2_extract_lane::<1>(self.0)]
        }
        #[inline(always)]
        pub fn splat(x: f64) -> F2 {
            F2(f64x2_splat(x))
        }
        #[inline(always)]
        pub fn sqrt(self) -> F2 {
            F2(f64x2_sqrt(self.0))
        }
        #[inline(always)]
        pub fn add2(self, o: F2) -> F2 {
            F2(f64x2_add(self.0, o.0))
        }
        #[inline(always)]
        pub fn sub2(self, o: F2) -> F2 {
            F2(f64x2_sub(self.0, o.0))
        }
        #[inline(always)]
        pub fn mul2(self, o: F2) -> F2 {
            F2(f64x2_mul(self.0, o.0))
        }
        #[inline(always)]
        pub fn div2(self, o: F2) -> F2 {
            F2(f64x2_div(self.0, o.0))
        }
        #[inline(always)]
        pub fn neg2(self) -> F2 {
            F2(f64x2_neg(self.0))
        }
        #[inline(always)]
        pub fn gt2(self, o: F2) -> v128 {
            f64x2_gt(self.0, o.0)
        }
        #[inline(always)]
        pub fn lt2(self, o: F2) -> v128 {
            f64x2_lt(self.0, o.0)
        }
        #[inline(always)]
        pub fn ge2(self, o: F2) -> v128 {
            f64x2_ge(self.0, o.0)
        }
        #[inline(always)]
        pub fn le2(self, o: F2) -> v128 {
            f64x2_le(self.0, o.0)
        }
        #[inline(always)]
        pub fn or2(a: v128, b: v128) -> v128 {
            v128_or(a, b)
        }
        #[inline(always)]
        pub fn select2(m: v128, a: F2, b: F2) -> F2 {
            F2(v128_bitselect(a.0, b.0, m))
        }
        #[inline(always)]
        pub fn abs2(self) -> F2 {
            F2(f64x2_abs(self.0))
        }
        #[inline(always)]
        pub fn split_exp2(self) -> (F2, F2) {
            use super::{K_BIAS, K_BITS, MANT, SPLIT_ADD, SPLIT_BASE};
            let h = i64x2_add(self.0, u64x2_splat(SPLIT_ADD));
            let k = v128_or(u64x2_shr(h, 52), u64x2_splat(K_BITS));
            let m = i64x2_add(v128_and(h, u64x2_splat(MANT)), u64x2_splat(SPLIT_BASE));
            (F2(f64x2_sub(k, f64x2_splat(K_BIAS))), F2(m))
        }
    }
    pub type Mask2 = v128;
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
mod imp {
    /// Two lanes of f64.
    #[derive(Clone, Copy, Debug)]
    pub struct F2(pub [f64; 2]);

    impl F2 {
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> F2 {
            F2([a, b])
        }
        #[inline(always)]
        pub fn lanes(self) -> [f64; 2] {
            self.0
        }
        #[inline(always)]
        pub fn splat(x: f64) -> F2 {
            F2([x, x])
        }
        #[inline(always)]
        pub fn sqrt(self) -> F2 {
            F2([self.0[0].sqrt(), self.0[1].sqrt()])
        }
        #[inline(always)]
        pub fn add2(self, o: F2) -> F2 {
            F2([self.0[0] + o.0[0], self.0[1] + o.0[1]])
        }
        #[inline(always)]
        pub fn sub2(self, o: F2) -> F2 {
            F2([self.0[0] - o.0[0], self.0[1] - o.0[1]])
        }
        #[inline(always)]
        pub fn mul2(self, o: F2) -> F2 {
            F2([self.0[0] * o.0[0], self.0[1] * o.0[1]])
        }
        #[inline(always)]
        pub fn div2(self, o: F2) -> F2 {
            F2([self.0[0] / o.0[0], self.0[1] / o.0[1]])
        }
        #[inline(always)]
        pub fn neg2(self) -> F2 {
            F2([-self.0[0], -self.0[1]])
        }
        #[inline(always)]
        pub fn gt2(self, o: F2) -> [bool; 2] {
            [self.0[0] > o.0[0], self.0[1] > o.0[1]]
        }
        #[inline(always)]
        pub fn lt2(self, o: F2) -> [bool; 2] {
            [self.0[0] < o.0[0], self.0[1] < o.0[1]]
        }
        #[inline(always)]
        pub fn ge2(self, o: F2) -> [bool; 2] {
            [self.0[0] >= o.0[0], self.0[1] >= o.0[1]]
        }
        #[inline(always)]
        pub fn le2(self, o: F2) -> [bool; 2] {
            [self.0[0] <= o.0[0], self.0[1] <= o.0[1]]
        }
        #[inline(always)]
        pub fn or2(a: [bool; 2], b: [bool; 2]) -> [bool; 2] {
            [a[0] | b[0], a[1] | b[1]]
        }
        #[inline(always)]
        pub fn select2(m: [bool; 2], a: F2, b: F2) -> F2 {
            F2([if m[0] { a.0[0] } else { b.0[0] }, if m[1] { a.0[1] } else { b.0[1] }])
        }
        #[inline(always)]
        pub fn abs2(self) -> F2 {
            F2([self.0[0].abs(), self.0[1].abs()])
        }
        #[inline(always)]
        pub fn split_exp2(self) -> (F2, F2) {
            use super::Lane;
            let (a, b) = (self.0[0].split_exp(), self.0[1].split_exp());
            (F2([a.0, b.0]), F2([a.1, b.1]))
        }
    }
    pub type Mask2 = [bool; 2];
}

pub use imp::F2;

impl Add for F2 {
    type Output = F2;
    #[inline(always)]
    fn add(self, o: F2) -> F2 {
        F2::add2(self, o)
    }
}
impl Add<f64> for F2 {
    type Output = F2;
    #[inline(always)]
    fn add(self, o: f64) -> F2 {
        F2::add2(self, F2::splat(o))
    }
}
impl Sub for F2 {
    type Output = F2;
    #[inline(always)]
    fn sub(self, o: F2) -> F2 {
        F2::sub2(self, o)
    }
}
impl Mul for F2 {
    type Output = F2;
    #[inline(always)]
    fn mul(self, o: F2) -> F2 {
        F2::mul2(self, o)
    }
}
impl Mul<f64> for F2 {
    type Output = F2;
    #[inline(always)]
    fn mul(self, o: f64) -> F2 {
        F2::mul2(self, F2::splat(o))
    }
}
impl Div for F2 {
    type Output = F2;
    #[inline(always)]
    fn div(self, o: F2) -> F2 {
        F2::div2(self, o)
    }
}
impl Neg for F2 {
    type Output = F2;
    #[inline(always)]
    fn neg(self) -> F2 {
        F2::neg2(self)
    }
}
impl AddAssign for F2 {
    #[inline(always)]
    fn add_assign(&mut self, o: F2) {
        *self = F2::add2(*self, o);
    }
}

impl Lane for F2 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F2::splat(x)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F2::sqrt(self)
    }
    type Mask = imp::Mask2;
    #[inline(always)]
    fn gt(self, o: Self) -> Self::Mask {
        F2::gt2(self, o)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Self::Mask {
        F2::lt2(self, o)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Self::Mask {
        F2::ge2(self, o)
    }
    #[inline(always)]
    fn le(self, o: Self) -> Self::Mask {
        F2::le2(self, o)
    }
    #[inline(always)]
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask {
        F2::or2(a, b)
    }
    #[inline(always)]
    fn select(m: Self::Mask, a: Self, b: Self) -> Self {
        F2::select2(m, a, b)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F2::abs2(self)
    }
    #[inline(always)]
    fn split_exp(self) -> (Self, Self) {
        F2::split_exp2(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place (same sign assumed; 0 for equal numbers).
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        if a.signum() != b.signum() {
            return u64::MAX;
        }
        a.abs().to_bits().abs_diff(b.abs().to_bits())
    }

    /// xorshift64*, deterministic.
    fn rng(state: &mut u64) -> f64 {
        *state ^= *state >> 12;
        *state ^= *state << 25;
        *state ^= *state >> 27;
        (state.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn log1p_within_two_ulp_of_std_over_forty_decades() {
        let mut st = 0x1234_5678_9abc_def1;
        let mut worst = 0;
        for i in 0..200_000 {
            let u = 10f64.powf(-20.0 + 40.0 * rng(&mut st));
            let u = if i % 1000 == 0 { [0.0, 1.0, 2f64.sqrt() - 1.0, 1e-300, 3.0][i / 1000 % 5] } else { u };
            let (a, b) = (log1p_nonneg(u), u.ln_1p());
            assert_eq!(log1p_nonneg(F2::splat(u)).lanes(), [a, a], "lanes of log1p({u:e})");
            worst = worst.max(ulps(a, b));
        }
        assert!(worst <= 2, "log1p: {worst} ulp");
    }

    #[test]
    fn atan2_within_two_ulp_of_std_in_every_octant() {
        let mut st = 0x0fed_cba9_8765_4321;
        let mut worst = 0;
        for i in 0..200_000 {
            let mag = |st: &mut u64| 10f64.powf(-8.0 + 16.0 * rng(st)) * if rng(st) < 0.5 { -1.0 } else { 1.0 };
            let (y, x) = match i % 7 {
                0 => (mag(&mut st), 0.0),
                1 => (0.0, mag(&mut st)),
                2 => {
                    let v = mag(&mut st);
                    (v, v * (1.0 + 1e-12 * rng(&mut st)))
                }
                _ => (mag(&mut st), mag(&mut st)),
            };
            let (a, b) = (atan2(y, x), y.atan2(x));
            assert_eq!(atan2(F2::splat(y), F2::splat(x)).lanes(), [a, a], "lanes of atan2({y:e}, {x:e})");
            let u = ulps(a, b);
            assert!(u <= 2, "atan2({y:e}, {x:e}) = {a:e}, std {b:e}: {u} ulp");
            worst = worst.max(u);
        }
        assert_eq!(atan2(0.0, 0.0), 0.0);
        println!("atan2: worst {worst} ulp");
    }
}
