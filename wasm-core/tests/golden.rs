//! Golden cases from an independent implementation (tests/golden, provenance in its README):
//! the whole pipeline — coordinates, steps 1–7 of docs/math.md#deformation-pipeline — for
//! poses that are not similarities, where the exact invariants of the other tests say nothing.
//! Every case runs through the native engine with f64 storage (≤ 1e-9 × the cage's
//! bounding-box diagonal) and with the default f32 storage (its rounding only). The expected
//! files are never edited by hand.

use somigliana_core::cage2::Cage2;
use somigliana_core::cage3::Cage3;
use somigliana_core::deform::{Bulging, Params};
use somigliana_core::engine::deform_f64;
use somigliana_core::{precompute, AnyCage, Method, Precision, PrecomputeOptions};

/// Agreement with f64 storage, relative to the cage's bounding-box diagonal (tests/golden/README.md).
const TOL_F64: f64 = 1e-9;
/// Agreement with f32 storage: a stored number carries a relative rounding of 2⁻²⁴ ≈ 6e-8, and a
/// point sums a few hundred of them with coefficients of order one; the cases stay below
/// 4e-7 of the diagonal, so 2e-6 leaves room without hiding a wrong formula.
const TOL_F32: f64 = 2e-6;

fn golden_dir() -> String {
    format!("{}/../tests/golden", env!("CARGO_MANIFEST_DIR"))
}

/// `v` records (all three numbers) and polygon `f` records (1-based, `v/vt/vn` allowed) of an OBJ file.
fn read_obj(name: &str) -> (Vec<[f64; 3]>, Vec<Vec<u32>>) {
    let path = format!("{}/{name}", golden_dir());
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let (mut v, mut f) = (Vec::new(), Vec::new());
    for (i, line) in text.lines().enumerate() {
        let t: Vec<&str> = line.split_whitespace().collect();
        match t.first() {
            Some(&"v") if t.len() >= 4 => {
                let p: Vec<f64> = t[1..4].iter().map(|x| x.parse().unwrap_or_else(|_| panic!("{path}:{}: cannot read `{line}`", i + 1))).collect();
                v.push([p[0], p[1], p[2]]);
            }
            Some(&"f") => f.push(
                t[1..]
                    .iter()
                    .map(|x| x.split('/').next().unwrap().parse::<u32>().unwrap_or_else(|_| panic!("{path}:{}: cannot read `{line}`", i + 1)) - 1)
                    .collect(),
            ),
            _ => {}
        }
    }
    (v, f)
}

struct Case {
    name: String,
    dim: usize,
    points: String,
    cage: String,
    deformed: String,
    expected: String,
    method: Method,
    params: Params,
}

/// The CLI flags of a case (`--method …` and the Somigliana parameters).
fn parse_flags(name: &str, flags: &str) -> (Method, Params) {
    let mut method = Method::Somigliana;
    let mut p = Params::default();
    let t: Vec<&str> = flags.split_whitespace().collect();
    for pair in t.chunks(2) {
        let value = pair.get(1).copied().unwrap_or_else(|| panic!("{name}: flag {} has no value", pair[0]));
        let num = || value.parse::<f64>().unwrap_or_else(|_| panic!("{name}: {} {value}", pair[0]));
        match pair[0] {
            "--method" => {
                method = match value {
                    "somigliana" => Method::Somigliana,
                    "green" => Method::Green,
                    "mvc" => Method::Mvc,
                    _ => panic!("{name}: unknown method {value}"),
                }
            }
            "--nu" => p.nu = num(),
            "--blend" => p.blend = num(),
            "--sigma" => p.sigma = num(),
            "--bulging" => {
                p.bulging = match value {
                    "none" => Bulging::None,
                    "solid-angle" => Bulging::SolidAngle,
                    "swept-volume" => Bulging::SweptVolume,
                    _ => panic!("{name}: unknown bulging mode {value}"),
                }
            }
            other => panic!("{name}: unknown flag {other}"),
        }
    }
    (method, p)
}

fn cases() -> Vec<Case> {
    let path = format!("{}/cases.tsv", golden_dir());
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("cases.tsv has a header").split('\t').collect();
    assert_eq!(header, ["name", "dim", "points", "cage", "deformed_cage", "expected", "flags"], "cases.tsv columns");
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let c: Vec<&str> = l.split('\t').collect();
            let (method, params) = parse_flags(c[0], c[6]);
            Case {
                name: c[0].into(),
                dim: c[1].parse().unwrap(),
                points: c[2].into(),
                cage: c[3].into(),
                deformed: c[4].into(),
                expected: c[5].into(),
                method,
                params,
            }
        })
        .collect()
}

fn flat(v: &[[f64; 3]], dim: usize) -> Vec<f64> {
    v.iter().flat_map(|p| p[..dim].to_vec()).collect()
}

/// The bounding-box diagonal of the rest cage.
fn diagonal(v: &[[f64; 3]]) -> f64 {
    let mut lo = v[0];
    let mut hi = v[0];
    for p in v {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt()
}

/// Runs one case with the given storage; returns the largest distance to the expected points
/// over the cage diagonal.
fn run(case: &Case, precision: Precision) -> f64 {
    let (cage_v, cage_f) = read_obj(&case.cage);
    let (def_v, _) = read_obj(&case.deformed);
    let (pts_v, _) = read_obj(&case.points);
    let (exp_v, _) = read_obj(&case.expected);
    assert_eq!(pts_v.len(), exp_v.len(), "{}: points and expected points differ in count", case.name);
    assert_eq!(cage_v.len(), def_v.len(), "{}: rest and deformed cage differ in vertex count", case.name);
    let d = case.dim;
    let cage = if d == 2 {
        // A 2D cage is one polygon face in vertex order.
        assert_eq!(cage_f.len(), 1, "{}: a 2D cage is one polygon", case.name);
        let order: Vec<[f64; 3]> = cage_f[0].iter().map(|&i| cage_v[i as usize]).collect();
        assert_eq!(order.len(), cage_v.len(), "{}: the polygon uses every vertex", case.name);
        assert!(cage_f[0].iter().enumerate().all(|(k, &i)| k == i as usize), "{}: polygon in vertex order", case.name);
        AnyCage::D2(Cage2::new(&flat(&order, 2)).unwrap_or_else(|e| panic!("{}: {e}", case.name)))
    } else {
        let faces: Vec<u32> = cage_f.iter().flat_map(|f| f.iter().copied()).collect();
        assert!(cage_f.iter().all(|f| f.len() == 3), "{}: triangle cage", case.name);
        AnyCage::D3(Cage3::new(&flat(&cage_v, 3), &faces).unwrap_or_else(|e| panic!("{}: {e}", case.name)))
    };
    let points = flat(&pts_v, d);
    let opts = PrecomputeOptions { precision, ..Default::default() };
    let coords = precompute(&cage, case.method, &points, 0..pts_v.len(), opts, None)
        .unwrap_or_else(|e| panic!("{}: precompute: {e}", case.name));
    let mut out = vec![0.0; points.len()];
    deform_f64(&cage, &coords, &flat(&def_v, d), &case.params, &mut out)
        .unwrap_or_else(|e| panic!("{}: deform: {e}", case.name));
    let diag = diagonal(&cage_v);
    let mut worst: f64 = 0.0;
    for (i, e) in exp_v.iter().enumerate() {
        let dist = (0..d).map(|k| (out[d * i + k] - e[k]).powi(2)).sum::<f64>().sqrt();
        assert!(dist.is_finite(), "{}: point {} is not finite", case.name, i + 1);
        worst = worst.max(dist / diag);
    }
    worst
}

fn check_all(precision: Precision, tol: f64) {
    let cases = cases();
    assert_eq!(cases.len(), 24, "tests/golden/cases.tsv holds the 24 cases of its README");
    let mut failures = Vec::new();
    for case in &cases {
        let worst = run(case, precision);
        println!("{:<20} {precision:?}: max |x − expected| = {worst:.2e} × diagonal", case.name);
        if worst > tol {
            failures.push(format!("{} ({worst:.2e} > {tol:e})", case.name));
        }
    }
    assert!(failures.is_empty(), "{precision:?} storage: golden cases off: {}", failures.join(", "));
}

#[test]
fn golden_cases_f64_storage() {
    check_all(Precision::F64, TOL_F64);
}

#[test]
fn golden_cases_f32_storage() {
    check_all(Precision::F32, TOL_F32);
}

/// The case list covers what its README says: both dimensions, every method, and every
/// bulging mode at four blends — so a case dropped from cases.tsv fails here.
#[test]
fn golden_cases_cover_every_mode() {
    let cases = cases();
    for dim in [2, 3] {
        for m in [Method::Green, Method::Mvc] {
            assert!(cases.iter().any(|c| c.dim == dim && c.method == m), "{dim}D {m:?} case missing");
        }
        for (blend, bulging) in [(0.0, Bulging::SweptVolume), (0.3, Bulging::SolidAngle), (0.7, Bulging::SweptVolume), (1.0, Bulging::None)] {
            assert!(
                cases.iter().any(|c| c.dim == dim
                    && c.method == Method::Somigliana
                    && c.params.blend == blend
                    && c.params.bulging == bulging),
                "{dim}D Somigliana blend {blend} {bulging:?} case missing"
            );
        }
    }
}
