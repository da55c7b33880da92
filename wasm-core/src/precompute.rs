//! The precompute: per-point coordinates of a range of points, computed in f64 and stored
//! in the layout of [`crate::layout`], in steps that can report progress or be cancelled.

use crate::cage::AnyCage;
use crate::cage3::{point_triangle_distance, Cage3};
use crate::coords::lane2::{atan2, F2};
use crate::coords::{green2, green3, mvc2, mvc3, somigliana2, somigliana3};
use crate::error::Error;
use crate::layout::{row_order, Layout, Precision};
use crate::method::Method;
use crate::store::{Coordinates, Data};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;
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
        let inside: Vec<bool> = match cage {
            AnyCage::D3(c) => Inside3::new(c).all(points),
            AnyCage::D2(_) => points.chunks_exact(d).map(|p| cage.contains(p)).collect(),
        };
        for (i, &inside) in inside.iter().enumerate() {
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

/// [`Cage3::contains`] for the points of a precompute. The winding number of a closed,
/// oriented cage (which `Cage3::new` guarantees) is the signed number of faces that a ray from
/// the point crosses: along +x, most faces are passed over by comparing bounds, and a crossing
/// is decided by three signed areas in the (y, z) plane and the plane's x at the point. Where the
/// ray passes within a margin of an edge or the point of a crossed face (rounding could decide
/// there), the winding number is summed from the solid angles instead, as `Cage3::contains`
/// does, two points at a time in the lanes of [`F2`]; the distance to the surface is then
/// checked as there.
struct Inside3<'a> {
    cage: &'a Cage3,
    /// Per face `(b − a) × (c − a)`.
    normals: Vec<DVec3>,
    /// Per face: corner `a`, the normal `(b − a) × (c − a)` and `1e-12 × diameter × |normal|`.
    planes: Vec<[f64; 7]>,
    /// Per face: `[y_min, y_max, z_min, z_max, x_max]` of its corners.
    bounds: Vec<[f64; 5]>,
    /// Signed areas at most this are too close to call (`1e-10 × diameter²`).
    area_margin: f64,
    /// Per vertex: `v − x` and its length, for two points.
    r: Vec<([F2; 3], F2)>,
}

impl<'a> Inside3<'a> {
    fn new(cage: &'a Cage3) -> Inside3<'a> {
        let normals: Vec<DVec3> = cage.faces.iter().map(|&[a, b, c]| (cage.verts[b] - cage.verts[a]).cross(cage.verts[c] - cage.verts[a])).collect();
        let bounds = cage
            .faces
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|i| cage.verts[i]);
                [a.y.min(b.y).min(c.y), a.y.max(b.y).max(c.y), a.z.min(b.z).min(c.z), a.z.max(b.z).max(c.z), a.x.max(b.x).max(c.x)]
            })
            .collect();
        let zero = ([F2::splat(0.0); 3], F2::splat(0.0));
        let eps = 1e-12 * cage.diameter;
        let planes = cage
            .faces
            .iter()
            .zip(&normals)
            .map(|(f, n)| {
                let a = cage.verts[f[0]];
                [a.x, a.y, a.z, n.x, n.y, n.z, eps * n.length()]
            })
            .collect();
        Inside3 { cage, normals, planes, bounds, area_margin: 1e-10 * cage.diameter * cage.diameter, r: vec![zero; cage.verts.len()] }
    }

    /// The winding number (0 or 1) of `x` as the signed count of the faces that the ray
    /// `x + t e_x, t > 0` crosses, or `None` when a crossing is too close to call. Not inlined,
    /// as [`Inside3::winding2`].
    #[inline(never)]
    fn ray_winding(&self, x: DVec3) -> Option<i32> {
        let c = self.cage;
        let x_margin = 1e-9 * c.diameter;
        let area = |p: DVec3, q: DVec3| (q.y - p.y) * (x.z - p.z) - (q.z - p.z) * (x.y - p.y);
        let mut count = 0;
        for ((&[a, b, cc], bd), &n) in c.faces.iter().zip(&self.bounds).zip(&self.normals) {
            if x.y < bd[0] || x.y > bd[1] || x.z < bd[2] || x.z > bd[3] || x.x > bd[4] {
                continue;
            }
            let (pa, pb, pc) = (c.verts[a], c.verts[b], c.verts[cc]);
            let d = [area(pa, pb), area(pb, pc), area(pc, pa)];
            if d.iter().any(|v| v.abs() <= self.area_margin) {
                return None;
            }
            if !(d.iter().all(|&v| v > 0.0) || d.iter().all(|&v| v < 0.0)) {
                continue;
            }
            // n.x = d₀ + d₁ + d₂ ≠ 0 here: the plane's x above (y, z) of the point.
            let hit = pa.x - (n.y * (x.y - pa.y) + n.z * (x.z - pa.z)) / n.x;
            if (hit - x.x).abs() <= x_margin {
                return None;
            }
            if hit > x.x {
                count += if n.x > 0.0 { 1 } else { -1 };
            }
        }
        Some(count)
    }

    /// Winding numbers of two points (the same point twice for an odd one out). Not inlined:
    /// V8 runs a wasm function in its baseline tier until it returns, so a call per pair lets
    /// the optimized code take over within the one long call of `check_points`.
    #[inline(never)]
    fn winding2(&mut self, x: [DVec3; 2]) -> [f64; 2] {
        let c = self.cage;
        let xs = [F2::new(x[0].x, x[1].x), F2::new(x[0].y, x[1].y), F2::new(x[0].z, x[1].z)];
        for (r, v) in self.r.iter_mut().zip(&c.verts) {
            let d = [F2::splat(v.x) - xs[0], F2::splat(v.y) - xs[1], F2::splat(v.z) - xs[2]];
            *r = (d, (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt());
        }
        let dot = |a: &[F2; 3], b: &[F2; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let mut w = F2::splat(0.0);
        for &[a, b, cc] in &c.faces {
            let ((r0, l0), (r1, l1), (r2, l2)) = (self.r[a], self.r[b], self.r[cc]);
            let cross = [r1[1] * r2[2] - r1[2] * r2[1], r1[2] * r2[0] - r1[0] * r2[2], r1[0] * r2[1] - r1[1] * r2[0]];
            let det = dot(&r0, &cross);
            let den = l0 * l1 * l2 + dot(&r0, &r1) * l2 + dot(&r1, &r2) * l0 + dot(&r2, &r0) * l1;
            w += atan2(det, den) * 2.0;
        }
        w.lanes().map(|w| w / (4.0 * PI))
    }

    /// Is `x` farther than `1e-12 × diameter` from every face? (The expressions of
    /// `Cage3::contains`, from one array per face.) Not inlined, as [`Inside3::winding2`].
    #[inline(never)]
    fn off_surface(&self, x: DVec3) -> bool {
        let c = self.cage;
        let eps = 1e-12 * c.diameter;
        c.faces.iter().zip(&self.planes).all(|(f, &[ax, ay, az, nx, ny, nz, limit])| {
            let n = DVec3::new(nx, ny, nz);
            let pa = DVec3::new(ax, ay, az);
            n.dot(x - pa).abs() > limit || point_triangle_distance(x, pa, c.verts[f[1]], c.verts[f[2]]) > eps
        })
    }

    /// [`Cage3::contains`] of every point of a flat xyz array.
    fn all(&mut self, points: &[f64]) -> Vec<bool> {
        let xs: Vec<DVec3> = points.chunks_exact(3).map(|p| DVec3::new(p[0], p[1], p[2])).collect();
        let mut out: Vec<bool> = Vec::with_capacity(xs.len());
        // Points the rays leave undecided, for the solid angles.
        let mut undecided = Vec::new();
        for (i, &x) in xs.iter().enumerate() {
            match x.is_finite().then(|| self.ray_winding(x)) {
                None => out.push(false),
                Some(Some(w)) => out.push(w > 0 && self.off_surface(x)),
                Some(None) => {
                    out.push(false);
                    undecided.push(i);
                }
            }
        }
        for pair in undecided.chunks(2) {
            let (i, j) = (pair[0], *pair.last().expect("a chunk is not empty"));
            let w = self.winding2([xs[i], xs[j]]);
            for (k, &at) in pair.iter().enumerate() {
                out[at] = w[k] > 0.5 && self.off_surface(xs[at]);
            }
        }
        out
    }
}

/// The number types of the stored rows, whose all-zero bit pattern is 0.
trait ZeroBits: Copy {}
impl ZeroBits for f32 {}
impl ZeroBits for f64 {}

/// `len` zeros, or `None` when the memory cannot be had (instead of aborting). In wasm, only the
/// part of the block that lies below the memory's size before the call is written with zeros:
/// the rest comes from `memory.grow`, whose pages are zero by definition, so the rows are the
/// first to touch them (the allocator's `alloc_zeroed` writes the whole block there).
fn try_zeroed<T: ZeroBits>(len: usize) -> Option<Vec<T>> {
    let layout = std::alloc::Layout::array::<T>(len).ok()?;
    if layout.size() == 0 {
        return Some(Vec::new());
    }
    // SAFETY: the layout has a non-zero size; zero bits are a valid T (ZeroBits); the pointer,
    // when not null, comes from the global allocator with the layout of `len` T, which is what
    // `Vec::from_raw_parts` requires for a length and capacity of `len`. In wasm every byte of
    // the block is zero before the Vec exists: those below `grown_from` are written here, those
    // above it were added by the `memory.grow` of this allocation (zero-filled, and nothing
    // else runs between the allocation and this write: the module is single-threaded).
    unsafe {
        #[cfg(target_arch = "wasm32")]
        let p = {
            let grown_from = core::arch::wasm32::memory_size(0) * 65536;
            let p = std::alloc::alloc(layout);
            if !p.is_null() {
                let start = p as usize;
                let stale = grown_from.saturating_sub(start).min(layout.size());
                std::ptr::write_bytes(p, 0, stale);
            }
            p.cast::<T>()
        };
        #[cfg(not(target_arch = "wasm32"))]
        let p = std::alloc::alloc_zeroed(layout).cast::<T>();
        (!p.is_null()).then(|| Vec::from_raw_parts(p, len, len))
    }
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
        let data = match options.precision {
            Precision::F32 => try_zeroed(len).map(Data::F32),
            Precision::F64 => try_zeroed(len).map(Data::F64),
        };
        let Some(data) = data else {
            return Err(Error::MemoryLimit { estimate, limit: options.memory_limit.min(estimate.saturating_sub(1)) });
        };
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
