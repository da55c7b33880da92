//! Shared helpers of the native tests: a seeded RNG, flat arrays and 2D test polygons
//! (3D cages in [`shapes3`]).
#![allow(dead_code)]

pub mod quad;
pub mod shapes3;

use glam::DVec2;
use somigliana_core::cage2::Cage2;

/// SplitMix64: small, seeded, reproducible.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [0, 1) (alias of `f`).
    pub fn f64(&mut self) -> f64 {
        self.f()
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.f()
    }
    /// Uniform in the box [lo, hi).
    pub fn vec_in(&mut self, lo: glam::DVec3, hi: glam::DVec3) -> glam::DVec3 {
        glam::DVec3::new(self.range(lo.x, hi.x), self.range(lo.y, hi.y), self.range(lo.z, hi.z))
    }
    /// Uniform in `0..n`.
    pub fn index(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    /// Uniform barycentric coordinates of a triangle.
    pub fn bary(&mut self) -> [f64; 3] {
        let (mut u, mut v) = (self.f(), self.f());
        if u + v > 1.0 {
            u = 1.0 - u;
            v = 1.0 - v;
        }
        [1.0 - u - v, u, v]
    }
    /// A random unit vector.
    pub fn unit(&mut self) -> glam::DVec3 {
        loop {
            let v = self.vec_in(glam::DVec3::splat(-1.0), glam::DVec3::splat(1.0));
            let l = v.length();
            if l > 0.1 && l <= 1.0 {
                return v / l;
            }
        }
    }
}

pub fn flat2(v: &[DVec2]) -> Vec<f64> {
    v.iter().flat_map(|p| [p.x, p.y]).collect()
}

pub fn flat3(v: &[glam::DVec3]) -> Vec<f64> {
    v.iter().flat_map(|p| [p.x, p.y, p.z]).collect()
}

/// The corners (lo, hi) of the bounding box of `v`.
pub fn bounds2(v: &[DVec2]) -> (DVec2, DVec2) {
    v.iter().fold((v[0], v[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

/// The corners (lo, hi) of the bounding box of `v`.
pub fn bounds3(v: &[glam::DVec3]) -> (glam::DVec3, glam::DVec3) {
    v.iter().fold((v[0], v[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

/// Test polygons: (name, counter-clockwise vertices).
pub fn polygons() -> Vec<(&'static str, Vec<DVec2>)> {
    let square = vec![DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0), DVec2::new(2.0, 2.0), DVec2::new(0.0, 2.0)];
    let hexagon: Vec<DVec2> = (0..6)
        .map(|i| {
            let a = i as f64 * std::f64::consts::PI / 3.0 + 0.1;
            DVec2::new(1.5 * a.cos() + 0.3, a.sin() - 0.2)
        })
        .collect();
    let l_shape = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(3.0, 0.0),
        DVec2::new(3.0, 1.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(1.0, 3.0),
        DVec2::new(0.0, 3.0),
    ];
    let star: Vec<DVec2> = (0..10)
        .map(|i| {
            let a = i as f64 * std::f64::consts::PI / 5.0;
            let r = if i % 2 == 0 { 2.0 } else { 0.8 };
            DVec2::new(r * a.cos(), r * a.sin())
        })
        .collect();
    vec![("square", square), ("hexagon", hexagon), ("l-shape", l_shape), ("star", star)]
}

/// Interior test points of a cage: random points from the bounding box that are inside,
/// plus points at distance `δ × edge length` inside from random spots of every edge,
/// for δ in `deltas`. Returns (point, distance to the boundary relative to the nearest edge length).
pub fn interior_points(cage: &Cage2, rng: &mut Rng, random: usize, deltas: &[f64]) -> Vec<(DVec2, f64)> {
    let mut lo = cage.verts[0];
    let mut hi = cage.verts[0];
    for p in &cage.verts {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let mut out = Vec::new();
    while out.len() < random {
        let p = DVec2::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y));
        if cage.contains(p) {
            out.push((p, f64::NAN));
        }
    }
    let n = cage.len();
    for k in 0..n {
        let (a, b) = cage.edge(k);
        let (va, vb) = (cage.verts[a], cage.verts[b]);
        let e = vb - va;
        let len = e.length();
        let inward = -DVec2::new(e.y, -e.x) / len;
        for &d in deltas {
            for &t in &[rng.range(0.05, 0.95), 0.5, rng.range(0.0, 0.02)] {
                let p = va + e * t + inward * (d * len);
                if cage.contains(p) {
                    out.push((p, d));
                }
            }
        }
    }
    out
}
