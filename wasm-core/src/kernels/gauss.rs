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
/// compares one `order`-point rule with two on the halves and bisects until the
/// difference is below `tol ×` the largest component of the result, or `depth` runs out.
/// `N` is the number of components integrated together.
pub fn adaptive<const N: usize>(
    f: &dyn Fn(f64) -> [f64; N],
    a: f64,
    b: f64,
    rule: &(Vec<f64>, Vec<f64>),
    tol: f64,
    depth: u32,
) -> [f64; N] {
    fn fixed<const N: usize>(f: &dyn Fn(f64) -> [f64; N], a: f64, b: f64, rule: &(Vec<f64>, Vec<f64>)) -> [f64; N] {
        let mut s = [0.0; N];
        let h = b - a;
        for (x, w) in rule.0.iter().zip(&rule.1) {
            let v = f(a + h * x);
            for j in 0..N {
                s[j] += w * h * v[j];
            }
        }
        s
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
        let l = fixed(f, a, m, rule);
        let r = fixed(f, m, b, rule);
        let mut err: f64 = 0.0;
        let mut mag: f64 = 0.0;
        let mut sum = [0.0; N];
        for j in 0..N {
            sum[j] = l[j] + r[j];
            err = err.max((sum[j] - whole[j]).abs());
            mag = mag.max(sum[j].abs());
        }
        if depth == 0 || err <= tol * mag.max(1e-300) {
            return sum;
        }
        let l2 = rec(f, a, m, l, rule, tol * 0.7, depth - 1);
        let r2 = rec(f, m, b, r, rule, tol * 0.7, depth - 1);
        let mut s = [0.0; N];
        for j in 0..N {
            s[j] = l2[j] + r2[j];
        }
        s
    }
    let whole = fixed(f, a, b, rule);
    rec(f, a, b, whole, rule, tol, depth)
}
