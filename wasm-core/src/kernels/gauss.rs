//! Gauss–Legendre rules of any order on `[0, 1]`, computed by Newton iteration on the
//! Legendre polynomials (no tables).
//!
//! # References
//! G. H. Golub, J. H. Welsch, *Calculation of Gauss quadrature rules*, Math. Comp. 23 (1969).

/// Nodes and weights of the `n`-point Gauss–Legendre rule on `[0, 1]`.
///
/// ```
/// let (x, w) = somigliana_core::kernels::gauss::gauss_legendre01(5);
/// // exact for degree 9: ∫₀¹ t⁹ dt = 1/10
/// let s: f64 = x.iter().zip(&w).map(|(t, w)| w * t.powi(9)).sum();
/// assert!((s - 0.1).abs() < 1e-15);
/// ```
pub fn gauss_legendre01(n: usize) -> (Vec<f64>, Vec<f64>) {
    assert!(n >= 1);
    let mut xs = vec![0.0; n];
    let mut ws = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        // Initial guess (Tricomi), then Newton on P_n.
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0f64, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 1 { z } else { p1 };
            let pm = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (z * pn - pm) / (z * z - 1.0);
            let dz = pn / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - z * z) * dp * dp);
        xs[i] = 0.5 * (1.0 - z);
        xs[n - 1 - i] = 0.5 * (1.0 + z);
        ws[i] = 0.5 * w;
        ws[n - 1 - i] = 0.5 * w;
    }
    (xs, ws)
}

/// Adaptive Gauss–Legendre integration of a vector-valued `f` over `[a, b]`:
/// compares one `order`-point rule with two on the halves and bisects while the
/// difference exceeds the absolute tolerance `abs_tol` (split between the halves as
/// `abs_tol/√2` each) and is above round-off (`1e-15 × ∫|f|` over the piece), or
/// until `depth` runs out. `N` is the number of components integrated together.
pub fn adaptive<const N: usize>(
    f: &dyn Fn(f64) -> [f64; N],
    a: f64,
    b: f64,
    rule: &(Vec<f64>, Vec<f64>),
    abs_tol: f64,
    depth: u32,
) -> [f64; N] {
    let whole = fixed_abs(f, a, b, rule).0;
    rec(f, a, b, whole, rule, abs_tol, depth)
}

/// A fixed rule on `[a, b]`.
pub fn fixed<const N: usize>(f: &dyn Fn(f64) -> [f64; N], a: f64, b: f64, rule: &(Vec<f64>, Vec<f64>)) -> [f64; N] {
    fixed_abs(f, a, b, rule).0
}

/// A fixed rule on `[a, b]`, with the rule's estimate of `max_j ∫|f_j|`.
fn fixed_abs<const N: usize>(f: &dyn Fn(f64) -> [f64; N], a: f64, b: f64, rule: &(Vec<f64>, Vec<f64>)) -> ([f64; N], f64) {
    let mut s = [0.0; N];
    let mut m = [0.0f64; N];
    let h = b - a;
    for (x, w) in rule.0.iter().zip(&rule.1) {
        let v = f(a + h * x);
        for j in 0..N {
            s[j] += w * h * v[j];
            m[j] += (w * h * v[j]).abs();
        }
    }
    (s, m.iter().fold(0.0f64, |a, b| a.max(*b)))
}

fn rec<const N: usize>(
    f: &dyn Fn(f64) -> [f64; N],
    a: f64,
    b: f64,
    whole: [f64; N],
    rule: &(Vec<f64>, Vec<f64>),
    tol: f64,
    depth: u32,
) -> [f64; N] {
    let m = 0.5 * (a + b);
    let (l, ml) = fixed_abs(f, a, m, rule);
    let (r, mr) = fixed_abs(f, m, b, rule);
    let mut err: f64 = 0.0;
    let mut sum = [0.0; N];
    for j in 0..N {
        sum[j] = l[j] + r[j];
        err = err.max((sum[j] - whole[j]).abs());
    }
    if depth == 0 || err <= tol || err <= 1e-15 * (ml + mr) {
        return sum;
    }
    let t = tol * std::f64::consts::FRAC_1_SQRT_2;
    let l2 = rec(f, a, m, l, rule, t, depth - 1);
    let r2 = rec(f, m, b, r, rule, t, depth - 1);
    let mut s = [0.0; N];
    for j in 0..N {
        s[j] = l2[j] + r2[j];
    }
    s
}
