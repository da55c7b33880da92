//! Elementary integrals over one straight segment, shared by the 2D closed forms.
//!
//! For an edge `a -> b` of a counter-clockwise cage (length `L`, unit tangent `t`,
//! outward normal `n = (t.y, −t.x)`) and a point `x`, write `r = y − x = u t + h n` with
//! `h = (a − x)·n` (constant along the edge, positive when x is on the inner side) and
//! `u ∈ [u₀, u₁] = [(a − x)·t, (a − x)·t + L]`, so `r² = u² + h²`. Every 2D coordinate
//! integral is a combination of the moments below, each in a form that stays accurate
//! as `h → 0` and as x approaches a vertex.

use glam::DVec2;

/// The geometry of one edge seen from a point, with the moments used by the 2D closed forms.
#[derive(Debug, Clone, Copy)]
pub struct SegmentMoments {
    /// Edge length.
    pub len: f64,
    /// Unit tangent `(b − a)/L`.
    pub t: DVec2,
    /// Outward unit normal `(t.y, −t.x)`.
    pub n: DVec2,
    /// Signed distance `h = (a − x)·n`.
    pub h: f64,
    /// `u₀ = (a − x)·t`; `u₁ = u₀ + L`.
    pub u0: f64,
    /// `u₁`.
    pub u1: f64,
    /// `θ = ∫ h/r² du`: the signed angle the edge subtends at x.
    pub theta: f64,
    /// `λ = ∫ u/r² du = log(r₁/r₀)`.
    pub lambda: f64,
    /// `log r₀`.
    pub log_r0: f64,
    /// `log r₁`.
    pub log_r1: f64,
    /// `1/(r₀² r₁²)`.
    pub inv_r0r1_sq: f64,
}

impl SegmentMoments {
    /// Evaluates the shared quantities of edge `a -> b` seen from `x`.
    #[inline]
    pub fn new(a: DVec2, b: DVec2, x: DVec2) -> SegmentMoments {
        let e = b - a;
        let len = e.length();
        let t = e / len;
        let n = DVec2::new(t.y, -t.x);
        let p = a - x;
        let h = p.dot(n);
        let u0 = p.dot(t);
        let u1 = u0 + len;
        let r0sq = u0 * u0 + h * h;
        let r1sq = u1 * u1 + h * h;
        // atan(u1/h) − atan(u0/h) without the division, valid for either sign of h.
        let theta = (h * len).atan2(h * h + u0 * u1);
        // r1² − r0² = L (u0 + u1) exactly, so log(r1/r0) = ½ log1p(L (u0 + u1)/r0²).
        let lambda = if r0sq <= r1sq {
            0.5 * (len * (u0 + u1) / r0sq).ln_1p()
        } else {
            -0.5 * (-len * (u0 + u1) / r1sq).ln_1p()
        };
        let log_r0 = 0.5 * r0sq.ln();
        let log_r1 = 0.5 * r1sq.ln();
        SegmentMoments { len, t, n, h, u0, u1, theta, lambda, log_r0, log_r1, inv_r0r1_sq: 1.0 / (r0sq * r1sq) }
    }

    /// `∫ u²/r² du = L − hθ`.
    #[inline]
    pub fn m2(&self) -> f64 {
        self.len - self.h * self.theta
    }

    /// `P₀ = ∫ h³/r⁴ du = ½[h L (h² − u₀u₁)/(r₀² r₁²) + θ]`.
    #[inline]
    pub fn p0(&self) -> f64 {
        let h = self.h;
        0.5 * (h * self.len * (h * h - self.u0 * self.u1) * self.inv_r0r1_sq + self.theta)
    }

    /// `P₁ = ∫ h² u/r⁴ du = ½ h² L (u₀ + u₁)/(r₀² r₁²)`.
    #[inline]
    pub fn p1(&self) -> f64 {
        0.5 * self.h * self.h * self.len * (self.u0 + self.u1) * self.inv_r0r1_sq
    }

    /// `∫ log r du = u₁ log r₁ − u₀ log r₀ − L + hθ`.
    #[inline]
    pub fn log_integral(&self) -> f64 {
        self.u1 * self.log_r1 - self.u0 * self.log_r0 - self.len + self.h * self.theta
    }
}
