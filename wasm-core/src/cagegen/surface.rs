//! The boundary of the solid cells as a closed, edge-manifold, outward triangle surface.
//!
//! A grid node is *inside* when any of its (up to 8) cells is solid, so every solid cell
//! has all its corners inside and the surface passes only through cells that are not solid.
//! Each cell is split into the 6 tetrahedra of the Kuhn (Freudenthal) triangulation (the
//! paths from corner `(0,0,0)` to `(1,1,1)` along the axes in each of the 6 orders), which
//! is consistent across neighbouring cells; marching tetrahedra then places one vertex at
//! the midpoint of every tetrahedron edge that joins an inside node to an outside one and
//! one or two triangles per tetrahedron. This is the level set `½` of the piecewise-linear
//! interpolant of the 0/1 node values on a simplicial complex; since no node takes the
//! value `½` it is a closed 2-manifold without boundary (no cube ambiguities, unlike
//! marching cubes: W. E. Lorensen, H. E. Cline, *Marching cubes*, SIGGRAPH 1987; A. Doi,
//! A. Koide, *An efficient method of triangulating equi-valued surfaces by using
//! tetrahedral cells*, IEICE Trans. E74(1), 1991). Each triangle is oriented so that its
//! normal points from the inside nodes of its tetrahedron to the outside ones.

use super::grid::Grid;
use glam::DVec3;
use std::collections::HashMap;

/// The six Kuhn tetrahedra of the unit cube, as corner bit masks (bit 0: +x, 1: +y, 2: +z).
const KUHN: [[u8; 4]; 6] = [
    [0, 1, 3, 7],
    [0, 1, 5, 7],
    [0, 2, 3, 7],
    [0, 2, 6, 7],
    [0, 4, 5, 7],
    [0, 4, 6, 7],
];

/// The extracted surface: vertex positions and outward triangles.
pub struct Surface {
    pub verts: Vec<DVec3>,
    pub faces: Vec<[u32; 3]>,
}

/// Extracts the boundary of `grid.solid` (see the module docs).
pub fn extract(grid: &Grid) -> Surface {
    let [nx, ny, nz] = grid.n;
    let (mx, my, mz) = (nx + 1, ny + 1, nz + 1);
    let node = |x: usize, y: usize, z: usize| x + mx * (y + my * z);
    let mut inside = vec![false; mx * my * mz];
    for z in 0..nz {
        for y in 0..ny {
            for x in 0..nx {
                if grid.solid[grid.index(x, y, z)] {
                    for c in 0..8 {
                        inside[node(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1))] = true;
                    }
                }
            }
        }
    }
    let pos = |i: usize| {
        let (x, y, z) = (i % mx, (i / mx) % my, i / (mx * my));
        grid.origin + DVec3::new(x as f64, y as f64, z as f64) * grid.h
    };
    let mut verts: Vec<DVec3> = Vec::new();
    let mut faces: Vec<[u32; 3]> = Vec::new();
    let mut edge_vertex: HashMap<u64, u32> = HashMap::new();
    let mut vertex_on = |a: usize, b: usize, verts: &mut Vec<DVec3>| -> u32 {
        let key = ((a.min(b) as u64) << 32) | a.max(b) as u64;
        *edge_vertex.entry(key).or_insert_with(|| {
            verts.push(0.5 * (pos(a) + pos(b)));
            (verts.len() - 1) as u32
        })
    };
    for z in 0..nz {
        for y in 0..ny {
            for x in 0..nx {
                let corner: [usize; 8] =
                    std::array::from_fn(|c| node(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1)));
                let count = corner.iter().filter(|&&i| inside[i]).count();
                if count == 0 || count == 8 {
                    continue;
                }
                for tet in &KUHN {
                    let ids: [usize; 4] = std::array::from_fn(|k| corner[tet[k] as usize]);
                    let ins: Vec<usize> = ids.iter().copied().filter(|&i| inside[i]).collect();
                    let outs: Vec<usize> = ids.iter().copied().filter(|&i| !inside[i]).collect();
                    if ins.is_empty() || outs.is_empty() {
                        continue;
                    }
                    let cin = ins.iter().map(|&i| pos(i)).sum::<DVec3>() / ins.len() as f64;
                    let cout = outs.iter().map(|&i| pos(i)).sum::<DVec3>() / outs.len() as f64;
                    let dir = cout - cin;
                    let emit = |t: [u32; 3], verts: &[DVec3], faces: &mut Vec<[u32; 3]>| {
                        let n = (verts[t[1] as usize] - verts[t[0] as usize]).cross(verts[t[2] as usize] - verts[t[0] as usize]);
                        faces.push(if n.dot(dir) > 0.0 { t } else { [t[0], t[2], t[1]] });
                    };
                    match (ins.len(), outs.len()) {
                        (1, 3) => {
                            let t = [
                                vertex_on(ins[0], outs[0], &mut verts),
                                vertex_on(ins[0], outs[1], &mut verts),
                                vertex_on(ins[0], outs[2], &mut verts),
                            ];
                            emit(t, &verts, &mut faces);
                        }
                        (3, 1) => {
                            let t = [
                                vertex_on(ins[0], outs[0], &mut verts),
                                vertex_on(ins[1], outs[0], &mut verts),
                                vertex_on(ins[2], outs[0], &mut verts),
                            ];
                            emit(t, &verts, &mut faces);
                        }
                        _ => {
                            // Inside a, b; outside c, d: the planar quad ac, bc, bd, ad.
                            let (a, b, c, d) = (ins[0], ins[1], outs[0], outs[1]);
                            let q = [
                                vertex_on(a, c, &mut verts),
                                vertex_on(b, c, &mut verts),
                                vertex_on(b, d, &mut verts),
                                vertex_on(a, d, &mut verts),
                            ];
                            emit([q[0], q[1], q[2]], &verts, &mut faces);
                            emit([q[0], q[2], q[3]], &verts, &mut faces);
                        }
                    }
                }
            }
        }
    }
    Surface { verts, faces }
}

/// A rough lower bound on the faces a cage of this surface's topology can be simplified to:
/// 8 per sphere-like component, 20 more per handle (genus from the Euler characteristic
/// `V − E + F = 2 − 2g` of each component).
pub fn min_faces(s: &Surface) -> usize {
    let nv = s.verts.len();
    let mut parent: Vec<u32> = (0..nv as u32).collect();
    fn find(p: &mut [u32], mut i: u32) -> u32 {
        while p[i as usize] != i {
            p[i as usize] = p[p[i as usize] as usize];
            i = p[i as usize];
        }
        i
    }
    for f in &s.faces {
        for k in 1..3 {
            let (a, b) = (find(&mut parent, f[0]), find(&mut parent, f[k]));
            parent[a as usize] = b;
        }
    }
    // Per root: V, F (E = 3F/2 on a closed surface).
    let mut count: HashMap<u32, (i64, i64)> = HashMap::new();
    for v in 0..nv as u32 {
        count.entry(find(&mut parent, v)).or_default().0 += 1;
    }
    for f in &s.faces {
        count.entry(find(&mut parent, f[0])).or_default().1 += 1;
    }
    count
        .values()
        .map(|&(v, f)| {
            let chi = v - 3 * f / 2 + f;
            let genus = ((2 - chi) / 2).max(0) as usize;
            8 + 20 * genus
        })
        .sum()
}
