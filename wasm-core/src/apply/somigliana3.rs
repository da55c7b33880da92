//! The two 3D Somigliana kernels for f32 storage, which use the structure of the stored
//! numbers instead of a dense product (docs/math.md#step-7-per-point).
//!
//! - β = 0 ([`Kernel::Somigliana3Global`]): every rotation is the global R, and with `u_i`
//!   the centred deformed vertex in R's rotation frame a vertex adds
//!   `c₁ (q_i u_i + w_i × u_i) + c₂ Q_i u_i` and a face adds `a_k A_k + s_k g_k`: 6
//!   coefficients per vertex and 4 per face instead of the dense 27 and 12.
//! - β > 0 ([`Kernel::Somigliana3Local`]): the rhs and `M(x)` use the same grouping and the
//!   structure `M = Σ_i c₁(q_i I + skew(R_i w_i)) + c₂ R_i Q_i R_iᵀ`: 72 coefficients and
//!   multiply-adds per vertex (rhs 27, the symmetric part of `M` 36, its axial vector 9) and
//!   12 per face, instead of the dense 108 and 12.
//!
//! Both read the rows in the storage order of [`crate::layout`], four vertices (faces) to a
//! SIMD vector.

use super::lanes::{add, hsum, load, madd, mul, sub, zero, V};
use super::{finish_point, OutScalar};
use crate::deform::step7::PoseCoefficients;
#[cfg(doc)]
use crate::deform::step7::Kernel;

/// Deformed points of f32 rows with [`Kernel::Somigliana3Global`] coefficients `k`:
/// `x = post · y + center`, written out for 3D (no per-point solve).
pub fn apply_global<O: OutScalar>(data: &[f32], k: &[f32], nv: usize, nf: usize, pc: &PoseCoefficients, out: &mut [O]) {
    let n = 9 * nv + 4 * nf;
    let (p, c) = (&pc.post, pc.center);
    for (row, o) in data.chunks_exact(n).zip(out.chunks_exact_mut(3)) {
        let [y0, y1, y2] = global_row(row, k, nv, nf);
        o[0] = O::from_f64(p[0] * y0 + p[3] * y1 + p[6] * y2 + c[0]);
        o[1] = O::from_f64(p[1] * y0 + p[4] * y1 + p[7] * y2 + c[1]);
        o[2] = O::from_f64(p[2] * y0 + p[5] * y1 + p[8] * y2 + c[2]);
    }
}

/// Deformed points of f32 rows with [`Kernel::Somigliana3Local`] coefficients `k` (the
/// per-point solve `x = M⁻¹ rhs + center`).
pub fn apply_local<O: OutScalar>(data: &[f32], k: &[f32], nv: usize, nf: usize, pc: &PoseCoefficients, out: &mut [O]) {
    let n = 9 * nv + 4 * nf;
    for (row, o) in data.chunks_exact(n).zip(out.chunks_exact_mut(3)) {
        let acc = local_row(row, k, nv, nf);
        finish_point(&acc, pc, o);
    }
}

/// The β = 0 output of one stored row in the rotation frame of the global rotation
/// ([`Kernel::Somigliana3Global`]): `Σ_i [c₁ (q_i u_i + w_i × u_i) + c₂ Q_i u_i] +
/// Σ_k (a_k A_k + s_k g_k)`, with `p₁ = c₁ u_i`, `p₂ = c₂ u_i` from the coefficients. Four
/// vertices (faces) per step, one lane each, in the grouped order of
/// [`crate::layout::row_order`]; then the leftover vertices and faces one by one. About 20
/// operations and 6 coefficients per vertex instead of the dense 27.
#[inline(always)]
fn global_row(row: &[f32], k: &[f32], nv: usize, nf: usize) -> [f64; 3] {
    assert!(row.len() >= 9 * nv + 4 * nf && k.len() >= 6 * nv + 4 * nf);
    let (vb, fb) = (nv / 4, nf / 4);
    let (d, c) = (row.as_ptr(), k.as_ptr());
    let (mut ax, mut ay, mut az) = (zero(), zero(), zero());
    // Three passes over the vertex groups (trace and diagonal, off-diagonal, w), each with
    // few vectors live: V8 loads a whole group before computing, and with all 15 vectors of
    // a group live it spills most of them and the accumulators.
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
    acc: &mut [V; OUT],
) {
    for b in 0..groups {
        let (db, cb) = (d.add(dstride * b + 4 * first), c.add(cstride * b + 4 * cfirst));
        for j in 0..IN {
            let x = load(db.add(4 * j));
            for (o, a) in acc.iter_mut().enumerate() {
                *a = madd(*a, x, load(cb.add(4 * (j * OUT + o))));
            }
        }
    }
}

/// The β > 0 outputs of one stored row (rhs, then `M` column-major, as the dense columns
/// give them) from the grouped coefficients of [`Kernel::Somigliana3Local`].
#[inline(always)]
fn local_row(row: &[f32], k: &[f32], nv: usize, nf: usize) -> [f64; 12] {
    assert!(row.len() >= 9 * nv + 4 * nf && k.len() >= 72 * nv + 12 * nf);
    let (vb, fb) = (nv / 4, nf / 4);
    let z = zero();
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
    let (mut r, mut s, mut a) = (rhs.map(hsum), sym.map(hsum), w.map(hsum));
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
