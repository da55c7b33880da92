#!/usr/bin/env python3
"""Independent reference for the point rotations (docs/math.md#point-rotations).

Reads input.txt (cages, deformed cages, points, parameters and each point's stored
Somigliana row, logical order) and writes cases.txt: the same cases without the rows, with
the expected deformed points. Written from the formulas of docs/math.md alone, with NumPy
and none of the project's code: the similarity fit by Umeyama's SVD (the engine uses Horn's
quaternion method in 3D), rotations as matrices (the engine uses quaternions), the
half-angle tangents of the blend taken from the unblended rotation, the vertex-coordinate
matrices T_i and the face terms K_k n_k recombined from the row, the double-layer
weights normalized by their computed sum, and the 3D tangential stretches from the
singular values of each face's gradient (the engine: ½√(‖F‖² + 2A/A⁰)), the stretch field
as one least-squares solve for its level and slope on the raw centroids (the engine: the
weighted mean, then the slope on centred and scaled centroids by a pseudo-inverse), its
bending share from the same solve with the Cayley components as further right-hand sides
(the engine: one fit per component) and the curl read off the gradient matrix, the force
and torque balance of the stretch increment as an SVD projection (the engine: a
pseudo-inverse of the constraints' Gram matrix). Run: python3 reference.py (numpy only).
"""
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def read_cases(path):
    cases = []
    with open(path) as f:
        for line in f:
            t = line.split()
            if not t or t[0].startswith('#'):
                continue
            if t[0] == 'case':
                cases.append({'name': t[1], 'dim': int(t[2]), 'nu': float(t[3]), 'blend': float(t[4]),
                              'bulging': t[5], 'sigma': float(t[6]), 'rows': []})
            elif t[0] == 'faces':
                cases[-1]['faces'] = np.array([int(x) for x in t[1:]]).reshape(-1, 3)
            elif t[0] == 'row':
                cases[-1]['rows'].append(np.array([float(x) for x in t[1:]]))
            else:
                cases[-1][t[0]] = np.array([float(x) for x in t[1:]])
    return cases


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def rot2(a):
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def balance(m, t, area):
    """m' = m − t·G⁺f, f = Σ A m t, G = Σ A t tᵀ (docs/math.md#step-6-equilibrium)."""
    f = (area[:, None] * m[:, None] * t).sum(0)
    g = (area[:, None, None] * t[:, :, None] * t[:, None, :]).sum(0)
    w, v = np.linalg.eigh(g)
    keep = np.abs(w) > 1e-12 * np.abs(w).max()
    gp = (v[:, keep] / w[keep]) @ v[:, keep].T
    return m - t @ (gp @ f)


def equilibrate(delta, normals, centroids, area):
    """The closest increment to delta in the area-weighted norm with zero net force
    Σ A δ n and zero net torque Σ A δ (c − c̄) × n (docs/math.md#point-rotations): the
    orthogonal projection, in the coordinates √A δ, off the span of the √A-scaled constraint
    columns, taken from their SVD (singular values below 1e-6 of the largest dropped)."""
    x = centroids - (area[:, None] * centroids).sum(0) / area.sum()
    if normals.shape[1] == 2:
        torque = (x[:, 0] * normals[:, 1] - x[:, 1] * normals[:, 0])[:, None]
    else:
        torque = np.cross(x, normals)
    c = np.sqrt(area)[:, None] * np.concatenate([normals, torque], 1)
    u, sv, _ = np.linalg.svd(c, full_matrices=False)
    u = u[:, sv > 1e-6 * sv.max()]
    z = np.sqrt(area) * delta
    return (z - u @ (u.T @ z)) / np.sqrt(area)


def stretch_field(lam, centroids, area):
    """The stretch linear in position, a + g·c, closest to the tangential stretches lam at the
    face centroids in the area-weighted least squares (docs/math.md#point-rotations).
    Returns its weighted mean over the faces and each face's variation from it, limited to
    the range of lam's own variations from their weighted mean."""
    design = np.concatenate([np.ones((len(lam), 1)), centroids], 1) * np.sqrt(area)[:, None]
    coef = np.linalg.lstsq(design, lam * np.sqrt(area), rcond=None)[0]
    fitted = coef[0] + centroids @ coef[1:]
    level = (area * fitted).sum() / area.sum()
    mean = (area * lam).sum() / area.sum()
    return mean, np.clip(fitted - level, (lam - mean).min(), (lam - mean).max())


def bending_share(lam, cay, centroids, area):
    """The share of the stretch field's variation that the rotations confirm as bending
    (docs/math.md#point-rotations): the rotation field linear in position fitted like the
    stretch field to the faces' Cayley vectors cay (relative to R; rows of 3, 2D: (0, 0, c)),
    ω ≈ 2c, the stretch gradient of bent fibres g_b = λ̄ ∇ × ω, and the least-squares factor
    g·g_b/|g|² of the stretch field's gradient g towards it, limited to [0, 1] (0 when g = 0).
    Here both fits in one least-squares solve with four right-hand sides on the raw
    centroids, and the curl from the gradient matrix H[l, k] = ∂_k c_l."""
    d = centroids.shape[1]
    design = np.concatenate([np.ones((len(lam), 1)), centroids], 1) * np.sqrt(area)[:, None]
    rhs = np.concatenate([lam[:, None], cay], 1) * np.sqrt(area)[:, None]
    coef = np.linalg.lstsq(design, rhs, rcond=None)[0]
    g = coef[1:, 0]
    H = np.zeros((3, 3))
    H[:, :d] = coef[1:, 1:].T
    curl = np.array([H[2, 1] - H[1, 2], H[0, 2] - H[2, 0], H[1, 0] - H[0, 1]])[:d]
    mean = (area * lam).sum() / area.sum()
    gg = g @ g
    return 0.0 if gg == 0 else float(np.clip(g @ (2 * mean * curl) / gg, 0, 1))


def magnitude(eta, lam, nu, d):
    return 2 * (eta + nu / (1 - 2 * nu) * (eta + (d - 1) * lam))


def deform2(c):
    v0 = c['cage'].reshape(-1, 2)
    v1 = c['deformed'].reshape(-1, 2)
    n, nu, beta, sigma = len(v0), c['nu'], c['blend'], c['sigma']
    a, b = v0 - v0.mean(0), v1 - v1.mean(0)
    dot = (a * b).sum()
    cross = (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]).sum()
    phi = math.atan2(cross, dot)
    s = math.hypot(dot, cross) / (a * a).sum()
    R = rot2(phi)
    reg = (s * (R @ (v0 - v0.mean(0)).T)).T + v1.mean(0)
    edges = [(k, (k + 1) % n) for k in range(n)]

    def normals(v):
        e = np.array([v[j] - v[i] for i, j in edges])
        return np.stack([e[:, 1], -e[:, 0]], 1) / np.linalg.norm(e, axis=1)[:, None]

    L0 = np.array([np.linalg.norm(v0[j] - v0[i]) for i, j in edges])
    n0 = normals(v0)

    def vnormals(v):
        out = np.zeros((n, 2))
        for k, (i, j) in enumerate(edges):
            e = v[j] - v[i]
            out[i] += L0[k] * np.array([e[1], -e[0]])
            out[j] += L0[k] * np.array([e[1], -e[0]])
        return out / np.linalg.norm(out, axis=1)[:, None]

    def angle(p, q):
        return math.atan2(p[0] * q[1] - p[1] * q[0], p @ q)

    vn0, vn1 = vnormals(v0), vnormals(v1)
    # Cayley coordinate of each blended vertex rotation relative to R: β tan(Δ/2).
    cv = np.array([beta * math.tan(wrap(angle(vn0[i], vn1[i]) - phi) / 2) for i in range(n)])
    # Normal stretches of the global variant (β = 0): s with the bulging factor; tangential
    # stretches of the pose at β: β L/L⁰ + (1 − β) s, and their stretch field. Magnitudes:
    # the global variant's, balanced along t = R n⁰, plus the increment of the stretch
    # field (its variation added to η̄, its mean for λ), equilibrated.
    lam = np.full(n, s)
    L1 = np.array([np.linalg.norm(v1[j] - v1[i]) for i, j in edges])
    lam_t = beta * L1 / L0 + (1 - beta) * s
    if c['bulging'] == 'none' or sigma == 0:
        eta = lam.copy()
    elif c['bulging'] == 'solid-angle':
        th = np.array([angle(vn1[i], vn1[j]) - angle(vn0[i], vn0[j]) for i, j in edges])
        eta = lam * np.exp(sigma ** 2 * th / (2 * math.pi))
    else:
        def area(p):
            return 0.5 * sum(p[k][0] * p[(k + 1) % len(p)][1] - p[(k + 1) % len(p)][0] * p[k][1] for k in range(len(p)))
        a_reg = s * s * area(v0)
        sw = np.array([area([v1[i], v1[j], reg[j], reg[i]]) for i, j in edges])
        eta = lam * np.exp(sigma ** 2 * sw / a_reg)
    t = (R @ n0.T).T
    mids = 0.5 * (v0 + np.roll(v0, -1, 0))
    mean, var = stretch_field(lam_t, mids, L0)
    # Cayley coordinates of the blended edge rotations relative to R: β tan(Δ/2).
    n1 = normals(v1)
    ce = np.array([[0, 0, beta * math.tan(wrap(angle(n0[k], n1[k]) - phi) / 2)] for k in range(n)])
    var = var * bending_share(lam_t, ce, mids, L0)
    delta = magnitude(eta + var, np.full(n, mean), nu, 2) - magnitude(eta, lam, nu, 2)
    mbar = balance(magnitude(eta, lam, nu, 2), t, L0) + equilibrate(delta, n0, mids, L0)
    c1 = (1 - 2 * nu) / (4 * math.pi * (1 - nu))
    c2 = 2 / (4 * math.pi * (1 - nu))
    J = np.array([[0.0, -1.0], [1.0, 0.0]])
    out = []
    for row in c['rows']:
        vert, face = row[:4 * n].reshape(n, 4), row[4 * n:].reshape(n, 3)
        q = vert[:, 0] + vert[:, 1]
        P = rot2(phi + 2 * math.atan((q * cv).sum() / q.sum()))
        x = np.zeros(2)
        for i in range(n):
            Qm = np.array([[vert[i, 0], vert[i, 2]], [vert[i, 2], vert[i, 1]]])
            T = c1 * (q[i] * np.eye(2) + vert[i, 3] * J) + c2 * Qm
            x += T @ (P.T @ v1[i])
        for k in range(n):
            kn = (-(3 - 4 * nu) * face[k, 0] * n0[k] + face[k, 1:]) / (8 * math.pi * (1 - nu))
            x += mbar[k] * kn
        out.append(P @ x)
    return np.array(out)


def quat_of(m):
    """Unit quaternion (w, x, y, z), w ≥ 0, of a rotation matrix (Shepperd's method)."""
    tr = np.trace(m)
    cands = [1 + tr, 1 + 2 * m[0, 0] - tr, 1 + 2 * m[1, 1] - tr, 1 + 2 * m[2, 2] - tr]
    k = int(np.argmax(cands))
    r = math.sqrt(cands[k]) / 2
    if k == 0:
        q = [r, (m[2, 1] - m[1, 2]) / (4 * r), (m[0, 2] - m[2, 0]) / (4 * r), (m[1, 0] - m[0, 1]) / (4 * r)]
    elif k == 1:
        q = [(m[2, 1] - m[1, 2]) / (4 * r), r, (m[0, 1] + m[1, 0]) / (4 * r), (m[0, 2] + m[2, 0]) / (4 * r)]
    elif k == 2:
        q = [(m[0, 2] - m[2, 0]) / (4 * r), (m[0, 1] + m[1, 0]) / (4 * r), r, (m[1, 2] + m[2, 1]) / (4 * r)]
    else:
        q = [(m[1, 0] - m[0, 1]) / (4 * r), (m[0, 2] + m[2, 0]) / (4 * r), (m[1, 2] + m[2, 1]) / (4 * r), r]
    q = np.array(q) / np.linalg.norm(q)
    return -q if q[0] < 0 else q


def mat_of(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def deform3(c):
    v0 = c['cage'].reshape(-1, 3)
    v1 = c['deformed'].reshape(-1, 3)
    F = c['faces']
    nv, nu, beta, sigma = len(v0), c['nu'], c['blend'], c['sigma']
    a, b = v0 - v0.mean(0), v1 - v1.mean(0)
    C = b.T @ a
    U, S, Vt = np.linalg.svd(C)
    D = np.diag([1, 1, np.sign(np.linalg.det(U @ Vt))])
    R = U @ D @ Vt
    s = np.trace(D @ np.diag(S)) / (a * a).sum()

    def cross_of(v):
        return np.cross(v[F[:, 1]] - v[F[:, 0]], v[F[:, 2]] - v[F[:, 0]])

    cr0 = cross_of(v0)
    A0 = np.linalg.norm(cr0, axis=1) / 2
    n0 = cr0 / (2 * A0[:, None])

    def frame(p, q, r):
        e1 = (q - p) / np.linalg.norm(q - p)
        e3 = np.cross(q - p, r - p)
        e3 /= np.linalg.norm(e3)
        return np.stack([e1, np.cross(e3, e1), e3], 1)

    # Cayley vectors of the blended face rotations relative to R, area-averaged per vertex.
    acc = np.zeros((nv, 3))
    wsum = np.zeros(nv)
    cf = np.zeros((len(F), 3))
    for k, (i, j, l) in enumerate(F):
        local = frame(v1[i], v1[j], v1[l]) @ frame(v0[i], v0[j], v0[l]).T
        w, x, y, z = quat_of(R.T @ local)
        ck = beta * np.array([x, y, z]) / max(w, 1e-9)
        cf[k] = ck
        for m in (i, j, l):
            acc[m] += A0[k] * ck
            wsum[m] += A0[k]
    cv = acc / wsum[:, None]
    # Tangential stretches at β: the mean of the singular values of the face's intrinsic
    # gradient (deformed edges over the rest edges in the rest face's own 2D frame).
    lam_t = np.zeros(len(F))
    for k, (i, j, l) in enumerate(F):
        fr = frame(v0[i], v0[j], v0[l])
        rest2 = fr[:, :2].T @ np.stack([v0[j] - v0[i], v0[l] - v0[i]], 1)
        grad = np.stack([v1[j] - v1[i], v1[l] - v1[i]], 1) @ np.linalg.inv(rest2)
        lam_t[k] = beta * np.linalg.svd(grad, compute_uv=False).sum() / 2 + (1 - beta) * s
    lam = np.full(len(F), s)
    if c['bulging'] == 'none' or sigma == 0:
        eta = lam.copy()
    elif c['bulging'] == 'solid-angle':
        def vnormals(v):
            cr = cross_of(v)
            out = np.zeros((nv, 3))
            for k, f in enumerate(F):
                for m in f:
                    out[m] += A0[k] * cr[k]
            return out / np.linalg.norm(out, axis=1)[:, None]

        def omega(nn):
            p, q, r = nn[F[:, 0]], nn[F[:, 1]], nn[F[:, 2]]
            return 2 * np.arctan2((p * np.cross(q, r)).sum(1), 1 + (p * q).sum(1) + (q * r).sum(1) + (r * p).sum(1))

        eta = lam * np.exp(sigma ** 2 * (omega(vnormals(v1)) - omega(vnormals(v0))) / (4 * math.pi))
    else:
        raise SystemExit(f"{c['name']}: bulging {c['bulging']} is not implemented by this reference")
    t = (R @ n0.T).T
    mean, var = stretch_field(lam_t, v0[F].mean(1), A0)
    var = var * bending_share(lam_t, cf, v0[F].mean(1), A0)
    delta = magnitude(eta + var, np.full(len(F), mean), nu, 3) - magnitude(eta, lam, nu, 3)
    mbar = balance(magnitude(eta, lam, nu, 3), t, A0) + equilibrate(delta, n0, v0[F].mean(1), A0)
    c1 = (1 - 2 * nu) / (8 * math.pi * (1 - nu))
    c2 = 3 / (8 * math.pi * (1 - nu))
    out = []
    for row in c['rows']:
        vert, face = row[:9 * nv].reshape(nv, 9), row[9 * nv:].reshape(len(F), 4)
        q = vert[:, 0] + vert[:, 1] + vert[:, 2]
        cbar = (q[:, None] * cv).sum(0) / q.sum()
        P = R @ mat_of(np.array([1.0, *cbar]))
        x = np.zeros(3)
        for i in range(nv):
            qxx, qyy, qzz, qxy, qxz, qyz, wx, wy, wz = vert[i]
            Qm = np.array([[qxx, qxy, qxz], [qxy, qyy, qyz], [qxz, qyz, qzz]])
            W = np.array([[0, -wz, wy], [wz, 0, -wx], [-wy, wx, 0]])
            T = c1 * (q[i] * np.eye(3) + W) + c2 * Qm
            x += T @ (P.T @ v1[i])
        for k in range(len(F)):
            kn = ((3 - 4 * nu) * face[k, 0] * n0[k] + face[k, 1:]) / (16 * math.pi * (1 - nu))
            x += mbar[k] * kn
        out.append(P @ x)
    return np.array(out)


def main():
    cases = read_cases(os.path.join(HERE, 'input.txt'))
    num = lambda xs: ' '.join(repr(float(x)) for x in np.ravel(xs))
    lines = ['# Point-rotation golden cases (README.md): expected points from reference.py; do not edit.',
             '# case NAME DIM NU BLEND BULGING SIGMA, then cage, faces (3D), deformed, points, expected.']
    for c in cases:
        x = deform2(c) if c['dim'] == 2 else deform3(c)
        lines.append(f"case {c['name']} {c['dim']} {c['nu']!r} {c['blend']!r} {c['bulging']} {c['sigma']!r}")
        lines.append('cage ' + num(c['cage']))
        if c['dim'] == 3:
            lines.append('faces ' + ' '.join(str(int(i)) for i in np.ravel(c['faces'])))
        lines.append('deformed ' + num(c['deformed']))
        lines.append('points ' + num(c['points']))
        lines.append('expected ' + num(x))
        print(f"{c['name']}: {len(x)} points, largest move {np.abs(x - c['points'].reshape(x.shape)).max():.3f}", file=sys.stderr)
    with open(os.path.join(HERE, 'cases.txt'), 'w') as f:
        f.write('\n'.join(lines) + '\n')


if __name__ == '__main__':
    main()
