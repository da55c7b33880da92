//! Step 7: the coefficients of one pose of the deformed cage, everything it determines
//! before touching a point (docs/math.md#step-7-per-point).
//!
//! Every method's deformed point is linear in the stored row: each point's output is its row
//! times a `row_len × width` coefficient matrix. For Somigliana with β > 0 the output also
//! carries the `d×d` matrix `M(x) = Σ_i R_i T_i(x) R_iᵀ`, and the point is `M⁻¹ · rhs`. With
//! β = 0 every rotation is the global R: the coefficients are built in R's rotation frame
//! and the result is rotated back (`post`). The deformed cage's centroid is subtracted from
//! the cage vertices and added back after, which makes translations exact whatever the
//! storage precision (`Σ T_i = I`).
//!
//! Which kernel applies the coefficients is fixed here, when they are built, by the storage
//! precision and the method ([`Kernel`]); each kernel has its one representation.

use super::somigliana2::Pose2;
use super::somigliana3::{face_gradient, Pose3};
use crate::cage2::Cage2;
use crate::cage3::Cage3;
use crate::coords::{somigliana2, somigliana3};
use crate::kernels::kelvin::traction_factors;
use crate::layout::{row_order, slot, Precision};
use glam::{DMat2, DMat3, DVec2, DVec3};
use std::f64::consts::PI;

/// The coefficients of one pose, and the kernel that applies them.
#[derive(Debug, Clone)]
pub struct PoseCoefficients {
    pub dim: usize,
    /// Stored numbers per point of the coordinates these apply to.
    pub row_len: usize,
    /// Storage precision of the coordinates these apply to.
    pub precision: Precision,
    /// The per-point solve `x = M⁻¹ rhs` (Somigliana with β > 0).
    pub solve: bool,
    /// Added to every output point (the deformed cage's centroid).
    pub center: [f64; 3],
    /// Without the per-point solve the output is `post · y + center` (column-major d×d): the
    /// Somigliana coefficients are built in the rotation frame of the global rotation R, as
    /// in the β = 0 form of step 7, `x̃ = R [Σ T_i Rᵀ ṽ_i + Σ m′_k K_k n⁰_k]`.
    pub post: [f64; 9],
    pub kernel: Kernel,
}

/// The kernel that applies the coefficients, holding them in its representation.
#[derive(Debug, Clone)]
pub enum Kernel {
    /// One dot product of the row with each column ([`crate::apply::dense`]): every method
    /// and dimension, and 3D Somigliana with f64 storage.
    Dense(Dense),
    /// 3D Somigliana, β = 0, f32 storage: per vertex `p₁ = c₁ u_i`, `p₂ = c₂ u_i` (6 numbers,
    /// `u_i` the centred deformed vertex in R's rotation frame) and per face `A_k`, `s_k`
    /// (4 numbers), grouped by four like the rows ([`crate::apply::somigliana3`]).
    Somigliana3Global(Vec<f32>),
    /// 3D Somigliana, β > 0, f32 storage: per vertex 72 numbers (rhs from each of the 9 stored
    /// numbers, 27; the symmetric part of `M` from the 6 `Q` numbers, 36; the axial vector
    /// `c₁ R_i w_i` of its antisymmetric part from the 3 `w` numbers, 9) and per face 12 (rhs
    /// from each of the 4), grouped by four like the rows ([`crate::apply::somigliana3`]).
    Somigliana3Local(Vec<f32>),
    /// Somigliana with point rotations, β > 0 (docs/math.md#point-rotations), either
    /// precision: `d` face columns, the Cayley columns and `d³` columns `Z_ab` over the vertex
    /// numbers ([`super::corotation`], applied by [`crate::apply::corotation`]).
    PointRotation(Dense),
}

/// The dense coefficient matrix: `width` columns of `row_len`, column-major, each column in
/// the stored (grouped) order of [`row_order`], in the storage precision.
#[derive(Debug, Clone)]
pub struct Dense {
    /// Columns: `dim` (no per-point solve) or `dim + dim²` (rhs, then `M` column-major).
    pub width: usize,
    /// Leading numbers of a row that the `M` columns read (the vertex numbers: faces add
    /// nothing to `M`); `row_len` when there is no solve.
    pub m_len: usize,
    pub columns: Columns,
}

/// [`Dense`] columns in the storage precision.
#[derive(Debug, Clone)]
pub enum Columns {
    F32(Vec<f32>),
    F64(Vec<f64>),
}

/// The dense coefficients while they are built: row-major, in the logical order of the
/// stored numbers.
pub(crate) struct DenseRows {
    width: usize,
    m_len: usize,
    sections: [(usize, usize); 2],
    coef: Vec<f64>,
}

impl DenseRows {
    /// `sections`: (stride, count) of the vertex numbers and of the face numbers.
    fn new(dim: usize, solve: bool, sections: [(usize, usize); 2]) -> DenseRows {
        let width = if solve { dim + dim * dim } else { dim };
        let row_len = sections[0].0 * sections[0].1 + sections[1].0 * sections[1].1;
        let m_len = if solve { sections[0].0 * sections[0].1 } else { row_len };
        DenseRows { width, m_len, sections, coef: vec![0.0; row_len * width] }
    }

    /// `width` columns; the columns after the first `dim` read the first `m_len` numbers.
    pub(crate) fn with_width(width: usize, m_len: usize, sections: [(usize, usize); 2]) -> DenseRows {
        let row_len = sections[0].0 * sections[0].1 + sections[1].0 * sections[1].1;
        DenseRows { width, m_len, sections, coef: vec![0.0; row_len * width] }
    }

    pub(crate) fn row_len(&self) -> usize {
        self.coef.len() / self.width
    }

    pub(crate) fn set(&mut self, row: usize, vals: &[f64]) {
        let w = self.width;
        self.coef[row * w..row * w + vals.len()].copy_from_slice(vals);
    }

    /// Transposes the rows into the column-major, grouped order applied.
    pub(crate) fn finish(self, precision: Precision) -> Dense {
        let w = self.width;
        let n = self.coef.len() / w;
        let order = row_order(self.sections);
        let mut cm = vec![0.0; n * w];
        for (j, &pj) in order.iter().enumerate() {
            for c in 0..w {
                cm[c * n + pj as usize] = self.coef[j * w + c];
            }
        }
        let columns = match precision {
            Precision::F32 => Columns::F32(cm.iter().map(|x| *x as f32).collect()),
            Precision::F64 => Columns::F64(cm),
        };
        Dense { width: w, m_len: self.m_len, columns }
    }
}

fn identity(dim: usize) -> [f64; 9] {
    let mut post = [0.0; 9];
    for k in 0..dim {
        post[k * dim + k] = 1.0;
    }
    post
}

impl PoseCoefficients {
    fn dense(dim: usize, rows: DenseRows, precision: Precision, center: [f64; 3], solve: bool, post: [f64; 9]) -> PoseCoefficients {
        let row_len = rows.coef.len() / rows.width;
        PoseCoefficients { dim, row_len, precision, solve, center, post, kernel: Kernel::Dense(rows.finish(precision)) }
    }

    /// Mean value coordinates: `x̃ = Σ φ_i ṽ_i`. `def` is flat (`dim` per vertex).
    pub fn mvc(dim: usize, def: &[f64], precision: Precision) -> PoseCoefficients {
        let nv = def.len() / dim;
        let c = centroid(dim, def);
        let mut f = DenseRows::new(dim, false, [(1, nv), (0, 0)]);
        for i in 0..nv {
            let u: Vec<f64> = (0..dim).map(|k| def[i * dim + k] - c[k]).collect();
            f.set(i, &u);
        }
        Self::dense(dim, f, precision, c, false, identity(dim))
    }

    /// 2D Green coordinates: `x̃ = Σ φ_i ṽ_i + Σ ψ_k s_k ñ_k`, `s_k = L_k/L⁰_k`.
    pub fn green2(cage: &Cage2, def: &[DVec2], precision: Precision) -> PoseCoefficients {
        let nv = cage.len();
        let c = centroid2(def);
        let mut f = DenseRows::new(2, false, [(1, nv), (1, nv)]);
        for (i, v) in def.iter().enumerate() {
            let u = *v - c;
            f.set(i, &[u.x, u.y]);
        }
        let (l0, l1, n1) = (cage.lengths_of(&cage.verts), cage.lengths_of(def), cage.normals_of(def));
        for k in 0..nv {
            let g = n1[k] * (l1[k] / l0[k]);
            f.set(nv + k, &[g.x, g.y]);
        }
        Self::dense(2, f, precision, [c.x, c.y, 0.0], false, identity(2))
    }

    /// 3D Green coordinates: `x̃ = Σ φ_i ṽ_i + Σ ψ_k s_k ñ_k`, `s_k = ‖F_k‖/√2`.
    pub fn green3(cage: &Cage3, def: &[DVec3], precision: Precision) -> PoseCoefficients {
        let nv = cage.len();
        let c = centroid3(def);
        let mut f = DenseRows::new(3, false, [(1, nv), (1, cage.faces.len())]);
        for (i, v) in def.iter().enumerate() {
            f.set(i, &(*v - c).to_array());
        }
        let n1 = cage.normals_of(def);
        for (k, t) in cage.faces.iter().enumerate() {
            let rest = [cage.verts[t[0]], cage.verts[t[1]], cage.verts[t[2]]];
            let (frob2, _) = face_gradient(rest, [def[t[0]], def[t[1]], def[t[2]]]);
            f.set(nv + k, &(n1[k] * (frob2 / 2.0).sqrt()).to_array());
        }
        Self::dense(3, f, precision, c.to_array(), false, identity(3))
    }

    /// 2D Somigliana coefficients for a pose. `solve` adds `M(x)`; it is needed only when
    /// the vertex rotations differ (β > 0).
    pub fn somigliana2(cage: &Cage2, def: &[DVec2], pose: &Pose2, nu: f64, solve: bool, precision: Precision) -> PoseCoefficients {
        let nv = cage.len();
        let (c1, c2) = traction_factors(2, nu);
        let c = centroid2(def);
        let vs = somigliana2::VERTEX_STRIDE;
        let mut f = DenseRows::new(2, solve, [(vs, nv), (somigliana2::FACE_STRIDE, nv)]);
        // Without the solve every rotation is R: build in R's rotation frame
        // (y = Rᵀ(x̃ − c)), where the rotation columns are unit vectors and many coefficients
        // vanish; then x̃ = R y + c.
        let global = DMat2::from_angle(pose.similarity.angle);
        let mut post = identity(2);
        if !solve {
            post[..4].copy_from_slice(&global.to_cols_array());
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
        Self::dense(2, f, precision, [c.x, c.y, 0.0], solve, post)
    }

    /// 3D Somigliana coefficients for a pose. `solve` adds `M(x)`; it is needed only when
    /// the vertex rotations differ (β > 0). With f32 storage they are built for the
    /// structured kernels ([`Kernel::Somigliana3Global`], [`Kernel::Somigliana3Local`]),
    /// with f64 storage for the dense one.
    pub fn somigliana3(cage: &Cage3, def: &[DVec3], pose: &Pose3, nu: f64, solve: bool, precision: Precision) -> PoseCoefficients {
        let nv = cage.len();
        let nf = cage.faces.len();
        let (c1, c2) = traction_factors(3, nu);
        let c = centroid3(def);
        let vs = somigliana3::VERTEX_STRIDE;
        let fs = somigliana3::FACE_STRIDE;
        let row_len = vs * nv + fs * nf;
        enum Out {
            Dense(DenseRows),
            Global(Vec<f32>),
            Local(Vec<f32>),
        }
        let mut out = match (precision, solve) {
            (Precision::F64, _) => Out::Dense(DenseRows::new(3, solve, [(vs, nv), (fs, nf)])),
            (Precision::F32, false) => Out::Global(vec![0f32; 6 * nv + 4 * nf]),
            (Precision::F32, true) => Out::Local(vec![0f32; 72 * nv + 12 * nf]),
        };
        // Without the solve every rotation is R: build in R's rotation frame, then
        // x̃ = R y + c.
        let global = DMat3::from_quat(pose.similarity.rotation);
        let mut post = identity(3);
        if !solve {
            post = global.to_cols_array();
        }
        for i in 0..nv {
            let r = if solve { DMat3::from_quat(pose.vertex_rotation[i]) } else { DMat3::IDENTITY };
            let cols = [r.x_axis, r.y_axis, r.z_axis];
            let u = if solve { def[i] - c } else { global.transpose() * (def[i] - c) };
            if let Out::Global(split) = &mut out {
                let p = [u * c1, u * c2];
                for comp in 0..6 {
                    split[slot(i, comp, nv, 6)] = p[comp / 3][comp % 3] as f32;
                }
                continue;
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
            match &mut out {
                Out::Local(local) => {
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
                Out::Dense(f) => {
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
                Out::Global(_) => unreachable!("handled above"),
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
            let g = [a, r.x_axis * (kappa * m), r.y_axis * (kappa * m), r.z_axis * (kappa * m)];
            match &mut out {
                Out::Dense(f) => {
                    for (j, gj) in g.iter().enumerate() {
                        f.set(base + fs * k + j, &gj.to_array());
                    }
                }
                Out::Global(split) => {
                    let vals = [a.x, a.y, a.z, kappa * m];
                    for (comp, x) in vals.iter().enumerate() {
                        split[6 * nv + slot(k, comp, nf, 4)] = *x as f32;
                    }
                }
                Out::Local(local) => {
                    for comp in 0..12 {
                        local[72 * nv + slot(k, comp, nf, 12)] = g[comp / 3][comp % 3] as f32;
                    }
                }
            }
        }
        let center = c.to_array();
        let kernel = match out {
            Out::Dense(f) => return Self::dense(3, f, precision, center, solve, post),
            Out::Global(k) => Kernel::Somigliana3Global(k),
            Out::Local(k) => Kernel::Somigliana3Local(k),
        };
        PoseCoefficients { dim: 3, row_len, precision, solve, center, post, kernel }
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

pub(crate) fn centroid2(v: &[DVec2]) -> DVec2 {
    v.iter().copied().sum::<DVec2>() / v.len() as f64
}

pub(crate) fn centroid3(v: &[DVec3]) -> DVec3 {
    v.iter().copied().sum::<DVec3>() / v.len() as f64
}
