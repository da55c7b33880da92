//! Shared 3D test cages (cube, icosphere, L-block, the project's bar model), OBJ reading and
//! a seeded RNG.
#![allow(dead_code)]

use glam::DVec3;
use somigliana_core::cage3::Cage3;

/// The shared seeded RNG, under the name the 3D tests use.
pub use super::Rng as SplitMix64;

/// Flat face indices, 3 per triangle.
pub fn indices(f: &[[usize; 3]]) -> Vec<u32> {
    f.iter().flat_map(|t| t.map(|i| i as u32)).collect()
}

pub fn build(v: &[DVec3], f: &[[usize; 3]]) -> Cage3 {
    Cage3::new(&super::flat3(v), &indices(f)).expect("test cage must be valid")
}

/// Splits every triangle into four (conforming midpoint subdivision).
pub fn subdivide(v: &mut Vec<DVec3>, f: &[[usize; 3]]) -> Vec<[usize; 3]> {
    let mut mid = std::collections::HashMap::new();
    let mut get = |a: usize, b: usize, v: &mut Vec<DVec3>| {
        *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
            v.push(0.5 * (v[a] + v[b]));
            v.len() - 1
        })
    };
    let mut out = Vec::new();
    for &[a, b, c] in f {
        let (ab, bc, ca) = (get(a, b, v), get(b, c, v), get(c, a, v));
        out.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    out
}

/// Axis-aligned box `[lo, hi]`, 12 faces counter-clockwise seen from outside.
pub fn cube(lo: DVec3, hi: DVec3) -> Cage3 {
    let v: Vec<DVec3> = (0..8)
        .map(|i| DVec3::new(if i & 1 == 0 { lo.x } else { hi.x }, if i & 2 == 0 { lo.y } else { hi.y }, if i & 4 == 0 { lo.z } else { hi.z }))
        .collect();
    let f = [
        [0, 2, 1], [1, 2, 3], // z = lo
        [4, 5, 6], [5, 7, 6], // z = hi
        [0, 1, 4], [1, 5, 4], // y = lo
        [2, 6, 3], [3, 6, 7], // y = hi
        [0, 4, 2], [2, 4, 6], // x = lo
        [1, 3, 5], [3, 7, 5], // x = hi
    ];
    build(&v, &f)
}

/// Unit icosphere after `n` subdivisions.
pub fn icosphere(n: usize) -> Cage3 {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<DVec3> = [
        (-1.0, t, 0.0), (1.0, t, 0.0), (-1.0, -t, 0.0), (1.0, -t, 0.0),
        (0.0, -1.0, t), (0.0, 1.0, t), (0.0, -1.0, -t), (0.0, 1.0, -t),
        (t, 0.0, -1.0), (t, 0.0, 1.0), (-t, 0.0, -1.0), (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[usize; 3]> = vec![
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
        [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
        [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ];
    for _ in 0..n {
        f = subdivide(&mut v, &f);
        for p in v.iter_mut() {
            *p = p.normalize();
        }
    }
    build(&v, &f)
}

/// Non-convex L-shaped prism: the L = [0,2]×[0,1] ∪ [0,1]×[0,2], extruded over z ∈ [0,1],
/// after `n` subdivisions (20 · 4ⁿ faces). Its reflex faces x = 1 and y = 1 have planes
/// that cut through the interior.
pub fn l_block(n: usize) -> Cage3 {
    let poly = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)];
    let mut v: Vec<DVec3> = Vec::new();
    for z in [0.0, 1.0] {
        for &(x, y) in &poly {
            v.push(DVec3::new(x, y, z));
        }
    }
    let mut f = Vec::new();
    for i in 0..6 {
        let j = (i + 1) % 6;
        f.push([i, j, j + 6]);
        f.push([i, j + 6, i + 6]);
    }
    for [a, b, c] in [[0, 1, 2], [0, 2, 3], [0, 3, 5], [3, 4, 5]] {
        f.push([a + 6, b + 6, c + 6]);
        f.push([a, c, b]);
    }
    for _ in 0..n {
        f = subdivide(&mut v, &f);
    }
    build(&v, &f)
}

pub fn l_block_inside(x: DVec3) -> bool {
    let z = x.z > 0.0 && x.z < 1.0;
    let a = x.x > 0.0 && x.x < 2.0 && x.y > 0.0 && x.y < 1.0;
    let b = x.x > 0.0 && x.x < 1.0 && x.y > 0.0 && x.y < 2.0;
    z && (a || b)
}

/// Longest edge of face k.
pub fn face_size(cage: &Cage3, k: usize) -> f64 {
    let [a, b, c] = cage.faces[k].map(|i| cage.verts[i]);
    (b - a).length().max((c - b).length()).max((a - c).length())
}

/// A point at distance `delta × face size` inside from a random point of a random face.
pub fn near_face_point(cage: &Cage3, rng: &mut SplitMix64, delta: f64) -> DVec3 {
    let normals = cage.normals_of(&cage.verts);
    loop {
        let k = (rng.next_u64() % cage.face_count() as u64) as usize;
        let [a, b, c] = cage.faces[k].map(|i| cage.verts[i]);
        let (s, t) = (rng.f64().sqrt(), rng.f64());
        let y = a * (1.0 - s) + b * (s * (1.0 - t)) + c * (s * t);
        let x = y - normals[k] * (delta * face_size(cage, k));
        if cage.contains(x) {
            return x;
        }
    }
}

/// Positions and faces of several cages as one cage input (indices offset per part).
pub fn merged(parts: &[Cage3]) -> (Vec<f64>, Vec<u32>) {
    let (mut pos, mut idx) = (Vec::new(), Vec::new());
    for c in parts {
        let base = (pos.len() / 3) as u32;
        pos.extend(c.verts.iter().flat_map(|p| p.to_array()));
        idx.extend(c.faces.iter().flat_map(|f| f.map(|i| i as u32 + base)));
    }
    (pos, idx)
}

/// Reads `v` and triangulated `f` records of an OBJ file.
pub fn read_obj(path: &str) -> Option<(Vec<f64>, Vec<u32>)> {
    let text = std::fs::read_to_string(path).ok()?;
    let (mut v, mut f) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        match t.first() {
            Some(&"v") => v.extend(t[1..4].iter().map(|x| x.parse::<f64>().unwrap())),
            Some(&"f") => {
                let idx: Vec<u32> = t[1..].iter().map(|x| x.split('/').next().unwrap().parse::<u32>().unwrap() - 1).collect();
                for k in 1..idx.len() - 1 {
                    f.extend([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    Some((v, f))
}

/// The folder of the project's sample models (public/models).
pub fn models_dir() -> String {
    format!("{}/../public/models", env!("CARGO_MANIFEST_DIR"))
}

/// The project's 4:1 bar cage (public/models/bar.cage.obj).
pub fn bar_cage() -> Cage3 {
    let (pos, faces) = read_obj(&format!("{}/bar.cage.obj", models_dir())).expect("public/models/bar.cage.obj");
    Cage3::new(&pos, &faces).unwrap()
}
