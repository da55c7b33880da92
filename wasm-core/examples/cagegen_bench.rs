//! Native measurement of the automatic cages (`cagegen`): for each mesh, the time, the face
//! count, the one-sided distance from the cage surface to the mesh surface (mean and max,
//! relative to the mesh's bounding-box diagonal) and the cage volume over the mesh volume.
//!
//! Usage: `cargo run --release --example cagegen_bench [MESH.obj FACES [OFFSET [OUT.obj]]]`.
//! Without arguments it measures the project's models (public/models) and, when present,
//! the horse of ../shared/data (skipped when absent), at the face counts of their
//! hand-made cages. Prints one JSON object per line.

use glam::DVec3;
use somigliana_core::cage3::point_triangle_distance;
use somigliana_core::cagegen::{generate_cage, CageOptions};
use std::time::Instant;

fn read_obj(path: &str) -> Option<(Vec<f64>, Vec<u32>)> {
    let text = std::fs::read_to_string(path).ok()?;
    let (mut v, mut f) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => v.extend(it.take(3).map(|x| x.parse::<f64>().unwrap())),
            Some("f") => {
                let idx: Vec<u32> = it.map(|t| t.split('/').next().unwrap().parse::<u32>().unwrap() - 1).collect();
                for k in 1..idx.len() - 1 {
                    f.extend([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    Some((v, f))
}

fn pts(v: &[f64]) -> Vec<DVec3> {
    v.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect()
}

fn volume(v: &[DVec3], f: &[u32]) -> f64 {
    f.chunks_exact(3).map(|t| v[t[0] as usize].dot(v[t[1] as usize].cross(v[t[2] as usize]))).sum::<f64>() / 6.0
}

/// Distance from points to a triangle mesh, by a uniform bucket grid searched ring by ring.
struct Nearest {
    v: Vec<DVec3>,
    f: Vec<[usize; 3]>,
    lo: DVec3,
    size: f64,
    n: [i64; 3],
    cells: Vec<Vec<u32>>,
}

impl Nearest {
    fn new(v: Vec<DVec3>, faces: &[u32]) -> Nearest {
        let f: Vec<[usize; 3]> = faces.chunks_exact(3).map(|t| [t[0] as usize, t[1] as usize, t[2] as usize]).collect();
        let (mut lo, mut hi) = (v[0], v[0]);
        for p in &v {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let size = (hi - lo).max_element() / 64.0;
        let n = [0, 1, 2].map(|k| (((hi - lo)[k] / size).floor() as i64 + 1).max(1));
        let mut cells = vec![Vec::new(); (n[0] * n[1] * n[2]) as usize];
        let mut me = Nearest { v, f, lo, size, n, cells: Vec::new() };
        for (k, t) in me.f.iter().enumerate() {
            let (a, b, c) = (me.v[t[0]], me.v[t[1]], me.v[t[2]]);
            let (l, h) = (me.cell(a.min(b).min(c)), me.cell(a.max(b).max(c)));
            for z in l[2]..=h[2] {
                for y in l[1]..=h[1] {
                    for x in l[0]..=h[0] {
                        cells[(x + n[0] * (y + n[1] * z)) as usize].push(k as u32);
                    }
                }
            }
        }
        me.cells = cells;
        me
    }
    fn cell(&self, p: DVec3) -> [i64; 3] {
        [0, 1, 2].map(|k| (((p[k] - self.lo[k]) / self.size).floor() as i64).clamp(0, self.n[k] - 1))
    }
    fn distance(&self, p: DVec3) -> f64 {
        let c = self.cell(p);
        let mut best = f64::INFINITY;
        // Distance from p to the grid box, so that points outside it search far enough.
        let hi = self.lo + DVec3::new(self.n[0] as f64, self.n[1] as f64, self.n[2] as f64) * self.size;
        let outside = (self.lo - p).max(p - hi).max(DVec3::ZERO).length();
        for r in 0i64.. {
            if best <= outside + (r - 1).max(0) as f64 * self.size || r > self.n.iter().copied().max().unwrap() + 1 {
                break;
            }
            for z in c[2] - r..=c[2] + r {
                for y in c[1] - r..=c[1] + r {
                    for x in c[0] - r..=c[0] + r {
                        if (x - c[0]).abs().max((y - c[1]).abs()).max((z - c[2]).abs()) != r {
                            continue;
                        }
                        if x < 0 || y < 0 || z < 0 || x >= self.n[0] || y >= self.n[1] || z >= self.n[2] {
                            continue;
                        }
                        for &k in &self.cells[(x + self.n[0] * (y + self.n[1] * z)) as usize] {
                            let t = self.f[k as usize];
                            best = best.min(point_triangle_distance(p, self.v[t[0]], self.v[t[1]], self.v[t[2]]));
                        }
                    }
                }
            }
        }
        best
    }
}

fn measure(name: &str, mesh: &str, faces: usize, offset: f64, out: Option<&str>) {
    let Some((mv, mf)) = read_obj(mesh) else {
        println!("{{\"mesh\":\"{name}\",\"skipped\":\"{mesh} not found\"}}");
        return;
    };
    let t = Instant::now();
    let cage = generate_cage(&mv, &mf, CageOptions { faces, offset }, None);
    let ms = t.elapsed().as_secs_f64() * 1e3;
    let cage = match cage {
        Ok(c) => c,
        Err(e) => {
            println!("{{\"mesh\":\"{name}\",\"error\":\"[{}] {e}\"}}", e.code());
            return;
        }
    };
    if let Some(path) = out {
        let mut s = String::new();
        for p in cage.positions.chunks_exact(3) {
            s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
        }
        for t in cage.faces.chunks_exact(3) {
            s += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        std::fs::write(path, s).unwrap();
    }
    let mverts = pts(&mv);
    let (mut lo, mut hi) = (mverts[0], mverts[0]);
    for p in &mverts {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let diag = (hi - lo).length();
    let cv = pts(&cage.positions);
    let near = Nearest::new(mverts.clone(), &mf);
    // 30 samples per cage face (deterministic), as the independent checker does.
    let mut seed: u64 = 0x9e3779b97f4a7c15;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut sum, mut max, mut count) = (0.0f64, 0.0f64, 0usize);
    for t in cage.faces.chunks_exact(3) {
        let (a, b, c) = (cv[t[0] as usize], cv[t[1] as usize], cv[t[2] as usize]);
        for _ in 0..30 {
            let r1 = rnd().sqrt();
            let r2 = rnd();
            let p = a * (1.0 - r1) + b * (r1 * (1.0 - r2)) + c * (r1 * r2);
            let d = near.distance(p);
            sum += d;
            max = max.max(d);
            count += 1;
        }
    }
    let ratio = volume(&cv, &cage.faces) / volume(&mverts, &mf).abs();
    let s = cage.stats;
    println!(
        "{{\"mesh\":\"{name}\",\"vertices\":{},\"target\":{faces},\"offset\":{offset},\"faces\":{},\"ms\":{ms:.1},\"mean\":{:.4},\"max\":{:.4},\"volume_ratio\":{ratio:.3},\"resolution\":{},\"dilation\":{},\"gap\":{},\"surface_faces\":{},\"attempts\":{}}}",
        mv.len() / 3,
        cage.faces.len() / 3,
        sum / count as f64 / diag,
        max / diag,
        s.resolution,
        s.dilation,
        s.gap,
        s.surface_faces,
        s.attempts
    );
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    if a.len() >= 3 {
        let offset = a.get(3).map(|s| s.parse().unwrap()).unwrap_or(0.0);
        measure(&a[1], &a[1], a[2].parse().unwrap(), offset, a.get(4).map(|s| s.as_str()));
        return;
    }
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    for (name, faces) in [("horse", 98), ("bar", 144), ("blob", 180), ("star", 300), ("torus", 144)] {
        let path = if name == "horse" {
            format!("{root}/../shared/data/horse/horse.obj")
        } else {
            format!("{root}/public/models/{name}.obj")
        };
        measure(name, &path, faces, 0.0, None);
    }
}
