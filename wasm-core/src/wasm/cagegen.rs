//! The automatic cage generator across the wasm boundary ([`crate::cagegen`]), in slices so
//! that the TypeScript side can report progress and cancel between them.

use crate::cagegen::{CageGenError, CageJob, CageOptions, GeneratedCage};
use wasm_bindgen::prelude::*;

fn js_err(e: CageGenError) -> JsError {
    JsError::new(&format!("[{}] {}", e.code(), e))
}

/// An incremental cage generation: `step` until it returns `true`, then `finish`, then read
/// `positions` and `faces`. Free with `free()`.
#[wasm_bindgen]
pub struct RawCageJob {
    job: Option<CageJob>,
    result: Option<GeneratedCage>,
}

#[wasm_bindgen]
impl RawCageJob {
    /// Validates the mesh (flat xyz `positions`, flat triangle `indices`) and the options.
    #[wasm_bindgen(constructor)]
    pub fn new(positions: &[f64], indices: &[u32], faces: u32, offset: f64) -> Result<RawCageJob, JsError> {
        let job = CageJob::new(positions, indices, CageOptions { faces: faces as usize, offset }).map_err(js_err)?;
        Ok(RawCageJob { job: Some(job), result: None })
    }

    /// Runs about `budget` units of work; `true` when done (then call `finish`).
    pub fn step(&mut self, budget: u32) -> bool {
        self.job.as_mut().is_none_or(|j| j.step(budget as usize))
    }

    /// Fraction done, 0 … 1.
    #[wasm_bindgen(getter)]
    pub fn progress(&self) -> f64 {
        self.job.as_ref().map_or(1.0, |j| j.progress())
    }

    /// The current stage's name.
    #[wasm_bindgen(getter)]
    pub fn stage(&self) -> String {
        self.job.as_ref().map_or("done", |j| j.stage()).to_string()
    }

    /// Ends the job: the cage, or the error that stopped it.
    pub fn finish(&mut self) -> Result<(), JsError> {
        let job = self
            .job
            .take()
            .ok_or_else(|| js_err(CageGenError::Failed { message: "finish called twice".into() }))?;
        self.result = Some(job.finish().map_err(js_err)?);
        Ok(())
    }

    /// The cage's flat xyz positions (after `finish`).
    pub fn positions(&self) -> Vec<f64> {
        self.result.as_ref().map_or(Vec::new(), |r| r.positions.clone())
    }

    /// The cage's flat outward triangles, 0-based (after `finish`).
    pub fn faces(&self) -> Vec<u32> {
        self.result.as_ref().map_or(Vec::new(), |r| r.faces.clone())
    }
}
