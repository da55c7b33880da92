//! Golden cases of the point rotations (docs/math.md#point-rotations) from an independent
//! reference (tests/golden-rotations, provenance in its README): 2D and 3D poses that are not
//! similarities, β 0.5 and 1, several bulging modes, one concave cage (negative double-layer
//! weights). The native engine must give the expected points within 1e-9 of the cage's
//! bounding-box diagonal with f64 storage and 2e-6 with f32 storage, and the paper's vertex
//! rotations must not (so the cases pin the mode, not only the shared steps).

use somigliana_core::cage2::Cage2;
use somigliana_core::cage3::Cage3;
use somigliana_core::deform::{Bulging, Params, Rotations};
use somigliana_core::engine::deform_f64;
use somigliana_core::{precompute, AnyCage, Method, Precision, PrecomputeOptions};

const TOL_F64: f64 = 1e-9;
const TOL_F32: f64 = 2e-6;

struct Case {
    name: String,
    dim: usize,
    params: Params,
    cage: Vec<f64>,
    faces: Vec<u32>,
    deformed: Vec<f64>,
    points: Vec<f64>,
    expected: Vec<f64>,
}

fn read_cases() -> Vec<Case> {
    let path = format!("{}/../tests/golden-rotations/cases.txt", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut cases: Vec<Case> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let t: Vec<&str> = line.split_whitespace().collect();
        let Some(&key) = t.first() else { continue };
        if key.starts_with('#') {
            continue;
        }
        let nums = |xs: &[&str]| -> Vec<f64> { xs.iter().map(|x| x.parse().unwrap_or_else(|_| panic!("{path}:{}: cannot read `{x}`", n + 1))).collect() };
        if key == "case" {
            let bulging = match t[5] {
                "none" => Bulging::None,
                "solid-angle" => Bulging::SolidAngle,
                "swept-volume" => Bulging::SweptVolume,
                b => panic!("{path}:{}: unknown bulging {b}", n + 1),
            };
            let v = nums(&[t[3], t[4], t[6]]);
            let params = Params { nu: v[0], blend: v[1], bulging, sigma: v[2], rotations: Rotations::Point };
            cases.push(Case { name: t[1].into(), dim: t[2].parse().unwrap(), params, cage: vec![], faces: vec![], deformed: vec![], points: vec![], expected: vec![] });
            continue;
        }
        let c = cases.last_mut().unwrap_or_else(|| panic!("{path}:{}: `{key}` before any case", n + 1));
        match key {
            "cage" => c.cage = nums(&t[1..]),
            "faces" => c.faces = t[1..].iter().map(|x| x.parse().unwrap()).collect(),
            "deformed" => c.deformed = nums(&t[1..]),
            "points" => c.points = nums(&t[1..]),
            "expected" => c.expected = nums(&t[1..]),
            k => panic!("{path}:{}: unknown record {k}", n + 1),
        }
    }
    cases
}

fn diagonal(dim: usize, v: &[f64]) -> f64 {
    let mut d2 = 0.0;
    for k in 0..dim {
        let xs = v.iter().skip(k).step_by(dim);
        let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(*x), b.max(*x)));
        d2 += (hi - lo) * (hi - lo);
    }
    d2.sqrt()
}

fn run(c: &Case, precision: Precision, params: &Params) -> Vec<f64> {
    let any = if c.dim == 2 { AnyCage::D2(Cage2::new(&c.cage).unwrap()) } else { AnyCage::D3(Cage3::new(&c.cage, &c.faces).unwrap()) };
    let n = c.points.len() / c.dim;
    let coords = precompute(&any, Method::Somigliana, &c.points, 0..n, PrecomputeOptions { precision, ..Default::default() }, None).unwrap();
    let mut out = vec![0.0; c.points.len()];
    deform_f64(&any, &coords, &c.deformed, params, &mut out).unwrap();
    out
}

fn worst(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn golden_point_rotation_cases() {
    let cases = read_cases();
    assert_eq!(cases.len(), 7, "tests/golden-rotations/cases.txt holds 7 cases");
    for c in &cases {
        assert_eq!(c.expected.len(), c.points.len(), "{}: one expected point per point", c.name);
        let d = diagonal(c.dim, &c.cage);
        let e64 = worst(&run(c, Precision::F64, &c.params), &c.expected);
        assert!(e64 <= TOL_F64 * d, "{}: f64 storage is {e64:e} from the reference", c.name);
        let e32 = worst(&run(c, Precision::F32, &c.params), &c.expected);
        assert!(e32 <= TOL_F32 * d, "{}: f32 storage is {e32:e} from the reference", c.name);
        let vertex = worst(&run(c, Precision::F64, &Params { rotations: Rotations::Vertex, ..c.params }), &c.expected);
        assert!(vertex > 1e-3 * d, "{}: the paper's vertex rotations also match ({vertex:e}): the case does not pin the mode", c.name);
    }
}
