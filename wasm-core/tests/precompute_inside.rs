//! The precompute's strict-inside check (`check_points`, two points at a time in SIMD lanes)
//! refuses exactly the points that `Cage3::contains` refuses, whatever their pairing: random
//! points in and around non-convex cages, points at 1e-3 … 1e-14 of a face on either side,
//! points on faces, at vertices, and non-finite ones are caught earlier.

use glam::DVec3;
use somigliana_core::cage3::Cage3;
use somigliana_core::precompute::check_points;
use somigliana_core::{AnyCage, Error, Method};

mod common;
use common::shapes3;
use common::Rng;

fn probes(cage: &Cage3, rng: &mut Rng) -> Vec<DVec3> {
    let (lo, hi) = common::bounds3(&cage.verts);
    let pad = (hi - lo) * 0.1;
    let mut pts: Vec<DVec3> = (0..1500).map(|_| rng.vec_in(lo - pad, hi + pad)).collect();
    let normals = cage.normals_of(&cage.verts);
    for delta in [1e-3, 1e-9, 1e-13, 1e-14] {
        for _ in 0..40 {
            let k = (rng.next_u64() % cage.face_count() as u64) as usize;
            let [a, b, c] = cage.faces[k].map(|i| cage.verts[i]);
            let (s, t) = (rng.f64().sqrt(), rng.f64());
            let y = a * (1.0 - s) + b * (s * (1.0 - t)) + c * (s * t);
            let size = (b - a).length().max((c - b).length());
            pts.extend([y - normals[k] * (delta * size), y + normals[k] * (delta * size), y]);
        }
    }
    pts.extend(cage.verts.iter().copied());
    pts
}

#[test]
fn check_points_refuses_what_cage3_contains_refuses_in_any_pairing() {
    let mut rng = Rng(0x1d5e);
    for cage in [shapes3::l_block(1), shapes3::icosphere(1), shapes3::bar_cage()] {
        let pts = probes(&cage, &mut rng);
        let any = AnyCage::D3(cage.clone());
        let (mut inside, mut outside) = (0, 0);
        // Shifted by one point, every point meets another partner in the two lanes.
        for shift in [0, 1] {
            let p = &pts[shift..];
            let expected: Vec<usize> = (0..p.len()).filter(|&i| !cage.contains(p[i])).collect();
            let flat: Vec<f64> = p.iter().flat_map(|x| [x.x, x.y, x.z]).collect();
            match check_points(&any, Method::Somigliana, &flat, 7) {
                Ok(()) => assert!(expected.is_empty(), "{} points accepted, {} outside by Cage3::contains", p.len(), expected.len()),
                Err(Error::PointsOutside { count, total, first }) => {
                    assert_eq!((count, total), (expected.len(), p.len()), "outside count (shift {shift})");
                    let want: Vec<usize> = expected.iter().take(10).map(|i| i + 7).collect();
                    assert_eq!(first, want, "first outside points (shift {shift})");
                }
                Err(e) => panic!("unexpected error {e}"),
            }
            inside += p.len() - expected.len();
            outside += expected.len();
        }
        assert!(inside > 500 && outside > 500, "probes: {inside} inside, {outside} outside");
    }
    // The sole point of an odd-length array takes both lanes.
    let cage = shapes3::icosphere(1);
    let any = AnyCage::D3(cage.clone());
    assert!(check_points(&any, Method::Somigliana, &[0.0, 0.0, 0.0], 0).is_ok() == cage.contains(DVec3::ZERO));
}
