//! Stored coordinates and the per-frame coefficients that turn them into deformed points.
//!
//! # Layout
//! Each point owns one contiguous row of `row_len` numbers. In *logical* order (the order of
//! [`Coordinates::row`], the wasm `readRow` and every test) the row holds `vertex_stride`
//! numbers for every cage vertex (in vertex order), then `face_stride` numbers for every face
//! (2D: edge) in face order. Strides (ν-free, spec §3):
//!
//! | method | 2D vertex | 2D edge | 3D vertex | 3D face |
//! |---|---|---|---|---|
//! | Somigliana | `Qxx Qyy Qxy w` | `l gx gy` | `Qxx Qyy Qzz Qxy Qxz Qyz wx wy wz` | `a gx gy gz` |
//! | Green | `φ` | `ψ` | `φ` | `ψ` |
//! | MVC | `φ` | — | `φ` | — |
//!
//! In *storage* each of the two sections is grouped by four elements, component-major inside a
//! group (`Qxx₀ Qxx₁ Qxx₂ Qxx₃ Qyy₀ … wz₃`, then the next four vertices), and the `count % 4`
//! leftover elements of a section follow with their numbers together ([`slot`],
//! [`row_order`]). One number per element (Green, MVC) makes this the logical order. Nothing
//! is padded: a row is exactly `row_len` numbers.
//!
//! Coordinates are computed in f64 and stored as f32 (the default) or f64.
//!
//! # Deformation
//! Every method's deformed point is linear in the stored row: for a deformed cage the
//! [`Frame`] holds a `row_len × width` coefficient matrix, and each point's output is its
//! row times that matrix. For Somigliana with β > 0 the output also carries the `d×d`
//! matrix `M(x) = Σ_i R_i T_i(x) R_iᵀ`, and the point is `M⁻¹ · rhs` (spec §4, step 7). The
//! deformed cage's centroid `c` is subtracted from the cage vertices and added back after,
//! which makes translations exact whatever the storage precision (`Σ T_i = I`).
//!
//! Kernels. The β = 0 3D Somigliana deformation with f32 storage (the default, and the case
//! the benchmark times) does not multiply by the dense matrix: with every rotation equal to R
//! and `u_i` the centred deformed vertex in R's frame, a vertex adds
//! `c₁ (q_i u_i + w_i × u_i) + c₂ Q_i u_i` and a face adds `a_k A_k + s_k g_k`
//! (`lanes::somigliana3_row`). Four vertices (faces) fill the four lanes of a SIMD vector,
//! which is why storage is grouped by four; per vertex this reads 6 frame numbers instead of 27
//! and does about 20 operations instead of 27 multiply-adds, per face 2 instead of 12 (which
//! brings the deformation of the horse from about 2× to about 1.3–1.6× the time of streaming its
//! coordinates once). With β > 0 (f32) the rhs and `M(x)` use the same grouping and the
//! structure `M = Σ_i c₁(q_i I + skew(R_i w_i)) + c₂ R_i Q_i R_iᵀ`: 72 frame numbers and
//! multiply-adds per vertex (rhs 27, the symmetric part of `M` 36, its axial vector 9) and 12
//! per face, instead of 108 and 12 (`somigliana3_local_row`; the horse's local deformation
//! went from about 50 to 38 ms). Every other case (f64 storage, 2D, Green, MVC) is one dot
//! product of the row with each coefficient column, in storage order (16 f32 lanes: simd128
//! in wasm, SSE2 natively; three columns in one pass for rows of at most 1024 numbers); the
//! `M` columns skip the face numbers, which add nothing to `M`.

use crate::cage2::Cage2;
use crate::cage3::Cage3;
use crate::coords::{green2, green3, mvc2, mvc3, somigliana2, somigliana3};
use crate::deform::somigliana2::Pose2;
use crate::deform::somigliana3::{face_gradient, Pose3};
use crate::error::Error;
use crate::kernels::kelvin::traction_factors;
use glam::{DMat2, DMat3, DVec2, DVec3};
use std::f64::consts::PI;
use std::ops::Range;

/// The deformer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Somigliana,
    Green,
    Mvc,
}

impl Method {
    /// Parses `somigliana`, `green`, `mvc`.
    pub fn parse(s: &str) -> Result<Method, Error> {
        match s {
            "somigliana" => Ok(Method::Somigliana),
            "green" => Ok(Method::Green),
            "mvc" => Ok(Method::Mvc),
            _ => Err(Error::BadArgument { message: format!("unknown method '{s}'; expected somigliana, green or mvc") }),
        }
    }
    /// From the integer code of the wasm boundary (0 Somigliana, 1 Green, 2 MVC).
    pub fn from_code(c: u32) -> Result<Method, Error> {
        match c {
            0 => Ok(Method::Somigliana),
            1 => Ok(Method::Green),
            2 => Ok(Method::Mvc),
            _ => Err(Error::BadArgument { message: format!("unknown method code {c}; expected 0, 1 or 2") }),
        }
    }
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Method::Somigliana => "somigliana",
            Method::Green => "green",
            Method::Mvc => "mvc",
        }
    }
    /// Is the method defined only strictly inside the cage?
    pub fn inside_only(self) -> bool {
        !matches!(self, Method::Mvc)
    }
}

/// Storage precision of the coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    F32,
    F64,
}

impl Precision {
    /// Bytes per stored number.
    pub fn bytes(self) -> u64 {
        match self {
            Precision::F32 => 4,
            Precision::F64 => 8,
        }
    }
}

/// A validated cage of either dimension.
#[derive(Debug, Clone)]
pub enum AnyCage {
    D2(Cage2),
    D3(Cage3),
}

impl AnyCage {
    /// 2 or 3.
    pub fn dim(&self) -> usize {
        match self {
            AnyCage::D2(_) => 2,
            AnyCage::D3(_) => 3,
        }
    }
    /// Vertex count.
    pub fn vertex_count(&self) -> usize {
        match self {
            AnyCage::D2(c) => c.len(),
            AnyCage::D3(c) => c.len(),
        }
    }
    /// Face count (2D: edge count).
    pub fn face_count(&self) -> usize {
        match self {
            AnyCage::D2(c) => c.len(),
            AnyCage::D3(c) => c.faces.len(),
        }
    }
    /// Is the flat point `p` (length 2 or 3) strictly inside?
    pub fn contains(&self, p: &[f64]) -> bool {
        match self {
            AnyCage::D2(c) => c.contains(DVec2::new(p[0], p[1])),
            AnyCage::D3(c) => c.contains(DVec3::new(p[0], p[1], p[2])),
        }
    }
}

/// The shape of one point's row of stored coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    pub dim: usize,
    pub method: Method,
    pub vertices: usize,
    pub faces: usize,
}

impl Layout {
    /// Layout for a method on a cage.
    pub fn new(cage: &AnyCage, method: Method) -> Layout {
        Layout { dim: cage.dim(), method, vertices: cage.vertex_count(), faces: cage.face_count() }
    }
    /// Stored numbers per (point, vertex).
    pub fn vertex_stride(&self) -> usize {
        match (self.method, self.dim) {
            (Method::Somigliana, 2) => somigliana2::VERTEX_STRIDE,
            (Method::Somigliana, _) => somigliana3::VERTEX_STRIDE,
            _ => 1,
        }
    }
    /// Stored numbers per (point, face).
    pub fn face_stride(&self) -> usize {
        match (self.method, self.dim) {
            (Method::Somigliana, 2) => somigliana2::FACE_STRIDE,
            (Method::Somigliana, _) => somigliana3::FACE_STRIDE,
            (Method::Green, _) => 1,
            (Method::Mvc, _) => 0,
        }
    }
    /// Stored numbers per point.
    pub fn row_len(&self) -> usize {
        self.vertex_stride() * self.vertices + self.face_stride() * self.faces
    }
    /// (stride, count) of the vertex numbers and of the face numbers of a row.
    pub fn sections(&self) -> [(usize, usize); 2] {
        [(self.vertex_stride(), self.vertices), (self.face_stride(), self.faces)]
    }
    /// Bytes needed for `points` points.
    pub fn estimate_bytes(&self, points: usize, precision: Precision) -> u64 {
        points as u64 * self.row_len() as u64 * precision.bytes()
    }
}

/// Position within its section of number `comp` of element `e` (of `count` elements with
/// `stride` numbers each): elements are grouped by four, component-major inside a group
/// (`[x₀ x₁ x₂ x₃ y₀ y₁ y₂ y₃ …]`), and the `count % 4` leftover elements follow with their
/// numbers together. With one number per element this is the identity.
pub fn slot(e: usize, comp: usize, count: usize, stride: usize) -> usize {
    let grouped = count / 4 * 4;
    if e < grouped {
        (e / 4) * 4 * stride + comp * 4 + e % 4
    } else {
        grouped * stride + (e - grouped) * stride + comp
    }
}

/// Stored position of every number of a row given in logical order (vertex by vertex, then
/// face by face, see the module docs); `sections` are (stride, count) of vertices and faces.
pub fn row_order(sections: [(usize, usize); 2]) -> Vec<u32> {
    let mut order = Vec::with_capacity(sections[0].0 * sections[0].1 + sections[1].0 * sections[1].1);
    let mut base = 0;
    for (stride, count) in sections {
        for e in 0..count {
            for comp in 0..stride {
                order.push((base + slot(e, comp, count, stride)) as u32);
            }
        }
        base += stride * count;
    }
    order
}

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

    /// The stored row of point `i` (0-based within this shard), as f64.
    /// The numbers are returned in the logical order of the module docs, whatever the
    /// grouping in storage.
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

    /// Writes the deformed points (`dim` numbers each) for `frame` into `out`.
    pub fn apply_f64(&self, frame: &Frame, out: &mut [f64]) {
        self.apply_generic(frame, out)
    }

    /// Same as [`Coordinates::apply_f64`], writing f32.
    pub fn apply_f32(&self, frame: &Frame, out: &mut [f32]) {
        self.apply_generic(frame, out)
    }

    fn apply_generic<O: OutScalar>(&self, frame: &Frame, out: &mut [O]) {
        let d = self.layout.dim;
        assert_eq!(out.len(), d * self.count, "output buffer length");
        assert_eq!(frame.row_len, self.layout.row_len(), "frame built for another layout");
        let n = self.layout.row_len();
        let l = self.layout;
        match (&self.data, &frame.split3) {
            (Data::F32(v), Some(k)) if l.method == Method::Somigliana && d == 3 && k.len() == 6 * l.vertices + 4 * l.faces => {
                // x = post · y + center, written out for 3D (no per-point solve here).
                let (p, c) = (&frame.post, frame.center);
                for (row, o) in v.chunks_exact(n).zip(out.chunks_exact_mut(3)) {
                    let [y0, y1, y2] = lanes::somigliana3_row(row, k, l.vertices, l.faces);
                    o[0] = O::from_f64(p[0] * y0 + p[3] * y1 + p[6] * y2 + c[0]);
                    o[1] = O::from_f64(p[1] * y0 + p[4] * y1 + p[7] * y2 + c[1]);
                    o[2] = O::from_f64(p[2] * y0 + p[5] * y1 + p[8] * y2 + c[2]);
                }
            }
            (Data::F32(v), None) if l.method == Method::Somigliana && d == 3 && frame.local3.as_ref().is_some_and(|k| k.len() == 72 * l.vertices + 12 * l.faces) => {
                let k = frame.local3.as_ref().expect("checked above");
                for (row, o) in v.chunks_exact(n).zip(out.chunks_exact_mut(3)) {
                    let acc = somigliana3_local_row(row, k, l.vertices, l.faces);
                    finish_point(&acc, frame, o);
                }
            }
            (Data::F32(v), _) => apply_rows(v, &frame.coef_cm32, n, frame, out),
            (Data::F64(v), _) => apply_rows(v, &frame.coef_cm, n, frame, out),
        }
    }
}

/// Output element type of [`Coordinates::apply_f64`] / [`Coordinates::apply_f32`].
pub trait OutScalar: Copy {
    fn from_f64(x: f64) -> Self;
}
impl OutScalar for f32 {
    fn from_f64(x: f64) -> Self {
        x as f32
    }
}
impl OutScalar for f64 {
    fn from_f64(x: f64) -> Self {
        x
    }
}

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
        dot8(x, c)
    }
}

impl StoreScalar for f32 {
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn dot3_fused(row: &[f32], coef_cm: &[f32], n: usize, width: usize, acc: &mut [f64; 12]) -> bool {
        // One pass over short rows; long rows (large cages) measured faster as three passes.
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
            dot8(x, c)
        }
    }
}

impl StoreScalar for f64 {
    fn to_f64(self) -> f64 {
        self
    }
}

const LANES: usize = 16;

/// Dot product with 16 independent lanes, so that it vectorizes (SSE natively, simd128 in
/// wasm) without reassociating floating-point sums.
#[inline(always)]
fn dot8<S: StoreScalar>(x: &[S], c: &[S]) -> f64 {
    let (x8, xr) = x.as_chunks::<LANES>();
    let (c8, cr) = c[..x.len()].as_chunks::<LANES>();
    let mut acc = [S::default(); LANES];
    for (a, b) in x8.iter().zip(c8) {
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
/// column (the row stays in L1 between them). The `M` columns (after the first `dim`) read only the first `m_len` numbers.
#[inline(always)]
fn point_outputs<S: StoreScalar>(row: &[S], coef_cm: &[S], n: usize, frame: &Frame, acc: &mut [f64; 12]) {
    if S::dot3_fused(row, coef_cm, n, frame.width, acc) {
        return;
    }
    for (w, a) in acc.iter_mut().enumerate().take(frame.width) {
        let len = if w < frame.dim { n } else { frame.m_len };
        *a = S::dot(&row[..len], &coef_cm[w * n..w * n + len]);
    }
}

fn finish_point<O: OutScalar>(acc: &[f64], frame: &Frame, out: &mut [O]) {
    let d = frame.dim;
    let mut x = [0.0f64; 3];
    if frame.solve {
        if d == 2 {
            let m = DMat2::from_cols_slice(&acc[2..6]);
            let rhs = DVec2::new(acc[0], acc[1]);
            let det = m.determinant();
            let p = if det.abs() > 1e-12 { m.inverse() * rhs } else { rhs };
            x[0] = p.x;
            x[1] = p.y;
        } else {
            let m = DMat3::from_cols_slice(&acc[3..12]);
            let rhs = DVec3::new(acc[0], acc[1], acc[2]);
            let det = m.determinant();
            let p = if det.abs() > 1e-12 { m.inverse() * rhs } else { rhs };
            x = p.to_array();
        }
    } else {
        // x = post · y (post column-major d×d).
        for (r, xr) in x.iter_mut().enumerate().take(d) {
            *xr = (0..d).map(|c| frame.post[c * d + r] * acc[c]).sum();
        }
    }
    for k in 0..d {
        out[k] = O::from_f64(x[k] + frame.center[k]);
    }
}

fn apply_rows<S: StoreScalar, O: OutScalar>(data: &[S], coef_cm: &[S], n: usize, frame: &Frame, out: &mut [O]) {
    let d = frame.dim;
    let count = out.len() / d;
    let mut acc = [0.0f64; 12];
    for i in 0..count {
        let row = &data[i * n..(i + 1) * n];
        point_outputs(row, coef_cm, n, frame, &mut acc);
        finish_point(&acc[..frame.width], frame, &mut out[i * d..(i + 1) * d]);
    }
}

/// Explicit 4-lane f32 vectors: simd128 in wasm, SSE2 on x86-64 (both always present for
/// the builds we ship), so the block kernel below vectorizes predictably.
mod lanes {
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

    /// The β = 0 3D Somigliana output of one stored row in the frame of the global rotation
    /// (see [`super::Frame::split3`]): `Σ_i [c₁ (q_i u_i + w_i × u_i) + c₂ Q_i u_i] +
    /// Σ_k (a_k A_k + s_k g_k)`, with `p₁ = c₁ u_i`, `p₂ = c₂ u_i` from the frame. Four
    /// vertices (faces) per step, one lane each, in the grouped order of [`super::row_order`];
    /// then the leftover vertices and faces one by one. About 20 operations per vertex instead of 27
    /// multiply-adds, and 6 coefficients read per vertex instead of 27.
    #[inline(always)]
    pub fn somigliana3_row(row: &[f32], k: &[f32], nv: usize, nf: usize) -> [f64; 3] {
        assert!(row.len() >= 9 * nv + 4 * nf && k.len() >= 6 * nv + 4 * nf);
        let (vb, fb) = (nv / 4, nf / 4);
        let (d, c) = (row.as_ptr(), k.as_ptr());
        let (mut ax, mut ay, mut az) = (zero(), zero(), zero());
        // Three passes over the vertex groups (trace and diagonal, off-diagonal, w), each with
        // few vectors live: V8 loads a whole group before computing, and with all 15 vectors
        // of a group live it spilled about ten of them and the accumulators (in cache this
        // split ran about 17 % faster in a microbenchmark of this kernel, and 5 % in the library).
        // SAFETY (all three loops): group b reads row[36b..36b+36] and k[24b..24b+24], within
        // the 9nv and 6nv numbers asserted above.
        for b in 0..vb {
            unsafe {
                let (d, c) = (d.add(36 * b), c.add(24 * b));
                let (qxx, qyy, qzz) = (load(d), load(d.add(4)), load(d.add(8)));
                let q = add(add(qxx, qyy), qzz);
                ax = add(ax, add(mul(q, load(c)), mul(qxx, load(c.add(12)))));
                ay = add(ay, add(mul(q, load(c.add(4))), mul(qyy, load(c.add(16)))));
                az = add(az, add(mul(q, load(c.add(8))), mul(qzz, load(c.add(20)))));
            }
        }
        for b in 0..vb {
            unsafe {
                let (d, c) = (d.add(36 * b), c.add(24 * b));
                let (qxy, qxz, qyz) = (load(d.add(12)), load(d.add(16)), load(d.add(20)));
                let (p2x, p2y, p2z) = (load(c.add(12)), load(c.add(16)), load(c.add(20)));
                ax = add(ax, add(mul(qxy, p2y), mul(qxz, p2z)));
                ay = add(ay, add(mul(qxy, p2x), mul(qyz, p2z)));
                az = add(az, add(mul(qxz, p2x), mul(qyz, p2y)));
            }
        }
        for b in 0..vb {
            unsafe {
                let (d, c) = (d.add(36 * b), c.add(24 * b));
                let (wx, wy, wz) = (load(d.add(24)), load(d.add(28)), load(d.add(32)));
                let (p1x, p1y, p1z) = (load(c), load(c.add(4)), load(c.add(8)));
                ax = add(ax, sub(mul(wy, p1z), mul(wz, p1y)));
                ay = add(ay, sub(mul(wz, p1x), mul(wx, p1z)));
                az = add(az, sub(mul(wx, p1y), mul(wy, p1x)));
            }
        }
        let (fd, fc) = (9 * nv, 6 * nv);
        let (mut bx, mut by, mut bz) = (zero(), zero(), zero());
        for b in 0..fb {
            // SAFETY: face block b reads 16 numbers from 9nv + 16b and from 6nv + 16b.
            unsafe {
                let (d, c) = (d.add(fd + 16 * b), c.add(fc + 16 * b));
                let (a, gx, gy, gz) = (load(d), load(d.add(4)), load(d.add(8)), load(d.add(12)));
                let (cx, cy, cz, s) = (load(c), load(c.add(4)), load(c.add(8)), load(c.add(12)));
                bx = add(bx, add(mul(a, cx), mul(gx, s)));
                by = add(by, add(mul(a, cy), mul(gy, s)));
                bz = add(bz, add(mul(a, cz), mul(gz, s)));
            }
        }
        let mut t = [hsum(add(ax, bx)), hsum(add(ay, by)), hsum(add(az, bz))];
        let (rv, kv) = (row[36 * vb..9 * nv].as_chunks::<9>().0, k[24 * vb..6 * nv].as_chunks::<6>().0);
        for (r, p) in rv.iter().zip(kv) {
            let q = r[0] + r[1] + r[2];
            t[0] += (q * p[0] + r[0] * p[3] + r[3] * p[4] + r[4] * p[5] + r[7] * p[2] - r[8] * p[1]) as f64;
            t[1] += (q * p[1] + r[3] * p[3] + r[1] * p[4] + r[5] * p[5] + r[8] * p[0] - r[6] * p[2]) as f64;
            t[2] += (q * p[2] + r[4] * p[3] + r[5] * p[4] + r[2] * p[5] + r[6] * p[1] - r[7] * p[0]) as f64;
        }
        let (rf, kf) = (row[fd + 16 * fb..fd + 4 * nf].as_chunks::<4>().0, k[fc + 16 * fb..fc + 4 * nf].as_chunks::<4>().0);
        for (r, p) in rf.iter().zip(kf) {
            t[0] += (r[0] * p[0] + r[1] * p[3]) as f64;
            t[1] += (r[0] * p[1] + r[2] * p[3]) as f64;
            t[2] += (r[0] * p[2] + r[3] * p[3]) as f64;
        }
        t
    }
}

/// Four lanes per element group: `acc[o] += Σ_j x_j · c[j·OUT + o]` over `groups` groups,
/// where group `b` holds its stored numbers `first..first + IN` at `d + dstride·b + 4·j` and
/// its coefficients at `c + cstride·b + 4·(cfirst + j·OUT + o)`.
///
/// # Safety
/// Every address named above must hold 4 readable f32.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
unsafe fn grouped_pass<const IN: usize, const OUT: usize>(
    d: *const f32,
    dstride: usize,
    first: usize,
    c: *const f32,
    cstride: usize,
    cfirst: usize,
    groups: usize,
    acc: &mut [lanes::V; OUT],
) {
    for b in 0..groups {
        let (db, cb) = (d.add(dstride * b + 4 * first), c.add(cstride * b + 4 * cfirst));
        for j in 0..IN {
            let x = lanes::load(db.add(4 * j));
            for (o, a) in acc.iter_mut().enumerate() {
                *a = lanes::madd(*a, x, lanes::load(cb.add(4 * (j * OUT + o))));
            }
        }
    }
}

/// The β > 0 3D Somigliana outputs of one stored row (rhs, then `M` column-major, as the
/// dense columns give them) from the grouped coefficients of [`Frame::local3`].
#[inline(always)]
fn somigliana3_local_row(row: &[f32], k: &[f32], nv: usize, nf: usize) -> [f64; 12] {
    assert!(row.len() >= 9 * nv + 4 * nf && k.len() >= 72 * nv + 12 * nf);
    let (vb, fb) = (nv / 4, nf / 4);
    let z = lanes::zero();
    let (mut rhs, mut sym, mut w) = ([z; 3], [z; 6], [z; 3]);
    let (d, c) = (row.as_ptr(), k.as_ptr());
    // SAFETY: vertex group b spans row[36b..36b+36] and k[288b..288b+288], face group b
    // row[9nv+16b..+16] and k[72nv+48b..+48], all within the lengths asserted above.
    unsafe {
        grouped_pass::<9, 3>(d, 36, 0, c, 288, 0, vb, &mut rhs);
        grouped_pass::<6, 6>(d, 36, 0, c, 288, 27, vb, &mut sym);
        grouped_pass::<3, 3>(d, 36, 6, c, 288, 63, vb, &mut w);
        grouped_pass::<4, 3>(d.add(9 * nv), 16, 0, c.add(72 * nv), 48, 0, fb, &mut rhs);
    }
    let (mut r, mut s, mut a) = (rhs.map(lanes::hsum), sym.map(lanes::hsum), w.map(lanes::hsum));
    let (rv, kv) = (row[36 * vb..9 * nv].as_chunks::<9>().0, k[288 * vb..72 * nv].as_chunks::<72>().0);
    for (x, p) in rv.iter().zip(kv) {
        for j in 0..9 {
            for o in 0..3 {
                r[o] += (x[j] * p[3 * j + o]) as f64;
            }
        }
        for j in 0..6 {
            for o in 0..6 {
                s[o] += (x[j] * p[27 + 6 * j + o]) as f64;
            }
        }
        for j in 0..3 {
            for o in 0..3 {
                a[o] += (x[6 + j] * p[63 + 3 * j + o]) as f64;
            }
        }
    }
    let (fd, fc) = (9 * nv, 72 * nv);
    let (rf, kf) = (row[fd + 16 * fb..fd + 4 * nf].as_chunks::<4>().0, k[fc + 48 * fb..fc + 12 * nf].as_chunks::<12>().0);
    for (x, p) in rf.iter().zip(kf) {
        for j in 0..4 {
            for o in 0..3 {
                r[o] += (x[j] * p[3 * j + o]) as f64;
            }
        }
    }
    // M = S + skew(W), S = [xx yy zz xy xz yz], skew(W) v = W × v; column-major.
    [
        r[0], r[1], r[2],
        s[0], s[3] + a[2], s[4] - a[1],
        s[3] - a[2], s[1], s[5] + a[0],
        s[4] + a[1], s[5] - a[0], s[2],
    ]
}

/// Per-frame coefficients: everything a deformed cage determines before touching a point.
#[derive(Debug, Clone)]
pub struct Frame {
    pub dim: usize,
    /// Columns: `dim` (no per-point solve) or `dim + dim²` (rhs, then `M` column-major).
    pub width: usize,
    pub solve: bool,
    pub row_len: usize,
    /// `row_len × width`, row-major, f64, in the logical order of the stored numbers (as built).
    pub coef: Vec<f64>,
    /// The same, column-major (`width` columns of `row_len`) in the stored (grouped) order of
    /// [`row_order`], f64 and f32, as applied by the general kernel.
    pub coef_cm: Vec<f64>,
    pub coef_cm32: Vec<f32>,
    /// Leading numbers of a row that the `M` columns read (the vertex numbers: faces add
    /// nothing to `M`); `row_len` when there is no solve.
    pub m_len: usize,
    /// β = 0 3D Somigliana only: `p₁ = c₁ u_i`, `p₂ = c₂ u_i` per vertex (6 numbers, `u_i` the
    /// centred deformed vertex in R's frame) and `A_k`, `s_k` per face (4 numbers), grouped
    /// by four like the rows, for `lanes::somigliana3_row`. The kernel uses the structure
    /// of `T_i = c₁ (q_i I + W_i) + c₂ Q_i` instead of a dense 3-column product.
    pub split3: Option<Vec<f32>>,
    /// β > 0 3D Somigliana only: per vertex 72 numbers (rhs from each of the 9 stored
    /// numbers, 27; the symmetric part of `M` from the 6 `Q` numbers, 36; the axial vector
    /// `c₁ R_i w_i` of its antisymmetric part from the 3 `w` numbers, 9) and per face 12 (rhs
    /// from each of the 4), grouped by four like the rows, for `somigliana3_local_row`:
    /// 72 multiply-adds per vertex instead of the dense 108, in three short passes.
    pub local3: Option<Vec<f32>>,
    /// Added to every output point (the deformed cage's centroid).
    pub center: [f64; 3],
    /// Without the per-point solve, the output is `post · y + center` (column-major d×d): the
    /// Somigliana coefficients are built in the frame of the global rotation R, as in the
    /// spec's β = 0 form of step 7, `x̃ = R [Σ T_i Rᵀ ṽ_i + Σ m′_k K_k n⁰_k]`.
    pub post: [f64; 9],
    sections: [(usize, usize); 2],
}

impl Frame {
    /// `sections`: (stride, count) of the vertex numbers and of the face numbers.
    fn new(dim: usize, solve: bool, sections: [(usize, usize); 2], center: [f64; 3]) -> Frame {
        let width = if solve { dim + dim * dim } else { dim };
        let row_len = sections[0].0 * sections[0].1 + sections[1].0 * sections[1].1;
        let mut post = [0.0; 9];
        for k in 0..dim {
            post[k * dim + k] = 1.0;
        }
        Frame {
            dim,
            width,
            solve,
            row_len,
            coef: vec![0.0; row_len * width],
            coef_cm: Vec::new(),
            coef_cm32: Vec::new(),
            m_len: if solve { sections[0].0 * sections[0].1 } else { row_len },
            split3: None,
            local3: None,
            center,
            post,
            sections,
        }
    }

    fn set_post(&mut self, m: &[f64]) {
        self.post[..m.len()].copy_from_slice(m);
    }

    /// Transposes the coefficients, built row by row in logical order, into the column-major,
    /// grouped order applied.
    fn done(mut self) -> Frame {
        let (n, w) = (self.row_len, self.width);
        let order = row_order(self.sections);
        let mut cm = vec![0.0; n * w];
        for (j, &pj) in order.iter().enumerate() {
            for c in 0..w {
                cm[c * n + pj as usize] = self.coef[j * w + c];
            }
        }
        self.coef_cm32 = cm.iter().map(|x| *x as f32).collect();
        self.coef_cm = cm;
        self
    }

    fn set(&mut self, row: usize, vals: &[f64]) {
        let w = self.width;
        self.coef[row * w..row * w + vals.len()].copy_from_slice(vals);
    }

    /// Mean value coordinates: `x̃ = Σ φ_i ṽ_i`. `def` is flat (`dim` per vertex).
    pub fn mvc(dim: usize, def: &[f64]) -> Frame {
        let nv = def.len() / dim;
        let c = centroid(dim, def);
        let mut f = Frame::new(dim, false, [(1, nv), (0, 0)], c);
        for i in 0..nv {
            let u: Vec<f64> = (0..dim).map(|k| def[i * dim + k] - c[k]).collect();
            f.set(i, &u);
        }
        f.done()
    }

    /// 2D Green coordinates: `x̃ = Σ φ_i ṽ_i + Σ ψ_k s_k ñ_k`, `s_k = L_k/L⁰_k`.
    pub fn green2(cage: &Cage2, def: &[DVec2]) -> Frame {
        let nv = cage.len();
        let c = centroid2(def);
        let mut f = Frame::new(2, false, [(1, nv), (1, nv)], [c.x, c.y, 0.0]);
        for (i, v) in def.iter().enumerate() {
            let u = *v - c;
            f.set(i, &[u.x, u.y]);
        }
        let (l0, l1, n1) = (cage.lengths_of(&cage.verts), cage.lengths_of(def), cage.normals_of(def));
        for k in 0..nv {
            let g = n1[k] * (l1[k] / l0[k]);
            f.set(nv + k, &[g.x, g.y]);
        }
        f.done()
    }

    /// 3D Green coordinates: `x̃ = Σ φ_i ṽ_i + Σ ψ_k s_k ñ_k`, `s_k = ‖F_k‖/√2`.
    pub fn green3(cage: &Cage3, def: &[DVec3]) -> Frame {
        let nv = cage.len();
        let c = centroid3(def);
        let mut f = Frame::new(3, false, [(1, nv), (1, cage.faces.len())], c.to_array());
        for (i, v) in def.iter().enumerate() {
            f.set(i, &(*v - c).to_array());
        }
        let n1 = cage.normals_of(def);
        for (k, t) in cage.faces.iter().enumerate() {
            let rest = [cage.verts[t[0]], cage.verts[t[1]], cage.verts[t[2]]];
            let (frob2, _) = face_gradient(rest, [def[t[0]], def[t[1]], def[t[2]]]);
            f.set(nv + k, &(n1[k] * (frob2 / 2.0).sqrt()).to_array());
        }
        f.done()
    }

    /// 2D Somigliana coefficients for a pose (spec §4, step 7). `solve` adds `M(x)`; it is
    /// needed only when the vertex rotations differ (β > 0).
    pub fn somigliana2(cage: &Cage2, def: &[DVec2], pose: &Pose2, nu: f64, solve: bool) -> Frame {
        let nv = cage.len();
        let (c1, c2) = traction_factors(2, nu);
        let c = centroid2(def);
        let vs = somigliana2::VERTEX_STRIDE;
        let mut f = Frame::new(2, solve, [(vs, nv), (somigliana2::FACE_STRIDE, nv)], [c.x, c.y, 0.0]);
        // Without the solve every rotation is R: build in R's frame (y = Rᵀ(x̃ − c)), where
        // the rotation columns are unit vectors and many coefficients vanish; then x̃ = R y + c.
        let global = DMat2::from_angle(pose.similarity.angle);
        if !solve {
            f.set_post(&global.to_cols_array());
        }
        for i in 0..nv {
            let r = if solve { DMat2::from_angle(pose.vertex_angle[i]) } else { DMat2::IDENTITY };
            let (cx, cy) = (r.x_axis, r.y_axis);
            let u = if solve { def[i] - c } else { global.transpose() * (def[i] - c) };
            let z = r.transpose() * u;
            let ju = DVec2::new(-u.y, u.x);
            let rows = [u * c1 + cx * (c2 * z.x), u * c1 + cy * (c2 * z.y), (cx * z.y + cy * z.x) * c2, ju * c1];
            // M contributions (column-major 2×2).
            let outer = |a: DVec2, b: DVec2| [a.x * b.x, a.y * b.x, a.x * b.y, a.y * b.y];
            let (oxx, oyy, oxy, oyx) = (outer(cx, cx), outer(cy, cy), outer(cx, cy), outer(cy, cx));
            let ms: [[f64; 4]; 4] = [
                [c1 + c2 * oxx[0], c2 * oxx[1], c2 * oxx[2], c1 + c2 * oxx[3]],
                [c1 + c2 * oyy[0], c2 * oyy[1], c2 * oyy[2], c1 + c2 * oyy[3]],
                [c2 * (oxy[0] + oyx[0]), c2 * (oxy[1] + oyx[1]), c2 * (oxy[2] + oyx[2]), c2 * (oxy[3] + oyx[3])],
                [0.0, c1, -c1, 0.0],
            ];
            for j in 0..vs {
                let row = vs * i + j;
                if solve {
                    let m = ms[j];
                    f.set(row, &[rows[j].x, rows[j].y, m[0], m[1], m[2], m[3]]);
                } else {
                    f.set(row, &[rows[j].x, rows[j].y]);
                }
            }
        }
        let kappa = 1.0 / (8.0 * PI * (1.0 - nu));
        let base = vs * nv;
        for k in 0..nv {
            let m = pose.balanced[k];
            let (r, t) = if solve {
                (DMat2::from_angle(pose.edge_angle[k]), pose.direction[k])
            } else {
                (DMat2::IDENTITY, global.transpose() * pose.direction[k])
            };
            let l = t * (-kappa * (3.0 - 4.0 * nu) * m);
            let gx = r.x_axis * (kappa * m);
            let gy = r.y_axis * (kappa * m);
            let fs = somigliana2::FACE_STRIDE;
            f.set(base + fs * k, &[l.x, l.y]);
            f.set(base + fs * k + 1, &[gx.x, gx.y]);
            f.set(base + fs * k + 2, &[gy.x, gy.y]);
        }
        f.done()
    }

    /// 3D Somigliana coefficients for a pose (spec §4, step 7).
    pub fn somigliana3(cage: &Cage3, def: &[DVec3], pose: &Pose3, nu: f64, solve: bool) -> Frame {
        let nv = cage.len();
        let nf = cage.faces.len();
        let (c1, c2) = traction_factors(3, nu);
        let c = centroid3(def);
        let vs = somigliana3::VERTEX_STRIDE;
        let fs = somigliana3::FACE_STRIDE;
        let mut f = Frame::new(3, solve, [(vs, nv), (fs, nf)], c.to_array());
        // Without the solve every rotation is R: build in R's frame, then x̃ = R y + c.
        let global = DMat3::from_quat(pose.similarity.rotation);
        let mut split = vec![0f32; if solve { 0 } else { 6 * nv + 4 * nf }];
        let mut local = vec![0f32; if solve { 72 * nv + 12 * nf } else { 0 }];
        if !solve {
            f.set_post(&global.to_cols_array());
        }
        for i in 0..nv {
            let r = if solve { DMat3::from_quat(pose.vertex_rotation[i]) } else { DMat3::IDENTITY };
            let cols = [r.x_axis, r.y_axis, r.z_axis];
            let u = if solve { def[i] - c } else { global.transpose() * (def[i] - c) };
            if !solve {
                let p = [u * c1, u * c2];
                for comp in 0..6 {
                    split[slot(i, comp, nv, 6)] = p[comp / 3][comp % 3] as f32;
                }
            }
            let z = r.transpose() * u;
            let za = z.to_array();
            // Order of the stored numbers: Qxx Qyy Qzz Qxy Qxz Qyz wx wy wz.
            let pairs = [(0usize, 1usize), (0, 2), (1, 2)];
            let mut rhs = [DVec3::ZERO; 9];
            let mut mm = [DMat3::ZERO; 9];
            for a in 0..3 {
                rhs[a] = u * c1 + cols[a] * (c2 * za[a]);
                mm[a] = DMat3::IDENTITY * c1 + outer3(cols[a], cols[a]) * c2;
            }
            for (p, &(a, b)) in pairs.iter().enumerate() {
                rhs[3 + p] = (cols[a] * za[b] + cols[b] * za[a]) * c2;
                mm[3 + p] = (outer3(cols[a], cols[b]) + outer3(cols[b], cols[a])) * c2;
            }
            for a in 0..3 {
                rhs[6 + a] = cols[a].cross(u) * c1;
                mm[6 + a] = skew3(cols[a]) * c1;
            }
            if solve {
                let mut vals = [0.0f64; 72];
                for j in 0..9 {
                    vals[3 * j..3 * j + 3].copy_from_slice(&rhs[j].to_array());
                }
                for j in 0..6 {
                    let m = &mm[j];
                    let sym = [m.x_axis.x, m.y_axis.y, m.z_axis.z, m.y_axis.x, m.z_axis.x, m.z_axis.y];
                    vals[27 + 6 * j..33 + 6 * j].copy_from_slice(&sym);
                }
                for j in 0..3 {
                    vals[63 + 3 * j..66 + 3 * j].copy_from_slice(&(cols[j] * c1).to_array());
                }
                for (comp, x) in vals.iter().enumerate() {
                    local[slot(i, comp, nv, 72)] = *x as f32;
                }
            }
            for j in 0..vs {
                let row = vs * i + j;
                if solve {
                    let mut vals = [0.0; 12];
                    vals[..3].copy_from_slice(&rhs[j].to_array());
                    vals[3..].copy_from_slice(&mm[j].to_cols_array());
                    f.set(row, &vals);
                } else {
                    f.set(row, &rhs[j].to_array());
                }
            }
        }
        let kappa = 1.0 / (16.0 * PI * (1.0 - nu));
        let base = vs * nv;
        for k in 0..nf {
            let m = pose.balanced[k];
            let (r, t) = if solve {
                (DMat3::from_quat(pose.face_rotation[k]), pose.direction[k])
            } else {
                (DMat3::IDENTITY, global.transpose() * pose.direction[k])
            };
            let a = t * (kappa * (3.0 - 4.0 * nu) * m);
            f.set(base + fs * k, &a.to_array());
            f.set(base + fs * k + 1, &(r.x_axis * (kappa * m)).to_array());
            f.set(base + fs * k + 2, &(r.y_axis * (kappa * m)).to_array());
            f.set(base + fs * k + 3, &(r.z_axis * (kappa * m)).to_array());
            if !solve {
                let vals = [a.x, a.y, a.z, kappa * m];
                for (comp, x) in vals.iter().enumerate() {
                    split[6 * nv + slot(k, comp, nf, 4)] = *x as f32;
                }
            } else {
                let g = [a, r.x_axis * (kappa * m), r.y_axis * (kappa * m), r.z_axis * (kappa * m)];
                for comp in 0..12 {
                    local[72 * nv + slot(k, comp, nf, 12)] = g[comp / 3][comp % 3] as f32;
                }
            }
        }
        if solve {
            f.local3 = Some(local);
        } else {
            f.split3 = Some(split);
        }
        f.done()
    }
}

fn outer3(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// The matrix of `v ↦ c × v`.
fn skew3(c: DVec3) -> DMat3 {
    DMat3::from_cols(DVec3::new(0.0, c.z, -c.y), DVec3::new(-c.z, 0.0, c.x), DVec3::new(c.y, -c.x, 0.0))
}

fn centroid(dim: usize, v: &[f64]) -> [f64; 3] {
    let n = (v.len() / dim) as f64;
    let mut c = [0.0; 3];
    for p in v.chunks_exact(dim) {
        for k in 0..dim {
            c[k] += p[k] / n;
        }
    }
    c
}

fn centroid2(v: &[DVec2]) -> DVec2 {
    v.iter().copied().sum::<DVec2>() / v.len() as f64
}

fn centroid3(v: &[DVec3]) -> DVec3 {
    v.iter().copied().sum::<DVec3>() / v.len() as f64
}

/// Options of a precompute.
#[derive(Debug, Clone, Copy)]
pub struct PrecomputeOptions {
    pub precision: Precision,
    /// Refuse to allocate more than this many bytes of coordinates.
    pub memory_limit: u64,
}

impl Default for PrecomputeOptions {
    fn default() -> Self {
        PrecomputeOptions { precision: Precision::F32, memory_limit: 1_500_000_000 }
    }
}

/// An incremental precompute over a contiguous range of points: call [`Precompute::step`]
/// until it returns 0, reporting progress or cancelling in between, then
/// [`Precompute::finish`].
#[derive(Debug)]
pub struct Precompute {
    cage: AnyCage,
    coords: Coordinates,
    points: Vec<f64>,
    done: usize,
    scratch_v: Vec<f64>,
    scratch_f: Vec<f64>,
    /// Stored position of each logical number of a row ([`row_order`]).
    order: Vec<u32>,
    /// 3D Somigliana: the cage's point-independent data (face geometry, edge table).
    prep3: Option<somigliana3::Prepared>,
}

/// Checks a flat point array: length multiple of `dim`, finite, and (for methods defined
/// only inside) strictly inside the cage. Point indices in messages are `offset + i`.
pub fn check_points(cage: &AnyCage, method: Method, points: &[f64], offset: usize) -> Result<(), Error> {
    let d = cage.dim();
    if !points.len().is_multiple_of(d) {
        return Err(Error::BadPoints {
            message: format!("point array has length {}, which is not a multiple of {d}", points.len()),
        });
    }
    if let Some(i) = points.chunks_exact(d).position(|p| p.iter().any(|x| !x.is_finite())) {
        return Err(Error::BadPoints { message: format!("point {} has a non-finite coordinate", offset + i) });
    }
    if method.inside_only() {
        let total = points.len() / d;
        let mut first = Vec::new();
        let mut count = 0;
        for (i, p) in points.chunks_exact(d).enumerate() {
            if !cage.contains(p) {
                count += 1;
                if first.len() < 10 {
                    first.push(offset + i);
                }
            }
        }
        if count > 0 {
            return Err(Error::PointsOutside { count, total, first });
        }
    }
    Ok(())
}

impl Precompute {
    /// Validates the points of `range` (indices into `points`, in points not numbers),
    /// checks the memory estimate against the limit, and allocates the storage.
    pub fn new(
        cage: &AnyCage,
        method: Method,
        points: &[f64],
        range: Range<usize>,
        options: PrecomputeOptions,
    ) -> Result<Precompute, Error> {
        let d = cage.dim();
        if !points.len().is_multiple_of(d) {
            return Err(Error::BadPoints {
                message: format!("point array has length {}, which is not a multiple of {d}", points.len()),
            });
        }
        let n_all = points.len() / d;
        if range.start > range.end || range.end > n_all {
            return Err(Error::BadArgument {
                message: format!("point range {}..{} is not within the {n_all} points", range.start, range.end),
            });
        }
        let layout = Layout::new(cage, method);
        let count = range.end - range.start;
        let estimate = layout.estimate_bytes(count, options.precision);
        if estimate > options.memory_limit {
            return Err(Error::MemoryLimit { estimate, limit: options.memory_limit });
        }
        let pts = points[range.start * d..range.end * d].to_vec();
        check_points(cage, method, &pts, range.start)?;
        let len = count * layout.row_len();
        let mut data = match options.precision {
            Precision::F32 => Data::F32(Vec::new()),
            Precision::F64 => Data::F64(Vec::new()),
        };
        let reserve_failed = match &mut data {
            Data::F32(v) => v.try_reserve_exact(len).is_err(),
            Data::F64(v) => v.try_reserve_exact(len).is_err(),
        };
        if reserve_failed {
            return Err(Error::MemoryLimit { estimate, limit: options.memory_limit.min(estimate.saturating_sub(1)) });
        }
        match &mut data {
            Data::F32(v) => v.resize(len, 0.0),
            Data::F64(v) => v.resize(len, 0.0),
        }
        let vlen = layout.vertex_stride() * layout.vertices;
        let flen = layout.face_stride() * layout.faces;
        Ok(Precompute {
            cage: cage.clone(),
            coords: Coordinates { layout, start: range.start, count, data },
            points: pts,
            done: 0,
            scratch_v: vec![0.0; vlen],
            scratch_f: vec![0.0; flen],
            order: row_order(layout.sections()),
            prep3: match (cage, method) {
                (AnyCage::D3(c), Method::Somigliana) => Some(somigliana3::Prepared::new(&c.verts, &c.faces)),
                _ => None,
            },
        })
    }

    /// Points computed so far and in all.
    pub fn progress(&self) -> (usize, usize) {
        (self.done, self.coords.count)
    }

    /// Computes up to `max_points` more points; returns how many remain.
    pub fn step(&mut self, max_points: usize) -> usize {
        let d = self.cage.dim();
        let n = self.coords.layout.row_len();
        let end = (self.done + max_points).min(self.coords.count);
        for i in self.done..end {
            let p = &self.points[i * d..(i + 1) * d];
            let (v, f) = (&mut self.scratch_v, &mut self.scratch_f);
            match (&self.cage, self.coords.layout.method) {
                (AnyCage::D2(c), Method::Somigliana) => somigliana2::somigliana2_point(c, DVec2::new(p[0], p[1]), v, f),
                (AnyCage::D2(c), Method::Green) => green2::green2_point(c, DVec2::new(p[0], p[1]), v, f),
                (AnyCage::D2(c), Method::Mvc) => mvc2::mvc2_point(&c.verts, DVec2::new(p[0], p[1]), v),
                (AnyCage::D3(c), Method::Somigliana) => {
                    let prep = self.prep3.as_mut().expect("prepared with the precompute");
                    somigliana3::somigliana3_point_with(prep, &c.faces, DVec3::new(p[0], p[1], p[2]), v, f)
                }
                (AnyCage::D3(c), Method::Green) => {
                    green3::green3_point(&c.verts, &c.faces, DVec3::new(p[0], p[1], p[2]), v, f)
                }
                (AnyCage::D3(c), Method::Mvc) => mvc3::mvc3_point(&c.verts, &c.faces, DVec3::new(p[0], p[1], p[2]), v),
            }
            let order = &self.order;
            match &mut self.coords.data {
                Data::F32(out) => {
                    let row = &mut out[i * n..(i + 1) * n];
                    for (&j, x) in order.iter().zip(v.iter().chain(f.iter())) {
                        row[j as usize] = *x as f32;
                    }
                }
                Data::F64(out) => {
                    let row = &mut out[i * n..(i + 1) * n];
                    for (&j, x) in order.iter().zip(v.iter().chain(f.iter())) {
                        row[j as usize] = *x;
                    }
                }
            }
        }
        self.done = end;
        self.coords.count - self.done
    }

    /// The finished coordinates (panics if called before every point was computed).
    pub fn finish(self) -> Coordinates {
        assert_eq!(self.done, self.coords.count, "Precompute::finish before the last step");
        self.coords
    }
}

/// Computes the coordinates of `range` in one go, calling `progress(done, total)` every
/// `chunk` points; `progress` returning `false` cancels with [`Error::Cancelled`].
pub fn precompute(
    cage: &AnyCage,
    method: Method,
    points: &[f64],
    range: Range<usize>,
    options: PrecomputeOptions,
    progress: Option<&mut dyn FnMut(usize, usize) -> bool>,
) -> Result<Coordinates, Error> {
    let mut job = Precompute::new(cage, method, points, range, options)?;
    let chunk = 256;
    match progress {
        None => {
            job.step(usize::MAX);
        }
        Some(cb) => loop {
            let left = job.step(chunk);
            let (done, total) = job.progress();
            if !cb(done, total) && left > 0 {
                return Err(Error::Cancelled);
            }
            if left == 0 {
                break;
            }
        },
    }
    Ok(job.finish())
}
