//! Native timings for `npm run bench` (scripts/bench.mjs): reads a cage and points from raw
//! little-endian files written by the bench script and prints one JSON object per line.
//!
//! Usage: bench_native DIM CAGE.f64 [FACES.u32|-] POINTS.f64 REPEATS [POSE.f64]

use somigliana_core::cage2::Cage2;
use somigliana_core::cage3::Cage3;
use somigliana_core::deform::Params;
use somigliana_core::engine::build_coefficients;
use somigliana_core::{precompute, AnyCage, Method, Precision, PrecomputeOptions};
use std::time::Instant;

fn read_f64(path: &str) -> Vec<f64> {
    let b = std::fs::read(path).expect("read f64 file");
    b.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect()
}

fn read_u32(path: &str) -> Vec<u32> {
    let b = std::fs::read(path).expect("read u32 file");
    b.chunks_exact(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect()
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let dim: usize = a[1].parse().unwrap();
    let cage_pos = read_f64(&a[2]);
    let points = read_f64(&a[4]);
    let repeats: usize = a[5].parse().unwrap();
    let cage = if dim == 2 {
        AnyCage::D2(Cage2::new(&cage_pos).unwrap())
    } else {
        AnyCage::D3(Cage3::new(&cage_pos, &read_u32(&a[3])).unwrap())
    };
    let n = points.len() / dim;
    for method in [Method::Somigliana, Method::Green, Method::Mvc] {
        let mut best = f64::INFINITY;
        for _ in 0..repeats {
            let t = Instant::now();
            let opts = PrecomputeOptions { precision: Precision::F32, memory_limit: u64::MAX };
            let c = precompute(&cage, method, &points, 0..n, opts, None).unwrap();
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
            std::hint::black_box(c.bytes());
            if method == Method::Somigliana && a.len() > 6 {
                let pose = read_f64(&a[6]);
                let mut out = vec![0f32; n * dim];
                let (mut dm, mut sm) = (f64::INFINITY, f64::INFINITY);
                for _ in 0..10 {
                    let t = Instant::now();
                    let f = build_coefficients(&cage, method, Precision::F32, &pose, &Params::default()).unwrap();
                    c.apply_f32(&f, &mut out);
                    dm = dm.min(t.elapsed().as_secs_f64() * 1e3);
                    let t = Instant::now();
                    std::hint::black_box(c.stream_checksum());
                    sm = sm.min(t.elapsed().as_secs_f64() * 1e3);
                }
                println!("{{\"method\":\"deform\",\"precomputeMs\":{dm}}}");
                println!("{{\"method\":\"stream\",\"precomputeMs\":{sm}}}");
            }
        }
        println!("{{\"method\":\"{}\",\"precomputeMs\":{best}}}", method.name());
    }
}
