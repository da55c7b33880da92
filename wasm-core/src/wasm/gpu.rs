//! What a GPU deformer (web/src/gpu) needs across the boundary: the stored rows in logical
//! order, blocked for the compute shader, and one pose's dense coefficients in logical row
//! order with what finishes a point (docs/math.md#step-7-per-point, #point-rotations,
//! #storage-order). No math here beyond reordering: the coefficients are the engine's dense
//! ones (the dense or the point-rotation kernel), built for f64 storage (where every method
//! and dimension has a dense kernel), rounded to f32.

use super::{js_err, params_of, RawCage, RawCoordinates};
use crate::cage::AnyCage;
use crate::deform::step7::{Columns, Dense, Kernel};
use crate::deform::Rotations;
use crate::engine::build_coefficients;
use crate::error::Error;
use crate::layout::{row_order, Layout, Precision};
use crate::method::Method;
use crate::store::Data;
use wasm_bindgen::prelude::*;

/// Points per block of [`RawCoordinates::gpu_rows`]: the shader's workgroup size.
pub const GPU_BLOCK: usize = 64;

/// One pose's coefficients for the GPU: `width` numbers per stored number, row-major in the
/// logical order of the row (`coefficients[j * width + c]`), plus the centroid, the rotation
/// that finishes a point, and how a point is finished (`mode`).
#[wasm_bindgen]
pub struct RawGpuFrame {
    coefficients: Vec<f32>,
    width: usize,
    m_len: usize,
    row_len: usize,
    dim: usize,
    solve: bool,
    mode: u32,
    center: [f64; 3],
    post: [f64; 9],
}

#[wasm_bindgen]
impl RawGpuFrame {
    /// `width × rowLength` f32, row-major in logical row order: the first `dim` of a row's
    /// `width` numbers give the right-hand side, the next `dim²` (with the solve) `M`
    /// column-major; past `mLength` the `M` numbers are zero (faces add nothing to `M`).
    pub fn coefficients(&self) -> Vec<f32> {
        self.coefficients.clone()
    }
    /// Numbers per stored number: `dim`, or `dim + dim²` with the solve.
    #[wasm_bindgen(getter)]
    pub fn width(&self) -> u32 {
        self.width as u32
    }
    /// Leading numbers of a row that contribute to `M` (`rowLength` without the solve).
    #[wasm_bindgen(getter, js_name = mLength)]
    pub fn m_length(&self) -> u32 {
        self.m_len as u32
    }
    #[wasm_bindgen(getter, js_name = rowLength)]
    pub fn row_length(&self) -> u32 {
        self.row_len as u32
    }
    #[wasm_bindgen(getter)]
    pub fn dim(&self) -> u32 {
        self.dim as u32
    }
    /// `true`: the point is `M⁻¹ rhs + center` (when `|det M| > 1e-12`, else `rhs + center`).
    #[wasm_bindgen(getter)]
    pub fn solve(&self) -> bool {
        self.solve
    }
    /// How a point is finished: 0 `post · rhs + center`; 1 the solve of `M(x)`; 2 point
    /// rotations (columns: `dim` face sums over the numbers from `mLength` on, then the Cayley
    /// coordinates (1 in 2D, 3 in 3D) and the `dim³` numbers of the `Z_ab` over the numbers
    /// before it; the point is `post · S (Σ S_ab Z_ab + F) + center` with `S = cay⁻¹(c)`).
    #[wasm_bindgen(getter)]
    pub fn mode(&self) -> u32 {
        self.mode
    }
    /// The deformed cage's centroid, added to every point (3 numbers; z = 0 in 2D).
    pub fn center(&self) -> Vec<f64> {
        self.center.to_vec()
    }
    /// Without the solve the point is `post · rhs + center` (`dim × dim`, column-major).
    pub fn post(&self) -> Vec<f64> {
        self.post[..self.dim * self.dim].to_vec()
    }
}

#[allow(clippy::too_many_arguments)]
fn gpu_frame_of(cage: &AnyCage, method: Method, deformed: &[f64], nu: f64, blend: f64, bulging: u32, sigma: f64, rotations: Option<u32>) -> Result<RawGpuFrame, Error> {
    let mut p = params_of(nu, blend, bulging, sigma)?;
    p.rotations = Rotations::from_code(rotations.unwrap_or(0))?;
    let pc = build_coefficients(cage, method, Precision::F64, deformed, &p)?;
    let (dense, cm, mode) = match &pc.kernel {
        Kernel::Dense(d @ Dense { columns: Columns::F64(c), .. }) => (d, c, pc.solve as u32),
        Kernel::PointRotation(d @ Dense { columns: Columns::F64(c), .. }) => (d, c, 2),
        _ => return Err(Error::BadArgument { message: "these parameters have no dense coefficients, which the GPU kernel needs".into() }),
    };
    let (n, w) = (pc.row_len, dense.width);
    let order = row_order(Layout::new(cage, method).sections());
    let mut coefficients = vec![0f32; n * w];
    for (j, &pj) in order.iter().enumerate() {
        for c in 0..w {
            coefficients[j * w + c] = cm[c * n + pj as usize] as f32;
        }
    }
    Ok(RawGpuFrame { coefficients, width: w, m_len: dense.m_len, row_len: n, dim: pc.dim, solve: pc.solve, mode, center: pc.center, post: pc.post })
}

/// One pose's coefficients for the GPU, for rows of `method` on `cage` (`bulging`: a
/// `Bulging` code, `rotations` a `Rotations` code, as `RawCoordinates::frame`).
#[allow(clippy::too_many_arguments)]
#[wasm_bindgen(js_name = gpuFrame)]
pub fn gpu_frame(cage: &RawCage, method: u32, deformed: &[f64], nu: f64, blend: f64, bulging: u32, sigma: f64, rotations: Option<u32>) -> Result<RawGpuFrame, JsError> {
    let m = Method::from_code(method).map_err(js_err)?;
    gpu_frame_of(&cage.cage, m, deformed, nu, blend, bulging, sigma, rotations).map_err(js_err)
}

#[wasm_bindgen]
impl RawCoordinates {
    /// The method's code (a `Method` code).
    #[wasm_bindgen(getter, js_name = methodCode)]
    pub fn method_code(&self) -> u32 {
        self.coords.layout.method as u32
    }

    /// One pose's coefficients for the GPU, for these coordinates' cage and method.
    #[wasm_bindgen(js_name = gpuFrame)]
    pub fn gpu_frame(&self, deformed: &[f64], nu: f64, blend: f64, bulging: u32, sigma: f64, rotations: Option<u32>) -> Result<RawGpuFrame, JsError> {
        gpu_frame_of(&self.cage, self.coords.layout.method, deformed, nu, blend, bulging, sigma, rotations).map_err(js_err)
    }

    /// Copies the rows of points `[first, first + count)` (0-based in this shard; `first` a
    /// multiple of 64) into `out` as f32, in logical order, blocked for the GPU: block `b` of
    /// 64 points holds number `j` of point `64 b + l` at `(b · rowLength + j) · 64 + l`, so
    /// that 64 threads reading number `j` read adjacent words. `out` holds whole blocks
    /// (`ceil(count / 64) · 64 · rowLength`); the lanes past `count` are zero.
    #[wasm_bindgen(js_name = gpuRows)]
    pub fn gpu_rows(&self, first: u32, count: u32, out: &mut [f32]) -> Result<(), JsError> {
        let (first, count) = (first as usize, count as usize);
        let n = self.coords.layout.row_len();
        let blocks = count.div_ceil(GPU_BLOCK);
        let bad = |message: String| Err(js_err(Error::BadArgument { message }));
        if !first.is_multiple_of(GPU_BLOCK) || first + count > self.coords.count {
            return bad(format!("rows [{first}, {}) are not a block-aligned range of this shard of {} points", first + count, self.coords.count));
        }
        if out.len() != blocks * GPU_BLOCK * n {
            return bad(format!("row buffer has length {}; {blocks} blocks of {GPU_BLOCK} rows of {n} need {}", out.len(), blocks * GPU_BLOCK * n));
        }
        out.fill(0.0);
        let order = row_order(self.coords.layout.sections());
        for i in 0..count {
            let (b, l) = (i / GPU_BLOCK, i % GPU_BLOCK);
            let src = (first + i) * n;
            let dst = b * n * GPU_BLOCK + l;
            match &self.coords.data {
                Data::F32(v) => {
                    for (j, &pj) in order.iter().enumerate() {
                        out[dst + j * GPU_BLOCK] = v[src + pj as usize];
                    }
                }
                Data::F64(v) => {
                    for (j, &pj) in order.iter().enumerate() {
                        out[dst + j * GPU_BLOCK] = v[src + pj as usize] as f32;
                    }
                }
            }
        }
        Ok(())
    }
}
