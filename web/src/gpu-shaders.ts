// The WGSL compute shaders of the GPU deformer: step 7 per point (docs/math.md#step-7-per-point)
// for one dimension, and the vertex normals of the deformed mesh.
//
// Rows are blocked by 64 points (the workgroup size): number j of point 64 b + l sits at
// (b · rowLength + j) · 64 + l, so the 64 threads of a workgroup read adjacent words. The
// coefficients are `width` numbers per stored number in logical row order: the right-hand side
// (`dim`), then with the solve `M(x)` column-major (`dim²`), zero past `mLength`; with point
// rotations (docs/math.md#point-rotations) the face sums (`dim`, read from `mLength` on), the
// Cayley coordinates (1 in 2D, 3 in 3D) and the `dim³` numbers of the `Z_ab` (read before it).
// `frame.info`: row length, mLength, mode (0 plain, 1 solve, 2 point rotations), width.

/** Points per workgroup, and per block of the stored rows. */
export const BLOCK = 64;

/** Numbers summed into one partial sum before it joins the total (blocked summation keeps
 * the f32 rounding of a long row near that of a short one). */
const PARTIAL = 32;

/** Bytes of the frame uniform: post (3 × vec4), center (vec4), info (vec4u). */
export const FRAME_BYTES = 80;
/** Bytes of a chunk's uniform: base, count, blocks, spare. */
export const CHUNK_BYTES = 16;

const HEADER = /* wgsl */ `
struct Frame { post0: vec4f, post1: vec4f, post2: vec4f, center: vec4f, info: vec4u };
struct Chunk { base: u32, count: u32, blocks: u32, spare: u32 };
@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<uniform> chunk: Chunk;
@group(0) @binding(2) var<storage, read> coef: array<f32>;
@group(0) @binding(3) var<storage, read> rows: array<f32>;
@group(0) @binding(4) var<storage, read_write> positions: array<f32>;
`;

function deform3(): string {
  return /* wgsl */ `${HEADER}
fn rhs3(c: u32) -> vec3f { return vec3f(coef[c], coef[c + 1u], coef[c + 2u]); }

@compute @workgroup_size(${BLOCK})
fn deform(@builtin(workgroup_id) wg: vec3u, @builtin(local_invocation_index) lane: u32) {
  let i = wg.x * ${BLOCK}u + lane;
  if (i >= chunk.count) { return; }
  let n = frame.info.x;
  let mlen = frame.info.y;
  let w = frame.info.w;
  let at = wg.x * n * ${BLOCK}u + lane;
  var p = vec3f(0.0);
  if (frame.info.z == 0u) {
    var total = vec3f(0.0);
    for (var j0 = 0u; j0 < n; j0 += ${PARTIAL}u) {
      var s = vec3f(0.0);
      let j1 = min(j0 + ${PARTIAL}u, n);
      for (var j = j0; j < j1; j++) { s += rows[at + j * ${BLOCK}u] * rhs3(j * w); }
      total += s;
    }
    p = mat3x3f(frame.post0.xyz, frame.post1.xyz, frame.post2.xyz) * total;
  } else if (frame.info.z == 2u) {
    var cv = vec3f(0.0);
    var z = array<vec3f, 9>();
    for (var j0 = 0u; j0 < mlen; j0 += ${PARTIAL}u) {
      var sc = vec3f(0.0);
      var sz = array<vec3f, 9>();
      let j1 = min(j0 + ${PARTIAL}u, mlen);
      for (var j = j0; j < j1; j++) {
        let x = rows[at + j * ${BLOCK}u];
        let k = j * w;
        sc += x * rhs3(k + 3u);
        for (var q = 0u; q < 9u; q++) { sz[q] += x * rhs3(k + 6u + 3u * q); }
      }
      cv += sc;
      for (var q = 0u; q < 9u; q++) { z[q] += sz[q]; }
    }
    var f = vec3f(0.0);
    for (var j0 = mlen; j0 < n; j0 += ${PARTIAL}u) {
      var s = vec3f(0.0);
      let j1 = min(j0 + ${PARTIAL}u, n);
      for (var j = j0; j < j1; j++) { s += rows[at + j * ${BLOCK}u] * rhs3(j * w); }
      f += s;
    }
    // S = cay⁻¹(c): the rotation of the unit quaternion normalize(c, 1).
    let qn = normalize(vec4f(cv, 1.0));
    let qx = qn.x;
    let qy = qn.y;
    let qz = qn.z;
    let qw = qn.w;
    let S = mat3x3f(
      vec3f(1.0 - 2.0 * (qy * qy + qz * qz), 2.0 * (qx * qy + qw * qz), 2.0 * (qx * qz - qw * qy)),
      vec3f(2.0 * (qx * qy - qw * qz), 1.0 - 2.0 * (qx * qx + qz * qz), 2.0 * (qy * qz + qw * qx)),
      vec3f(2.0 * (qx * qz + qw * qy), 2.0 * (qy * qz - qw * qx), 1.0 - 2.0 * (qx * qx + qy * qy)),
    );
    var v = vec3f(0.0);
    for (var a = 0u; a < 3u; a++) {
      for (var b = 0u; b < 3u; b++) { v += S[b][a] * z[3u * a + b]; }
    }
    p = mat3x3f(frame.post0.xyz, frame.post1.xyz, frame.post2.xyz) * (S * (v + f));
  } else {
    var r = vec3f(0.0);
    var a = vec3f(0.0);
    var b = vec3f(0.0);
    var c = vec3f(0.0);
    for (var j0 = 0u; j0 < n; j0 += ${PARTIAL}u) {
      var sr = vec3f(0.0);
      var sa = vec3f(0.0);
      var sb = vec3f(0.0);
      var sc = vec3f(0.0);
      let j1 = min(j0 + ${PARTIAL}u, n);
      for (var j = j0; j < j1; j++) {
        let x = rows[at + j * ${BLOCK}u];
        let k = j * w;
        sr += x * rhs3(k);
        if (j < mlen) {
          sa += x * rhs3(k + 3u);
          sb += x * rhs3(k + 6u);
          sc += x * rhs3(k + 9u);
        }
      }
      r += sr;
      a += sa;
      b += sb;
      c += sc;
    }
    // M = [a b c] (columns); M⁻¹ r from the rows of the adjugate, as the CPU solve does when
    // |det M| > 1e-12 (else the right-hand side as it is).
    let bc = cross(b, c);
    let det = dot(a, bc);
    p = r;
    if (abs(det) > 1e-12) { p = vec3f(dot(bc, r), dot(cross(c, a), r), dot(cross(a, b), r)) / det; }
  }
  p += frame.center.xyz;
  let o = 3u * (chunk.base + i);
  positions[o] = p.x;
  positions[o + 1u] = p.y;
  positions[o + 2u] = p.z;
}
`;
}

function deform2(): string {
  return /* wgsl */ `${HEADER}
fn rhs2(c: u32) -> vec2f { return vec2f(coef[c], coef[c + 1u]); }

@compute @workgroup_size(${BLOCK})
fn deform(@builtin(workgroup_id) wg: vec3u, @builtin(local_invocation_index) lane: u32) {
  let i = wg.x * ${BLOCK}u + lane;
  if (i >= chunk.count) { return; }
  let n = frame.info.x;
  let mlen = frame.info.y;
  let w = frame.info.w;
  let at = wg.x * n * ${BLOCK}u + lane;
  var p = vec2f(0.0);
  if (frame.info.z == 0u) {
    var total = vec2f(0.0);
    for (var j0 = 0u; j0 < n; j0 += ${PARTIAL}u) {
      var s = vec2f(0.0);
      let j1 = min(j0 + ${PARTIAL}u, n);
      for (var j = j0; j < j1; j++) { s += rows[at + j * ${BLOCK}u] * rhs2(j * w); }
      total += s;
    }
    p = mat2x2f(frame.post0.xy, frame.post1.xy) * total;
  } else if (frame.info.z == 2u) {
    var t = 0.0;
    var z = array<vec2f, 4>();
    for (var j0 = 0u; j0 < mlen; j0 += ${PARTIAL}u) {
      var st = 0.0;
      var sz = array<vec2f, 4>();
      let j1 = min(j0 + ${PARTIAL}u, mlen);
      for (var j = j0; j < j1; j++) {
        let x = rows[at + j * ${BLOCK}u];
        let k = j * w;
        st += x * coef[k + 2u];
        for (var q = 0u; q < 4u; q++) { sz[q] += x * rhs2(k + 3u + 2u * q); }
      }
      t += st;
      for (var q = 0u; q < 4u; q++) { z[q] += sz[q]; }
    }
    var f = vec2f(0.0);
    for (var j0 = mlen; j0 < n; j0 += ${PARTIAL}u) {
      var s = vec2f(0.0);
      let j1 = min(j0 + ${PARTIAL}u, n);
      for (var j = j0; j < j1; j++) { s += rows[at + j * ${BLOCK}u] * rhs2(j * w); }
      f += s;
    }
    // S = cay⁻¹(t): the rotation by 2 atan t.
    let d = 1.0 + t * t;
    let c = (1.0 - t * t) / d;
    let sn = 2.0 * t / d;
    let S = mat2x2f(vec2f(c, sn), vec2f(-sn, c));
    var v = vec2f(0.0);
    for (var a = 0u; a < 2u; a++) {
      for (var b = 0u; b < 2u; b++) { v += S[b][a] * z[2u * a + b]; }
    }
    p = mat2x2f(frame.post0.xy, frame.post1.xy) * (S * (v + f));
  } else {
    var r = vec2f(0.0);
    var a = vec2f(0.0);
    var b = vec2f(0.0);
    for (var j0 = 0u; j0 < n; j0 += ${PARTIAL}u) {
      var sr = vec2f(0.0);
      var sa = vec2f(0.0);
      var sb = vec2f(0.0);
      let j1 = min(j0 + ${PARTIAL}u, n);
      for (var j = j0; j < j1; j++) {
        let x = rows[at + j * ${BLOCK}u];
        let k = j * w;
        sr += x * rhs2(k);
        if (j < mlen) {
          sa += x * rhs2(k + 2u);
          sb += x * rhs2(k + 4u);
        }
      }
      r += sr;
      a += sa;
      b += sb;
    }
    let det = a.x * b.y - b.x * a.y;
    p = r;
    if (abs(det) > 1e-12) { p = vec2f(b.y * r.x - b.x * r.y, a.x * r.y - a.y * r.x) / det; }
  }
  p += frame.center.xy;
  let o = 2u * (chunk.base + i);
  positions[o] = p.x;
  positions[o + 1u] = p.y;
}
`;
}

/** The step-7 shader for `dim` (entry point `deform`). */
export function deformShader(dim: 2 | 3): string {
  return dim === 3 ? deform3() : deform2();
}

/** Area-weighted vertex normals of a triangle mesh whose vertices are the deformed points
 * (entry point `vertexNormals`): the sum of the cross products of each vertex's faces, normalized
 * (zero for a vertex whose faces all collapsed), as three.js `computeVertexNormals` gives. */
export const NORMALS_SHADER = /* wgsl */ `
struct Mesh { count: u32, spare0: u32, spare1: u32, spare2: u32 };
@group(0) @binding(0) var<uniform> mesh: Mesh;
@group(0) @binding(1) var<storage, read> positions: array<f32>;
@group(0) @binding(2) var<storage, read> adjacencyStart: array<u32>;
@group(0) @binding(3) var<storage, read> adjacency: array<u32>;
@group(0) @binding(4) var<storage, read> triangles: array<u32>;
@group(0) @binding(5) var<storage, read_write> normals: array<f32>;

fn point(v: u32) -> vec3f { return vec3f(positions[3u * v], positions[3u * v + 1u], positions[3u * v + 2u]); }

@compute @workgroup_size(${BLOCK})
fn vertexNormals(@builtin(global_invocation_id) id: vec3u, @builtin(num_workgroups) groups: vec3u) {
  let v = id.y * groups.x * ${BLOCK}u + id.x;
  if (v >= mesh.count) { return; }
  var s = vec3f(0.0);
  for (var k = adjacencyStart[v]; k < adjacencyStart[v + 1u]; k++) {
    let f = 3u * adjacency[k];
    let a = point(triangles[f]);
    s += cross(point(triangles[f + 1u]) - a, point(triangles[f + 2u]) - a);
  }
  let l = length(s);
  var nrm = vec3f(0.0);
  if (l > 0.0) { nrm = s / l; }
  normals[3u * v] = nrm.x;
  normals[3u * v + 1u] = nrm.y;
  normals[3u * v + 2u] = nrm.z;
}
`;
