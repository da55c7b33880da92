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
    /// `self.atan2(x)`, lane by lane.
    fn atan2(self, x: Self) -> Self;
    /// Applies a scalar function of seven arguments lane by lane.
    fn map7(a: [Self; 7], f: impl Fn([f64; 7]) -> (f64, f64)) -> (Self, Self);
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
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    #[inline(always)]
    fn map7(a: [Self; 7], f: impl Fn([f64; 7]) -> (f64, f64)) -> (Self, Self) {
        f(a)
    }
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
    }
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
    }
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
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        let (a, b) = (self.lanes(), x.lanes());
        F2::new(a[0].atan2(b[0]), a[1].atan2(b[1]))
    }
    #[inline(always)]
    fn map7(a: [Self; 7], f: impl Fn([f64; 7]) -> (f64, f64)) -> (Self, Self) {
        let l = a.map(|v| v.lanes());
        let p = f(std::array::from_fn(|i| l[i][0]));
        let q = f(std::array::from_fn(|i| l[i][1]));
        (F2::new(p.0, q.0), F2::new(p.1, q.1))
    }
}
