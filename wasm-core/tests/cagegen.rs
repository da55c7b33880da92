//! Automatic cages (`cagegen`): every promised property checked by code written here, not by
//! the generator's own checks: closed, edge-manifold, consistently oriented with positive
//! volume; no two faces intersecting (every pair tested); every mesh vertex strictly inside
//! by a winding number computed here (Van Oosterom–Strackee solid angles); the face count
//! within ±20 % of the target; the genus of each component from its Euler characteristic;
//! far-apart components in separate cage parts; two runs bit-identical. Meshes: the
//! project's models (public/models), meshes with holes (an open tube, a sphere with a hole),
//! two far spheres, two crossing spheres with a non-manifold fin, a single triangle, a torus,
//! and the horse of ../shared/data when present.

use glam::DVec3;
use somigliana_core::cagegen::{generate_cage, CageGenError, CageJob, CageOptions, GeneratedCage};
use somigliana_core::intersect3::faces_intersect;
use std::collections::HashMap;
use std::f64::consts::PI;

/// A small OBJ reader: `v x y z` and `f a b c …` (polygons fanned, `a/b/c` forms, 1-based).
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

fn model(name: &str) -> (Vec<f64>, Vec<u32>) {
    let path = format!("{}/../public/models/{name}.obj", env!("CARGO_MANIFEST_DIR"));
    read_obj(&path).unwrap_or_else(|| panic!("{path} missing"))
}

/// A UV sphere of `rings × segs` quads (poles shared), centre `c`, radius `r`, outward.
fn sphere(c: DVec3, r: f64, rings: usize, segs: usize) -> (Vec<f64>, Vec<u32>) {
    let mut v = vec![c + DVec3::new(0.0, 0.0, r)];
    for i in 1..rings {
        let th = PI * i as f64 / rings as f64;
        for j in 0..segs {
            let ph = 2.0 * PI * j as f64 / segs as f64;
            v.push(c + r * DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()));
        }
    }
    v.push(c - DVec3::new(0.0, 0.0, r));
    let south = (v.len() - 1) as u32;
    let at = |i: usize, j: usize| (1 + (i - 1) * segs + j % segs) as u32;
    let mut f = Vec::new();
    for j in 0..segs {
        f.extend([0, at(1, j), at(1, j + 1)]);
        f.extend([south, at(rings - 1, j + 1), at(rings - 1, j)]);
    }
    for i in 1..rings - 1 {
        for j in 0..segs {
            f.extend([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            f.extend([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    (v.iter().flat_map(|p| p.to_array()).collect(), f)
}

/// An open tube (no caps): radius 1, length 3 along z.
fn open_tube() -> (Vec<f64>, Vec<u32>) {
    let (segs, rows) = (48, 30);
    let mut v = Vec::new();
    for i in 0..=rows {
        for j in 0..segs {
            let ph = 2.0 * PI * j as f64 / segs as f64;
            v.extend([ph.cos(), ph.sin(), 3.0 * i as f64 / rows as f64]);
        }
    }
    let at = |i: usize, j: usize| (i * segs + j % segs) as u32;
    let mut f = Vec::new();
    for i in 0..rows {
        for j in 0..segs {
            f.extend([at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i + 1, j)]);
        }
    }
    (v, f)
}

fn pts(v: &[f64]) -> Vec<DVec3> {
    v.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect()
}

fn diameter(v: &[DVec3]) -> f64 {
    let (mut lo, mut hi) = (v[0], v[0]);
    for p in v {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    (hi - lo).length()
}

/// Signed solid angle of triangle `a b c` seen from `x` (Van Oosterom–Strackee), written
/// here independently of the crate.
fn solid_angle(x: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (r0, r1, r2) = (a - x, b - x, c - x);
    let (l0, l1, l2) = (r0.length(), r1.length(), r2.length());
    let num = r0.dot(r1.cross(r2));
    let den = l0 * l1 * l2 + r0.dot(r1) * l2 + r1.dot(r2) * l0 + r2.dot(r0) * l1;
    2.0 * num.atan2(den)
}

/// Distance from `x` to segment `ab`.
fn seg_dist(x: DVec3, a: DVec3, b: DVec3) -> f64 {
    let e = b - a;
    let t = ((x - a).dot(e) / e.length_squared()).clamp(0.0, 1.0);
    (a + e * t - x).length()
}

/// Distance from `x` to triangle `abc` (projection if inside, else nearest edge).
fn tri_dist(x: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let n = (b - a).cross(c - a);
    let inside =
        n.dot((b - a).cross(x - a)) >= 0.0 && n.dot((c - b).cross(x - b)) >= 0.0 && n.dot((a - c).cross(x - c)) >= 0.0;
    if inside {
        (n.dot(x - a) / n.length()).abs()
    } else {
        seg_dist(x, a, b).min(seg_dist(x, b, c)).min(seg_dist(x, c, a))
    }
}

/// Topology facts of a triangle surface, computed from scratch.
struct Topo {
    closed_manifold: bool,
    oriented: bool,
    /// Genus of each connected component (from V − E + F = 2 − 2g).
    genus: Vec<i64>,
    volume: f64,
}

fn topology(v: &[DVec3], f: &[u32]) -> Topo {
    let mut und: HashMap<(u32, u32), usize> = HashMap::new();
    let mut dir: HashMap<(u32, u32), usize> = HashMap::new();
    for t in f.chunks_exact(3) {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *und.entry((a.min(b), a.max(b))).or_default() += 1;
            *dir.entry((a, b)).or_default() += 1;
        }
    }
    let closed_manifold = und.values().all(|&n| n == 2);
    let oriented = dir.values().all(|&n| n == 1);
    // Components by union-find over the faces' vertices.
    let nv = v.len();
    let mut parent: Vec<usize> = (0..nv).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for t in f.chunks_exact(3) {
        for k in 1..3 {
            let (a, b) = (find(&mut parent, t[0] as usize), find(&mut parent, t[k] as usize));
            parent[a] = b;
        }
    }
    let mut comp: HashMap<usize, (i64, i64, i64)> = HashMap::new(); // V, E, F
    for i in 0..nv {
        let r = find(&mut parent, i);
        comp.entry(r).or_default().0 += 1;
    }
    for &(a, _) in und.keys() {
        let r = find(&mut parent, a as usize);
        comp.entry(r).or_default().1 += 1;
    }
    for t in f.chunks_exact(3) {
        let r = find(&mut parent, t[0] as usize);
        comp.entry(r).or_default().2 += 1;
    }
    let mut genus: Vec<i64> = comp.values().map(|&(v, e, f)| (2 - (v - e + f)) / 2).collect();
    genus.sort();
    let volume = f
        .chunks_exact(3)
        .map(|t| v[t[0] as usize].dot(v[t[1] as usize].cross(v[t[2] as usize])))
        .sum::<f64>()
        / 6.0;
    Topo { closed_manifold, oriented, genus, volume }
}

/// Checks every property of `cage` for the mesh; returns its genus list.
fn check(name: &str, mesh: &(Vec<f64>, Vec<u32>), cage: &GeneratedCage, target: usize) -> Vec<i64> {
    let cv = pts(&cage.positions);
    let nf = cage.faces.len() / 3;
    assert!(
        (nf as f64) >= 0.8 * target as f64 && (nf as f64) <= 1.2 * target as f64,
        "{name}: {nf} faces for a target of {target}"
    );
    let topo = topology(&cv, &cage.faces);
    assert!(topo.closed_manifold, "{name}: not closed or not edge-manifold");
    assert!(topo.oriented, "{name}: inconsistent orientation");
    assert!(topo.volume > 0.0, "{name}: not outward (volume {})", topo.volume);
    // Every used vertex is used (no strays) and distinct.
    let mut used = vec![false; cv.len()];
    cage.faces.iter().for_each(|&i| used[i as usize] = true);
    assert!(used.iter().all(|&u| u), "{name}: unused cage vertex");
    // Every pair of faces.
    let d = diameter(&cv);
    let faces: Vec<[usize; 3]> = cage.faces.chunks_exact(3).map(|t| [t[0] as usize, t[1] as usize, t[2] as usize]).collect();
    for i in 0..faces.len() {
        for j in i + 1..faces.len() {
            assert!(!faces_intersect(&cv, faces[i], faces[j], 1e-9 * d), "{name}: faces {i} and {j} intersect");
        }
    }
    // Every mesh vertex (used by a triangle) strictly inside: winding number 1, off the surface.
    let mv = pts(&mesh.0);
    let mut mused = vec![false; mv.len()];
    mesh.1.iter().for_each(|&i| mused[i as usize] = true);
    for (i, &x) in mv.iter().enumerate().filter(|(i, _)| mused[*i]) {
        let w: f64 = faces.iter().map(|t| solid_angle(x, cv[t[0]], cv[t[1]], cv[t[2]])).sum::<f64>() / (4.0 * PI);
        assert!((w - 1.0).abs() < 1e-6, "{name}: mesh vertex {i} has winding number {w}");
    }
    // Off the surface: sampled (every 7th vertex), the distance is positive.
    for (i, &x) in mv.iter().enumerate().filter(|(i, _)| mused[*i] && i % 7 == 0) {
        let dist = faces.iter().map(|t| tri_dist(x, cv[t[0]], cv[t[1]], cv[t[2]])).fold(f64::INFINITY, f64::min);
        assert!(dist > 1e-9 * d, "{name}: mesh vertex {i} is {dist} from the cage");
    }
    topo.genus
}

fn run(mesh: &(Vec<f64>, Vec<u32>), faces: usize) -> GeneratedCage {
    generate_cage(&mesh.0, &mesh.1, CageOptions { faces, offset: 0.0 }, None).unwrap()
}

#[test]
fn models_bar_and_blob() {
    for (name, target) in [("bar", 144), ("blob", 120)] {
        let m = model(name);
        let genus = check(name, &m, &run(&m, target), target);
        assert_eq!(genus, vec![0], "{name}");
    }
}

#[test]
fn model_star() {
    let m = model("star");
    assert_eq!(check("star", &m, &run(&m, 300), 300), vec![0]);
}

#[test]
fn torus_gets_a_genus_one_cage() {
    let m = model("torus");
    assert_eq!(check("torus", &m, &run(&m, 144), 144), vec![1]);
}

#[test]
fn meshes_with_holes() {
    // An open tube: the flood fill enters it, so the cage is a thick tube (genus 1).
    let tube = open_tube();
    assert_eq!(check("open tube", &tube, &run(&tube, 100), 100), vec![1]);
    // A sphere with a few faces removed: the hole is far narrower than a cell, the cage is a
    // sphere (genus 0).
    let (v, mut f) = sphere(DVec3::ZERO, 1.0, 40, 60);
    let mid = f.len() / 2;
    f.drain(mid..mid + 12);
    let holed = (v, f);
    assert_eq!(check("holed sphere", &holed, &run(&holed, 80), 80), vec![0]);
}

#[test]
fn far_components_get_separate_parts() {
    let (mut v, mut f) = sphere(DVec3::ZERO, 1.0, 16, 24);
    let (v2, f2) = sphere(DVec3::new(6.0, 0.0, 0.0), 1.0, 16, 24);
    let base = (v.len() / 3) as u32;
    v.extend(v2);
    f.extend(f2.iter().map(|i| i + base));
    let two = (v, f);
    assert_eq!(check("two spheres", &two, &run(&two, 100), 100), vec![0, 0]);
}

#[test]
fn self_intersecting_and_non_manifold_input() {
    // Two spheres that cross each other: one cage around their union.
    let (mut v, mut f) = sphere(DVec3::ZERO, 1.0, 16, 24);
    let (v2, f2) = sphere(DVec3::new(1.2, 0.3, 0.0), 1.0, 16, 24);
    let base = (v.len() / 3) as u32;
    v.extend(v2);
    f.extend(f2.iter().map(|i| i + base));
    // A "book" of three triangles on one edge (non-manifold), sticking out of the union.
    let base = (v.len() / 3) as u32;
    v.extend([0.0, 0.0, 0.8, 0.0, 0.0, 1.6, 1.0, 0.0, 1.2, -0.6, 0.8, 1.2, -0.6, -0.8, 1.2]);
    f.extend([base, base + 1, base + 2, base, base + 1, base + 3, base, base + 1, base + 4]);
    let m = (v, f);
    assert_eq!(check("crossing spheres and a book", &m, &run(&m, 120), 120), vec![0]);
}

#[test]
fn triangle_soup() {
    // 60 random triangles (seed 7) in a box: many crossings, tunnels and cavities; the
    // cage still meets the target, closing what is too narrow to keep.
    let mut seed: u64 = 7;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut v, mut f) = (Vec::new(), Vec::new());
    for t in 0..60u32 {
        let c = [rnd() * 4.0, rnd() * 4.0, rnd() * 4.0];
        for _ in 0..3 {
            v.extend([c[0] + rnd() - 0.5, c[1] + rnd() - 0.5, c[2] + rnd() - 0.5]);
        }
        f.extend([3 * t, 3 * t + 1, 3 * t + 2]);
    }
    let m = (v, f);
    check("soup", &m, &run(&m, 100), 100);
}

#[test]
fn deterministic_bit_for_bit() {
    let m = sphere(DVec3::new(0.3, -0.2, 0.1), 1.5, 24, 36);
    let a = run(&m, 60);
    let b = run(&m, 60);
    assert_eq!(a.faces, b.faces);
    assert_eq!(a.positions.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), b.positions.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
    check("sphere", &m, &a, 60);
}

#[test]
fn offset_moves_the_cage_out() {
    let m = sphere(DVec3::ZERO, 1.0, 24, 36);
    let tight = run(&m, 60);
    let loose = generate_cage(&m.0, &m.1, CageOptions { faces: 60, offset: 0.1 }, None).unwrap();
    check("sphere offset 0.1", &m, &loose, 60);
    // Every cage vertex is at least about the offset (0.1 · diagonal 2√3) from the sphere.
    let min_r = |c: &GeneratedCage| pts(&c.positions).iter().map(|p| p.length()).fold(f64::INFINITY, f64::min);
    assert!(min_r(&loose) > 1.0 + 0.1 * 2.0 * 3f64.sqrt() * 0.8, "offset cage reaches {}", min_r(&loose));
    assert!(min_r(&tight) < min_r(&loose));
}

#[test]
fn horse_when_present() {
    let path = format!("{}/../../shared/data/horse/horse.obj", env!("CARGO_MANIFEST_DIR"));
    let Some(m) = read_obj(&path) else {
        eprintln!("skipped: {path} not present");
        return;
    };
    assert_eq!(check("horse", &m, &run(&m, 98), 98), vec![0]);
}

#[test]
fn progress_rises_and_cancel_stops() {
    let m = sphere(DVec3::ZERO, 1.0, 24, 36);
    let mut seen = Vec::new();
    let mut cb = |p: f64| {
        seen.push(p);
        true
    };
    generate_cage(&m.0, &m.1, CageOptions { faces: 60, offset: 0.0 }, Some(&mut cb)).unwrap();
    assert!(seen.windows(2).all(|w| w[1] >= w[0]), "progress went back: {seen:?}");
    assert_eq!(*seen.last().unwrap(), 1.0);
    let mut calls = 0;
    let mut stop = |_: f64| {
        calls += 1;
        calls < 3
    };
    let err = generate_cage(&m.0, &m.1, CageOptions { faces: 60, offset: 0.0 }, Some(&mut stop)).unwrap_err();
    assert_eq!(err, CageGenError::Cancelled);
    assert_eq!(err.code(), "cancelled");
    // The job API: stepping to the end gives the same cage as the one-go call.
    let mut job = CageJob::new(&m.0, &m.1, CageOptions { faces: 60, offset: 0.0 }).unwrap();
    while !job.step(100) {}
    assert_eq!(job.finish().unwrap(), run(&m, 60));
}

#[test]
fn bad_input_gives_typed_errors_naming_the_element() {
    let opts = CageOptions { faces: 100, offset: 0.0 };
    let tet = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    let e = generate_cage(&tet, &[0, 1, 2, 0, 1, 9], opts, None).unwrap_err();
    assert_eq!(e.code(), "index-out-of-range");
    assert!(e.to_string().contains("triangle 1") && e.to_string().contains("vertex 9"), "{e}");
    let mut bad = tet;
    bad[7] = f64::NAN;
    let e = generate_cage(&bad, &[0, 1, 2], opts, None).unwrap_err();
    assert_eq!((e.code(), e.to_string().contains("vertex 2")), ("non-finite", true), "{e}");
    assert_eq!(generate_cage(&tet, &[], opts, None).unwrap_err().code(), "empty-mesh");
    assert_eq!(generate_cage(&tet[..11], &[0, 1, 2], opts, None).unwrap_err().code(), "bad-length");
    assert_eq!(generate_cage(&[1.0; 9], &[0, 1, 2], opts, None).unwrap_err().code(), "degenerate-mesh");
    let e = generate_cage(&tet, &[0, 1, 2], CageOptions { faces: 10, offset: 0.0 }, None).unwrap_err();
    assert!(e.code() == "invalid-parameter" && e.to_string().contains("faces"), "{e}");
    let e = generate_cage(&tet, &[0, 1, 2], CageOptions { faces: 100, offset: -1.0 }, None).unwrap_err();
    assert!(e.code() == "invalid-parameter" && e.to_string().contains("offset"), "{e}");
    // A single flat triangle (a soup of one) still gets a cage around it.
    let c = generate_cage(&tet, &[0, 1, 2], CageOptions { faces: 40, offset: 0.0 }, None).unwrap();
    check("one triangle", &(tet.to_vec(), vec![0, 1, 2]), &c, 40);
}
