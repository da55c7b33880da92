//! Stored coordinates as bytes (somigliana_core::serial): read back, they deform bit for bit as
//! the computed ones, for every method, both precisions, 2D and 3D; every truncation and every
//! single-bit flip of a buffer is refused with a typed error, as are buffers of another format
//! or library version and buffers of another cage.

use somigliana_core::cage::AnyCage;
use somigliana_core::cage2::Cage2;
use somigliana_core::cage3::Cage3;
use somigliana_core::deform::Params;
use somigliana_core::engine::build_coefficients;
use somigliana_core::error::Error;
use somigliana_core::serial::{self, from_bytes, to_bytes, xxh64, HEADER};
use somigliana_core::store::{Coordinates, Data};
use somigliana_core::{precompute, Method, Precision, PrecomputeOptions};

mod common;
use common::shapes3::{cube, indices};

fn square(s: f64) -> AnyCage {
    AnyCage::D2(Cage2::new(&[0.0, 0.0, s, 0.0, s, s, 0.0, s]).unwrap())
}

fn box3(s: f64) -> AnyCage {
    AnyCage::D3(cube(glam::DVec3::ZERO, glam::DVec3::splat(s)))
}

/// Points strictly inside the unit square / cube (`dim` per point).
fn points(dim: usize, n: usize) -> Vec<f64> {
    (0..n * dim).map(|i| 0.1 + 0.8 * ((i * 7919 % 97) as f64 / 97.0)).collect()
}

fn coords(cage: &AnyCage, method: Method, precision: Precision, n: usize) -> Coordinates {
    let p = points(cage.dim(), n);
    let opts = PrecomputeOptions { precision, ..Default::default() };
    precompute(cage, method, &p, 1..n, opts, None).unwrap()
}

fn bits(c: &Coordinates) -> Vec<u64> {
    match &c.data {
        Data::F32(v) => v.iter().map(|x| x.to_bits() as u64).collect(),
        Data::F64(v) => v.iter().map(|x| x.to_bits()).collect(),
    }
}

/// The deformed points (f64 output) of `c` for a sheared, moved copy of the cage.
fn deformed(cage: &AnyCage, c: &Coordinates) -> Vec<u64> {
    let rest: Vec<f64> = match cage {
        AnyCage::D2(k) => k.verts.iter().flat_map(|v| [v.x, v.y]).collect(),
        AnyCage::D3(k) => k.verts.iter().flat_map(|v| v.to_array()).collect(),
    };
    let d = cage.dim();
    let moved: Vec<f64> = rest.iter().enumerate().map(|(i, x)| x * 1.1 + 0.3 * rest[i - i % d] + 0.05 * (i as f64).sin()).collect();
    let params = Params { blend: 0.5, sigma: 0.5, ..Params::default() };
    let pc = build_coefficients(cage, c.layout.method, c.precision(), &moved, &params).unwrap();
    let mut out = vec![0.0; d * c.count];
    c.apply_f64(&pc, &mut out);
    out.iter().map(|x| x.to_bits()).collect()
}

fn code(r: Result<Coordinates, Error>) -> &'static str {
    match r {
        Ok(_) => "accepted",
        Err(e) => e.code(),
    }
}

#[test]
fn read_back_coordinates_deform_bit_identically() {
    for (name, cage) in [("2D square", square(1.0)), ("3D cube", box3(1.0))] {
        for method in Method::ALL {
            for precision in [Precision::F32, Precision::F64] {
                let c = coords(&cage, method, precision, 9);
                let back = from_bytes(&to_bytes(&c, &cage), &cage).unwrap_or_else(|e| panic!("{name} {method:?} {precision:?}: {e}"));
                assert_eq!((back.start, back.count, back.layout, back.precision()), (1, 8, c.layout, precision), "{name} {method:?}");
                assert_eq!(bits(&back), bits(&c), "{name} {method:?} {precision:?}: stored numbers differ");
                assert_eq!(deformed(&cage, &back), deformed(&cage, &c), "{name} {method:?} {precision:?}: deformation differs");
            }
        }
    }
}

#[test]
fn the_header_says_what_the_buffer_holds() {
    let cage = box3(1.0);
    let c = coords(&cage, Method::Green, Precision::F64, 5);
    let b = to_bytes(&c, &cage);
    assert_eq!(&b[..8], b"SOMICOOR");
    assert_eq!(u32::from_le_bytes(b[8..12].try_into().unwrap()), serial::FORMAT_VERSION);
    assert_eq!(&b[12..12 + serial::library_version().len()], serial::library_version().as_bytes());
    assert_eq!(&b[28..32], &[1, 3, 8, 0]);
    assert_eq!(b.len(), HEADER + 4 * c.layout.row_len() * 8 + 8);
    assert_eq!(u64::from_le_bytes(b[b.len() - 8..].try_into().unwrap()), xxh64(&b[..b.len() - 8], 0));
}

#[test]
fn every_truncation_and_every_bit_flip_is_refused() {
    for cage in [square(1.0), box3(1.0)] {
        let c = coords(&cage, Method::Somigliana, Precision::F32, 3);
        let b = to_bytes(&c, &cage);
        for len in 0..b.len() {
            let got = code(from_bytes(&b[..len], &cage));
            assert_eq!(got, "bad-bytes", "truncated to {len} of {} bytes", b.len());
        }
        let mut longer = b.clone();
        longer.push(0);
        assert_eq!(code(from_bytes(&longer, &cage)), "bad-bytes", "one byte too many");
        for at in 0..b.len() {
            for bit in 0..8 {
                let mut f = b.clone();
                f[at] ^= 1 << bit;
                let got = code(from_bytes(&f, &cage));
                // The first 28 bytes say which format and library version the buffer is.
                let ok = if (8..28).contains(&at) { got == "version-mismatch" } else { got == "bad-bytes" };
                assert!(ok, "bit {bit} of byte {at} flipped: {got}");
            }
        }
    }
}

/// Rewrites the checksum after an edit (as a writer of another version would have).
fn resealed(mut b: Vec<u8>) -> Vec<u8> {
    let n = b.len() - 8;
    let sum = xxh64(&b[..n], 0);
    b[n..].copy_from_slice(&sum.to_le_bytes());
    b
}

#[test]
fn other_versions_are_refused_by_name() {
    let cage = square(1.0);
    let b = to_bytes(&coords(&cage, Method::Mvc, Precision::F32, 4), &cage);
    let mut other_format = b.clone();
    other_format[8..12].copy_from_slice(&2u32.to_le_bytes());
    let e = from_bytes(&resealed(other_format), &cage).err().unwrap();
    assert_eq!(e.code(), "version-mismatch");
    assert!(e.to_string().contains("byte format version 2"), "{e}");

    let mut other_library = b.clone();
    other_library[12..28].copy_from_slice(b"0.0.9\0\0\0\0\0\0\0\0\0\0\0");
    let e = from_bytes(&resealed(other_library), &cage).err().unwrap();
    assert_eq!(e.code(), "version-mismatch");
    assert!(e.to_string().contains("library version 0.0.9"), "{e}");
}

#[test]
fn buffers_of_another_cage_are_refused() {
    let cage = box3(1.0);
    let b = to_bytes(&coords(&cage, Method::Somigliana, Precision::F32, 4), &cage);
    // Same counts, other positions.
    let e = from_bytes(&b, &box3(1.5)).err().unwrap();
    assert_eq!(e.code(), "cage-mismatch");
    assert!(e.to_string().contains("another cage"), "{e}");
    // Same positions, faces listed in another order.
    let k = cube(glam::DVec3::ZERO, glam::DVec3::ONE);
    let mut faces = k.faces.clone();
    faces.rotate_left(1);
    let flat: Vec<f64> = k.verts.iter().flat_map(|v| v.to_array()).collect();
    let shuffled = AnyCage::D3(Cage3::new(&flat, &indices(&faces)).unwrap());
    assert_eq!(code(from_bytes(&b, &shuffled)), "cage-mismatch");
    // Another shape or dimension.
    let e = from_bytes(&b, &square(1.0)).err().unwrap();
    assert_eq!(e.code(), "cage-mismatch");
    assert!(e.to_string().contains("3D cage of 8 vertices and 12 faces; this cage is 2D with 4 vertices"), "{e}");
    // The same cage built again is the same cage.
    assert!(from_bytes(&b, &box3(1.0)).is_ok());
}

#[test]
fn a_resealed_buffer_with_an_inconsistent_layout_is_refused() {
    let cage = square(1.0);
    let b = to_bytes(&coords(&cage, Method::Somigliana, Precision::F32, 4), &cage);
    for (at, value, what) in [(28usize, 9u8, "method"), (29, 4, "dimension"), (30, 2, "precision"), (40, 1, "row length"), (56, 7, "point count")] {
        let mut f = b.clone();
        f[at] = value;
        assert_eq!(code(from_bytes(&resealed(f), &cage)), "bad-bytes", "{what}");
    }
}
