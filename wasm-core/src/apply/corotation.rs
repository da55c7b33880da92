//! The point-rotation kernel ([`Kernel::PointRotation`](crate::deform::step7::Kernel);
//! docs/math.md#point-rotations): per point, the dot products of the row with the `d` face
//! columns (face numbers only) and with the Cayley and `Z_ab` columns (vertex numbers only),
//! then `S = cay⁻¹(c)` and `x̃ = R S (Σ_{a,b} S_ab Z_ab + F) + c`.

use super::dense::StoreScalar;
use super::OutScalar;
use crate::deform::corotation::{rotation_columns, rotation_of_scalar, rotation_of_vector};
use crate::deform::step7::{Dense, PoseCoefficients};
use glam::DVec3;

/// Deformed points of `data` (rows of `n` numbers) with the point-rotation columns `coef_cm`.
pub fn apply_rows<S: StoreScalar, O: OutScalar>(data: &[S], coef_cm: &[S], n: usize, dense: &Dense, pc: &PoseCoefficients, out: &mut [O]) {
    let d = pc.dim;
    let m = dense.m_len;
    let count = out.len() / d;
    let mut acc = [0.0f64; 33];
    for i in 0..count {
        let row = &data[i * n..(i + 1) * n];
        for (w, a) in acc.iter_mut().enumerate().take(dense.width) {
            let col = &coef_cm[w * n..(w + 1) * n];
            *a = if w < d { S::dot(&row[m..], &col[m..]) } else { S::dot(&row[..m], &col[..m]) };
        }
        finish_point(&acc[..dense.width], pc, &mut out[i * d..(i + 1) * d]);
    }
}

/// One point from its outputs: the face sum `F` (`d`), the Cayley coordinates, the `Z_ab`.
pub(crate) fn finish_point<O: OutScalar>(acc: &[f64], pc: &PoseCoefficients, out: &mut [O]) {
    let d = pc.dim;
    let z0 = d + rotation_columns(d);
    // s[b * d + a] = S_ab (column-major).
    let s: [f64; 9] = if d == 2 {
        let r = rotation_of_scalar(acc[2]);
        [r[0], r[1], r[2], r[3], 0.0, 0.0, 0.0, 0.0, 0.0]
    } else {
        rotation_of_vector(DVec3::new(acc[3], acc[4], acc[5])).to_cols_array()
    };
    // v = Σ_ab S_ab Z_ab, then y = S (v + F).
    let mut v = [0.0f64; 3];
    for a in 0..d {
        for b in 0..d {
            let sab = s[b * d + a];
            for (comp, vc) in v.iter_mut().enumerate().take(d) {
                *vc += sab * acc[z0 + d * (d * a + b) + comp];
            }
        }
    }
    let mut y = [0.0f64; 3];
    for (r, yr) in y.iter_mut().enumerate().take(d) {
        *yr = (0..d).map(|c| s[c * d + r] * (v[c] + acc[c])).sum::<f64>();
    }
    for r in 0..d {
        let x: f64 = (0..d).map(|c| pc.post[c * d + r] * y[c]).sum();
        out[r] = O::from_f64(x + pc.center[r]);
    }
}
