//! The precompute: per-point coordinates of a range of points, computed in f64 and stored
//! in the layout of [`crate::layout`], in steps that can report progress or be cancelled.

use crate::cage::AnyCage;
use crate::coords::lane2::F2;
use crate::coords::{green2, green3, mvc2, mvc3, somigliana2, somigliana3};
use crate::error::Error;
use crate::layout::{row_order, Layout, Precision};
use crate::method::Method;
use crate::store::{Coordinates, Data};
use glam::{DVec2, DVec3};
use std::ops::Range;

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
        let mut inside3 = match cage {
            AnyCage::D3(c) => Some(c.inside_test()),
            AnyCage::D2(_) => None,
        };
        for (i, p) in points.chunks_exact(d).enumerate() {
            let inside = match &mut inside3 {
                Some(t) => t.contains(DVec3::new(p[0], p[1], p[2])),
                None => cage.contains(p),
            };
            if !inside {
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

/// Stores the coordinates of point `i` (vertex numbers `v`, face numbers `f`, in logical
/// order) into its row of `data` at the positions `order` gives.
#[inline]
fn write_row(data: &mut Data, order: &[u32], n: usize, i: usize, v: &[f64], f: &[f64]) {
    match data {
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

/// Stores the coordinates of points `i` and `i + 1` (lanes 0 and 1 of `v`, `f`, in logical
/// order) into their rows, as [`write_row`] does for one.
#[inline]
fn write_rows2(data: &mut Data, order: &[u32], n: usize, i: usize, v: &[F2], f: &[F2]) {
    let (ov, of) = order.split_at(v.len());
    macro_rules! store {
        ($out:expr, $conv:expr) => {{
            let (ra, rb) = $out[i * n..(i + 2) * n].split_at_mut(n);
            for (&j, x) in ov.iter().zip(v).chain(of.iter().zip(f)) {
                let [a, b] = x.lanes();
                ra[j as usize] = $conv(a);
                rb[j as usize] = $conv(b);
            }
        }};
    }
    match data {
        Data::F32(out) => store!(out, |x: f64| x as f32),
        Data::F64(out) => store!(out, |x: f64| x),
    }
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
        let mut start = self.done;
        if let (AnyCage::D3(c), Some(prep)) = (&self.cage, self.prep3.as_mut()) {
            // 3D Somigliana: two points at a time in the two lanes of the arithmetic.
            while start + 2 <= end {
                let (i, j) = (start, start + 1);
                let x = [DVec3::new(self.points[3 * i], self.points[3 * i + 1], self.points[3 * i + 2]), DVec3::new(self.points[3 * j], self.points[3 * j + 1], self.points[3 * j + 2])];
                let (v, f) = somigliana3::somigliana3_points2_lanes(prep, &c.faces, x);
                write_rows2(&mut self.coords.data, &self.order, n, i, v, f);
                start += 2;
            }
        }
        for i in start..end {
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
            write_row(&mut self.coords.data, &self.order, n, i, v, f);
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
