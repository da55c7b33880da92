//! Stored coordinates of a range of points, and the dispatch that deforms them with one
//! pose's coefficients through the kernel those were built for ([`crate::apply`]).
//!
//! Coordinates are computed in f64 ([`mod@crate::precompute`]) and stored as f32 (the default)
//! or f64, in the row layout of [`crate::layout`].

use crate::apply::dense::{apply_rows, StoreScalar};
use crate::apply::{corotation, somigliana3, OutScalar};
use crate::deform::step7::{Columns, Dense, Kernel, PoseCoefficients};
use crate::kernels::kelvin::traction_factors;
use crate::layout::{row_order, Layout, Precision};
use crate::method::Method;

/// Stored numbers of a shard of points.
#[derive(Debug, Clone)]
pub enum Data {
    F32(Vec<f32>),
    F64(Vec<f64>),
}

/// Coordinates of a contiguous range of points.
#[derive(Debug, Clone)]
pub struct Coordinates {
    pub layout: Layout,
    /// Index of the first point in the caller's point array.
    pub start: usize,
    /// Number of points.
    pub count: usize,
    pub data: Data,
}

impl Coordinates {
    /// Stored bytes.
    pub fn bytes(&self) -> u64 {
        match &self.data {
            Data::F32(v) => 4 * v.len() as u64,
            Data::F64(v) => 8 * v.len() as u64,
        }
    }

    /// The stored row of point `i` (0-based within this shard), as f64, in the logical order
    /// of [`crate::layout`] whatever the grouping in storage.
    pub fn row(&self, i: usize) -> Vec<f64> {
        self.row_in(&row_order(self.layout.sections()), i)
    }

    fn row_in(&self, order: &[u32], i: usize) -> Vec<f64> {
        let n = self.layout.row_len();
        match &self.data {
            Data::F32(v) => order.iter().map(|&j| v[i * n + j as usize] as f64).collect(),
            Data::F64(v) => order.iter().map(|&j| v[i * n + j as usize]).collect(),
        }
    }

    /// Sum of every stored number, read once in order with independent accumulators
    /// (the memory-bandwidth floor of a deformation, used by the benchmark).
    pub fn stream_checksum(&self) -> f64 {
        fn sum<S: StoreScalar>(v: &[S]) -> f64 {
            let mut acc = [S::default(); 8];
            let chunks = v.chunks_exact(8);
            let rest = chunks.remainder();
            for c in chunks {
                for k in 0..8 {
                    acc[k] = acc[k] + c[k];
                }
            }
            acc.iter().map(|x| x.to_f64()).sum::<f64>() + rest.iter().map(|x| x.to_f64()).sum::<f64>()
        }
        match &self.data {
            Data::F32(v) => sum(v),
            Data::F64(v) => sum(v),
        }
    }

    /// The largest partition-of-unity error over the points: `max |Σ_i T_i(x) − I|` (entry-wise)
    /// for Somigliana coordinates at Poisson ratio `nu`, `max |Σ_i φ_i(x) − 1|` for Green and MVC.
    pub fn partition_of_unity_error(&self, nu: f64) -> f64 {
        let l = self.layout;
        let (c1, c2) = traction_factors(l.dim, nu);
        let vs = l.vertex_stride();
        let mut worst: f64 = 0.0;
        let order = row_order(l.sections());
        for p in 0..self.count {
            let row = self.row_in(&order, p);
            let mut acc = [0.0f64; 9];
            for i in 0..l.vertices {
                for (k, a) in acc.iter_mut().enumerate().take(vs) {
                    *a += row[i * vs + k];
                }
            }
            let err = match (l.method, l.dim) {
                (Method::Somigliana, 2) => {
                    // [Qxx, Qyy, Qxy, w]: Σ T = c1 (q I + W) + c2 Q.
                    let q = acc[0] + acc[1];
                    let t = [c1 * q + c2 * acc[0] - 1.0, c1 * q + c2 * acc[1] - 1.0, c2 * acc[2] + c1 * acc[3], c2 * acc[2] - c1 * acc[3]];
                    t.iter().fold(0.0f64, |m, x| m.max(x.abs()))
                }
                (Method::Somigliana, _) => {
                    // [Qxx, Qyy, Qzz, Qxy, Qxz, Qyz, wx, wy, wz]; W v = w × v.
                    let q = acc[0] + acc[1] + acc[2];
                    let (w, qs) = ([acc[6], acc[7], acc[8]], [acc[3], acc[4], acc[5]]);
                    let mut m: f64 = 0.0;
                    for d in 0..3 {
                        m = m.max((c1 * q + c2 * acc[d] - 1.0).abs());
                    }
                    // Off-diagonals (a, b) = (0,1), (0,2), (1,2): c2 Q_ab ∓ c1 w_c.
                    let pairs = [(0usize, 2usize), (1, 1), (2, 0)];
                    for (p, &(qi, wi)) in pairs.iter().enumerate() {
                        let sign = if p == 1 { -1.0 } else { 1.0 };
                        m = m.max((c2 * qs[qi] + sign * c1 * w[wi]).abs());
                        m = m.max((c2 * qs[qi] - sign * c1 * w[wi]).abs());
                    }
                    m
                }
                _ => (acc[0] - 1.0).abs(),
            };
            worst = worst.max(err);
        }
        worst
    }

    /// Storage precision.
    pub fn precision(&self) -> Precision {
        match &self.data {
            Data::F32(_) => Precision::F32,
            Data::F64(_) => Precision::F64,
        }
    }

    /// Writes the deformed points (`dim` numbers each) for the coefficients `pc` into `out`.
    ///
    /// # Panics
    /// If `out` does not hold `dim` numbers per point, or `pc` was built for another layout
    /// or storage precision (the wasm boundary checks both first).
    pub fn apply_f64(&self, pc: &PoseCoefficients, out: &mut [f64]) {
        self.apply_generic(pc, out)
    }

    /// Same as [`Coordinates::apply_f64`], writing f32.
    pub fn apply_f32(&self, pc: &PoseCoefficients, out: &mut [f32]) {
        self.apply_generic(pc, out)
    }

    fn apply_generic<O: OutScalar>(&self, pc: &PoseCoefficients, out: &mut [O]) {
        let l = self.layout;
        assert_eq!(out.len(), l.dim * self.count, "output buffer length");
        assert_eq!(pc.row_len, l.row_len(), "coefficients built for another layout");
        assert_eq!(pc.precision, self.precision(), "coefficients built for another storage precision");
        let n = l.row_len();
        match (&self.data, &pc.kernel) {
            (Data::F32(v), Kernel::Somigliana3Global(k)) => somigliana3::apply_global(v, k, l.vertices, l.faces, pc, out),
            (Data::F32(v), Kernel::Somigliana3Local(k)) => somigliana3::apply_local(v, k, l.vertices, l.faces, pc, out),
            (Data::F32(v), Kernel::Dense(d @ Dense { columns: Columns::F32(c), .. })) => apply_rows(v, c, n, d, pc, out),
            (Data::F64(v), Kernel::Dense(d @ Dense { columns: Columns::F64(c), .. })) => apply_rows(v, c, n, d, pc, out),
            (Data::F32(v), Kernel::PointRotation(d @ Dense { columns: Columns::F32(c), .. })) => corotation::apply_rows(v, c, n, d, pc, out),
            (Data::F64(v), Kernel::PointRotation(d @ Dense { columns: Columns::F64(c), .. })) => corotation::apply_rows(v, c, n, d, pc, out),
            _ => unreachable!("the precision was checked above"),
        }
    }
}
