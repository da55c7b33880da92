//! The wasm-bindgen boundary: `Raw*` types only, no math.
//!
//! Conventions for JavaScript callers:
//! - Bulk data is flat typed arrays: positions `Float64Array` (xy or xyz per vertex),
//!   faces `Uint32Array` (3 per triangle), outputs written into a caller's
//!   `Float32Array`/`Float64Array` of the exact length (copied in and back).
//! - Every fallible call returns a JavaScript `Error` whose message is
//!   `"[code] human-readable text"`; the TypeScript layer turns it into a typed
//!   `CageError` / `SomiglianaError` with `code`. Inputs are validated here so that no
//!   call can panic (a panic would be a wasm trap).
//! - Every `Raw*` object owns wasm memory and must be freed with `free()` (the TypeScript
//!   wrappers do it in `dispose()`); `RawPrecompute::finish` consumes the job.

use crate::cage::AnyCage;
use crate::cage2::Cage2;
use crate::cage3::Cage3;
use crate::deform::step7::PoseCoefficients;
use crate::deform::{Bulging, Params, Rotations};
use crate::engine::{build_coefficients, check_output};
use crate::error::Error;
use crate::layout::{Layout, Precision};
use crate::method::Method;
use crate::precompute::{Precompute, PrecomputeOptions};
use crate::store::Coordinates;
use std::borrow::Cow;
use wasm_bindgen::prelude::*;

mod cagegen;
mod gpu;
mod pose2;
mod serial;

fn js_err(e: Error) -> JsError {
    JsError::new(&format!("[{}] {}", e.code(), e))
}

/// The crate version.
#[wasm_bindgen(js_name = coreVersion)]
pub fn core_version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// Every code that crosses this boundary, as JSON (see `crate::codes`): scripts/build.mjs
/// writes web/src/codes.generated.ts from it.
#[wasm_bindgen(js_name = boundaryCodes)]
pub fn boundary_codes() -> String {
    crate::codes::json()
}

/// A validated cage (2D polygon or 3D triangle mesh).
#[wasm_bindgen]
pub struct RawCage {
    cage: AnyCage,
}

#[wasm_bindgen]
impl RawCage {
    /// A 2D cage from `[x0, y0, x1, y1, …]` in boundary order (either orientation).
    #[wasm_bindgen(js_name = new2)]
    pub fn new2(positions: &[f64]) -> Result<RawCage, JsError> {
        Cage2::new(positions).map(|c| RawCage { cage: AnyCage::D2(c) }).map_err(|e| js_err(e.into()))
    }

    /// A 3D cage from flat xyz positions and flat triangle indices.
    #[wasm_bindgen(js_name = new3)]
    pub fn new3(positions: &[f64], faces: &[u32]) -> Result<RawCage, JsError> {
        Cage3::new(positions, faces).map(|c| RawCage { cage: AnyCage::D3(c) }).map_err(|e| js_err(e.into()))
    }

    /// 2 or 3.
    #[wasm_bindgen(getter)]
    pub fn dim(&self) -> u32 {
        self.cage.dim() as u32
    }

    #[wasm_bindgen(getter, js_name = vertexCount)]
    pub fn vertex_count(&self) -> u32 {
        self.cage.vertex_count() as u32
    }

    /// Faces (3D) or edges (2D).
    #[wasm_bindgen(getter, js_name = faceCount)]
    pub fn face_count(&self) -> u32 {
        self.cage.face_count() as u32
    }

    /// `true` when the input had the opposite orientation and the cage is used reversed (a warning).
    #[wasm_bindgen(getter)]
    pub fn reoriented(&self) -> bool {
        self.cage.reoriented()
    }

    /// The oriented faces (3D: 3 indices per face; 2D: 2 indices per edge, counter-clockwise).
    #[wasm_bindgen(js_name = orientedFaces)]
    pub fn oriented_faces(&self) -> Vec<u32> {
        match &self.cage {
            AnyCage::D2(c) => (0..c.len()).flat_map(|k| {
                let (a, b) = c.edge(k);
                [a as u32, b as u32]
            }).collect(),
            AnyCage::D3(c) => c.faces.iter().flat_map(|f| f.map(|i| i as u32)).collect(),
        }
    }

    /// For each point (flat, `dim` per point): 1 if strictly inside the cage, else 0.
    pub fn inside(&self, points: &[f64]) -> Result<Vec<u8>, JsError> {
        let d = self.cage.dim();
        if !points.len().is_multiple_of(d) {
            return Err(js_err(Error::BadPoints {
                message: format!("point array has length {}, which is not a multiple of {d}", points.len()),
            }));
        }
        Ok(points.chunks_exact(d).map(|p| self.cage.contains(p) as u8).collect())
    }

    /// Bytes the coordinates of `points` points would take (`precision`: 4 or 8 bytes).
    #[wasm_bindgen(js_name = estimateBytes)]
    pub fn estimate_bytes(&self, method: u32, points: u32, precision_bytes: u32) -> Result<f64, JsError> {
        let m = Method::from_code(method).map_err(js_err)?;
        let p = precision_of(precision_bytes).map_err(js_err)?;
        Ok(Layout::new(&self.cage, m).estimate_bytes(points as usize, p) as f64)
    }
}

fn precision_of(bytes: u32) -> Result<Precision, Error> {
    match bytes {
        4 => Ok(Precision::F32),
        8 => Ok(Precision::F64),
        _ => Err(Error::BadArgument { message: format!("precision must be 4 (f32) or 8 (f64) bytes, not {bytes}") }),
    }
}

/// An incremental precompute over a range of points: call `step` until it returns 0,
/// then `finish` (which consumes this object and returns the coordinates).
#[wasm_bindgen]
pub struct RawPrecompute {
    job: Option<Precompute>,
    cage: AnyCage,
}

#[wasm_bindgen]
impl RawPrecompute {
    /// `points` flat (`dim` per point); the range `[start, end)` counts points.
    /// `memory_limit` in bytes (refused beyond it, with the estimate in the message).
    #[wasm_bindgen(constructor)]
    pub fn new(
        cage: &RawCage,
        method: u32,
        points: &[f64],
        start: u32,
        end: u32,
        precision_bytes: u32,
        memory_limit: f64,
    ) -> Result<RawPrecompute, JsError> {
        let m = Method::from_code(method).map_err(js_err)?;
        let precision = precision_of(precision_bytes).map_err(js_err)?;
        if memory_limit.is_nan() || memory_limit <= 0.0 {
            return Err(js_err(Error::InvalidParameter { name: "memoryLimit", value: memory_limit, range: "> 0 bytes" }));
        }
        let opts = PrecomputeOptions { precision, memory_limit: memory_limit.min(u64::MAX as f64) as u64 };
        let job = Precompute::new(&cage.cage, m, points, start as usize..end as usize, opts).map_err(js_err)?;
        Ok(RawPrecompute { job: Some(job), cage: cage.cage.clone() })
    }

    /// Computes up to `max_points` more points; returns how many remain.
    pub fn step(&mut self, max_points: u32) -> Result<u32, JsError> {
        match &mut self.job {
            Some(j) => Ok(j.step(max_points.max(1) as usize) as u32),
            None => Err(js_err(Error::BadArgument { message: "RawPrecompute already finished".into() })),
        }
    }

    /// Points done so far.
    #[wasm_bindgen(getter)]
    pub fn done(&self) -> u32 {
        self.job.as_ref().map_or(0, |j| j.progress().0 as u32)
    }

    /// Points in all.
    #[wasm_bindgen(getter)]
    pub fn total(&self) -> u32 {
        self.job.as_ref().map_or(0, |j| j.progress().1 as u32)
    }

    /// The finished coordinates (fails if steps remain).
    pub fn finish(&mut self) -> Result<RawCoordinates, JsError> {
        match self.job.take() {
            Some(j) if j.progress().0 == j.progress().1 => Ok(RawCoordinates { coords: j.finish(), cage: self.cage.clone() }),
            Some(j) => {
                let (d, t) = j.progress();
                self.job = Some(j);
                Err(js_err(Error::BadArgument { message: format!("precompute not finished: {d} of {t} points done") }))
            }
            None => Err(js_err(Error::BadArgument { message: "RawPrecompute already finished".into() })),
        }
    }
}

/// The coefficients of one pose of the deformed cage, i.e. of one animation frame (the
/// TypeScript `DeformFrame`): build once, apply to every shard.
#[wasm_bindgen]
pub struct RawFrame {
    coefficients: PoseCoefficients,
    method: Method,
    /// The pose it was built from, to rebuild the coefficients for coordinates of the other
    /// storage precision.
    deformed: Vec<f64>,
    params: Params,
}

/// Stored coordinates of a range of points, with the cage they belong to.
#[wasm_bindgen]
pub struct RawCoordinates {
    coords: Coordinates,
    cage: AnyCage,
}

fn params_of(nu: f64, blend: f64, bulging: u32, sigma: f64) -> Result<Params, Error> {
    Ok(Params { nu, blend, bulging: Bulging::from_code(bulging)?, sigma, rotations: Rotations::Vertex })
}

#[wasm_bindgen]
impl RawCoordinates {
    #[wasm_bindgen(getter)]
    pub fn count(&self) -> u32 {
        self.coords.count as u32
    }
    #[wasm_bindgen(getter)]
    pub fn start(&self) -> u32 {
        self.coords.start as u32
    }
    #[wasm_bindgen(getter)]
    pub fn dim(&self) -> u32 {
        self.coords.layout.dim as u32
    }
    /// Stored numbers per point.
    #[wasm_bindgen(getter, js_name = rowLength)]
    pub fn row_length(&self) -> u32 {
        self.coords.layout.row_len() as u32
    }
    /// Stored bytes.
    #[wasm_bindgen(getter)]
    pub fn bytes(&self) -> f64 {
        self.coords.bytes() as f64
    }

    /// The largest partition-of-unity error over this shard's points (Somigliana at `nu`).
    #[wasm_bindgen(js_name = partitionOfUnityError)]
    pub fn partition_of_unity_error(&self, nu: f64) -> Result<f64, JsError> {
        crate::deform::params::check_nu(nu).map_err(js_err)?;
        Ok(self.coords.partition_of_unity_error(nu))
    }

    /// Reads every stored number once and returns their sum: the memory-streaming baseline
    /// of the benchmark (a deformation cannot be faster than this).
    #[wasm_bindgen(js_name = streamChecksum)]
    pub fn stream_checksum(&self) -> f64 {
        self.coords.stream_checksum()
    }

    /// Copies the stored row of point `i` (0-based in this shard) into `out` (f64).
    #[wasm_bindgen(js_name = readRow)]
    pub fn read_row(&self, i: u32, out: &mut [f64]) -> Result<(), JsError> {
        let n = self.coords.layout.row_len();
        if i as usize >= self.coords.count {
            return Err(js_err(Error::BadArgument { message: format!("point {i} is not in this shard of {} points", self.coords.count) }));
        }
        if out.len() != n {
            return Err(js_err(Error::BadArgument { message: format!("row buffer has length {}; the row has {n} numbers", out.len()) }));
        }
        out.copy_from_slice(&self.coords.row(i as usize));
        Ok(())
    }

    /// Builds the coefficients of one pose of the deformed cage (flat, rest vertex order)
    /// for coordinates like these. `bulging`: a `Bulging` code; `rotations`: a `Rotations`
    /// code (absent: the paper's vertex rotations).
    pub fn frame(&self, deformed: &[f64], nu: f64, blend: f64, bulging: u32, sigma: f64, rotations: Option<u32>) -> Result<RawFrame, JsError> {
        let mut p = params_of(nu, blend, bulging, sigma).map_err(js_err)?;
        p.rotations = Rotations::from_code(rotations.unwrap_or(0)).map_err(js_err)?;
        let method = self.coords.layout.method;
        let coefficients = build_coefficients(&self.cage, method, self.coords.precision(), deformed, &p).map_err(js_err)?;
        Ok(RawFrame { coefficients, method, deformed: deformed.to_vec(), params: p })
    }

    /// The frame's coefficients for these coordinates: as built, or rebuilt from its pose when
    /// these are stored in the other precision (the coefficients fit one kernel).
    fn coefficients_of<'a>(&self, f: &'a RawFrame) -> Result<Cow<'a, PoseCoefficients>, Error> {
        let (l, pc) = (&self.coords.layout, &f.coefficients);
        if f.method != l.method || pc.dim != l.dim || pc.row_len != l.row_len() {
            return Err(Error::BadArgument { message: "frame was built for other coordinates (method, dimension or cage differ)".into() });
        }
        if pc.precision == self.coords.precision() {
            return Ok(Cow::Borrowed(pc));
        }
        build_coefficients(&self.cage, f.method, self.coords.precision(), &f.deformed, &f.params).map(Cow::Owned)
    }

    /// Writes the deformed points of this shard into `out` (`dim` numbers per point).
    pub fn apply(&self, frame: &RawFrame, out: &mut [f32]) -> Result<(), JsError> {
        let pc = self.coefficients_of(frame).map_err(js_err)?;
        check_output(&self.coords, out.len()).map_err(js_err)?;
        self.coords.apply_f32(&pc, out);
        Ok(())
    }

    /// Same as `apply`, in f64.
    #[wasm_bindgen(js_name = applyF64)]
    pub fn apply_f64(&self, frame: &RawFrame, out: &mut [f64]) -> Result<(), JsError> {
        let pc = self.coefficients_of(frame).map_err(js_err)?;
        check_output(&self.coords, out.len()).map_err(js_err)?;
        self.coords.apply_f64(&pc, out);
        Ok(())
    }
}
