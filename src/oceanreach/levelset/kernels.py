"""Compiled level-set kernels (Numba).

Every kernel works on *padded* arrays: a frame of ``GHOST`` cells surrounds the grid, and land
and ghost cells hold ``LAND_VALUE`` (a huge positive level-set value: never reached). The work is
done only on the narrow band, given as *spans*: rows ``spans[k] = (J, I0, I1)`` meaning padded
cells ``(J, I0) … (J, I1 - 1)``; spans hold water cells only. Inside a span the kernels read
row views with an unsigned column index (``I ≥ GHOST``, so ``I − 3`` never wraps): the loops
then vectorise.

Each operator kernel performs one Runge–Kutta stage in Shu–Osher form,

    out = a * base + b * (src - h * L(src)),

so that forward Euler (a = 0, b = 1) and the SSP Runge–Kutta methods share one kernel.

Each scheme is one stencil function of the values along the two axes, called by two loops: one
over the band's spans, which reads the neighbours as they are, and one over the band's *wall
cells* (:mod:`oceanreach.levelset.walls`), whose stencil meets the coast or the domain's edge:
there the neighbours beyond the first closed face are continued linearly from the cell's own side
(one-sided differences up to the coast; nothing is read across it). The span loop computes the
wall cells too, from whatever lies beyond the coast, and the wall loop then overwrites them.

No fast-math flags: with reassociation or contraction the compiled result would depend on how a
function was inlined and cached, and the same solve would not give the same bits every time.
"""

from __future__ import annotations

import numba as nb
import numpy as np

GHOST = 3
LAND_VALUE = 1.0e30
#: Values above this are land or ghost cells.
LAND_THRESHOLD = 1.0e29

#: unsigned column offsets: with an unsigned column index Numba emits no wraparound test for
#: negative indices, so the loops along a row stream contiguously and vectorise
_U1 = np.uint64(1)
_U2 = np.uint64(2)
_U3 = np.uint64(3)

#: compiler flags of every kernel: none (see the module's notes)
FASTMATH = False
_jit = nb.njit(cache=True, fastmath=FASTMATH, nogil=True)
# stencil helpers are inlined into the loops that call them (Numba's own inlining): LLVM leaves
# a call to a helper as large as WENO5's, and a loop with a call does not vectorise
_ijit = nb.njit(cache=True, fastmath=FASTMATH, nogil=True, inline="always")
# the band kernels spread their spans over the cores (rows are independent)
_pjit = nb.njit(cache=True, fastmath=FASTMATH, nogil=True, parallel=True)


@_ijit
def _wall(v, inner):
    # a land/ghost neighbour is replaced by the stencil's inner value (zero gradient: used only
    # inside moving obstacles, whose cells keep the obstacle's own rule)
    return inner if v > LAND_THRESHOLD else v


@_ijit
def _minmod(a, b):
    # the argument of least magnitude if both have one sign, else 0 (branch-free, so that the
    # loops calling it vectorise)
    m = a if abs(a) < abs(b) else b
    return m if a * b > 0.0 else 0.0


@_ijit
def _mc(a, b):
    # monotonised-central limiter: minmod(2a, 2b, (a + b)/2), branch-free
    c = 0.5 * (a + b)
    return max(min(2.0 * a, 2.0 * b, c), 0.0) + min(max(2.0 * a, 2.0 * b, c), 0.0)


# --------------------------------------------------------------------------- wall stencils
@_ijit
def _side(c, a1, a2, a3, n, slope_in, theta, h):
    """The three values on one side of c with only the first ``n`` usable: the others continue
    the line through the last two usable values (through c and ``slope_in`` when none is), and
    are at least their depth beyond the coast, ``(k − n − θ) h`` for the k-th (the coast lies
    ``θ h`` beyond the last usable centre).

    The front never comes from beyond the coast, so what lies there is at least that far from
    it. Without the floor a front running along a coast tilts towards it and the tilt grows (the
    cell next to the coast, taking its slope from the far side, runs ahead ever faster); a floor
    of the cell's own value instead (a mirror) would hold the front at a right angle to the coast
    and let a current leaving the coast carry nothing across, so that the front would run along
    at ``F + V_t``. Where the front is further off the continued line stands: a front that
    leaves the coast (behind a headland, or in a current pushing onto the coast) keeps its
    slope."""
    if n >= 3:
        return a1, a2, a3
    if n == 2:
        return a1, a2, max(a2 + (a2 - a1), (1.0 - theta) * h)
    if n == 1:
        d = a1 - c
        return a1, max(a1 + d, (1.0 - theta) * h), max(a1 + 2.0 * d, (2.0 - theta) * h)
    return (max(c + slope_in, (1.0 - theta) * h), max(c + 2.0 * slope_in, (2.0 - theta) * h),
            max(c + 3.0 * slope_in, (3.0 - theta) * h))


@_ijit
def _axis(m3, m2, m1, c, p1, p2, p3, nm, np_, tm, tp, h):
    """The seven values along an axis through c, with ``nm`` usable on the minus side and
    ``np_`` on the plus side, the coast ``tm h`` and ``tp h`` beyond the last usable centres; the
    others continued from the cell's own side (see :func:`_side`), or all equal to c across a
    channel one cell wide (closed on both sides: no slope across it can be told)."""
    if nm == 0 and np_ == 0:
        return c, c, c, c, c, c
    sm = (c - p1) if np_ > 0 else 0.0  # step of the line continued to the minus side
    sp = (c - m1) if nm > 0 else 0.0
    m1, m2, m3 = _side(c, m1, m2, m3, nm, sm, tm, h)
    p1, p2, p3 = _side(c, p1, p2, p3, np_, sp, tp, h)
    return m3, m2, m1, p1, p2, p3


@_ijit
def _codes(code):
    # the usable neighbours (west, east, south, north) packed by walls.reach_codes
    return code & 3, (code >> 2) & 3, (code >> 4) & 3, (code >> 6) & 3


@_ijit
def _wall_row(src, J, I, code, frac, dx, dy):
    # the 7 + 7 stencil values of wall cell (J, I) along x and y, the missing ones extrapolated
    # and floored (``frac``: walls.wall_fractions, the coast's place beyond each closed face)
    nw, ne, ns, nn = _codes(code)
    r = src[J]
    c = r[I]
    w3, w2, w1, e1, e2, e3 = _axis(r[I - 3], r[I - 2], r[I - 1], c, r[I + 1], r[I + 2], r[I + 3],
                                   nw, ne, frac[0, J, I - nw], frac[1, J, I + ne], dx)
    s3, s2, s1, n1, n2, n3 = _axis(src[J - 3, I], src[J - 2, I], src[J - 1, I], c, src[J + 1, I],
                                   src[J + 2, I], src[J + 3, I], ns, nn, frac[2, J - ns, I],
                                   frac[3, J + nn, I], dy)
    return c, w3, w2, w1, e1, e2, e3, s3, s2, s1, n1, n2, n3


@_ijit
def _channel_speed(speed, code, J, I, uf, vf):
    # the normal speed of a cell between closed faces on both sides of an axis (a channel one
    # cell wide): a vehicle that keeps its place across the channel against the current's
    # component V_n across it moves along at √(F² − V_n²) through the water
    nw, ne, ns, nn = _codes(code)
    f2 = speed * speed
    if nw == 0 and ne == 0:
        un = 0.5 * (uf[J, I] + uf[J, I + 1])
        f2 -= un * un
    if ns == 0 and nn == 0:
        vn = 0.5 * (vf[J, I] + vf[J + 1, I])
        f2 -= vn * vn
    return np.sqrt(f2) if f2 > 0.0 else 0.0


# --------------------------------------------------------------------------- normal motion
@_ijit
def _godunov(dm, dp):
    # Osher–Sethian upwind squared derivative for an outward-moving front (F >= 0)
    m = dm if dm > 0.0 else 0.0
    p = dp if dp < 0.0 else 0.0
    return m * m + p * p


@_ijit
def _grad_godunov1(c, w1, e1, s1, n1, idx, idy):
    return _godunov((c - w1) * idx, (e1 - c) * idx) + _godunov((c - s1) * idy, (n1 - c) * idy)


@_ijit
def _eno2_pair(m2, m1, c, p1, p2, inv):
    # second-order ENO one-sided derivatives (D⁻, D⁺) from five values along one axis
    dmm = c - 2.0 * m1 + m2
    d00 = p1 - 2.0 * c + m1
    dpp = p2 - 2.0 * p1 + c
    dm = (c - m1 + 0.5 * _minmod(dmm, d00)) * inv
    dp = (p1 - c - 0.5 * _minmod(d00, dpp)) * inv
    return dm, dp


@_ijit
def _grad_eno2(c, w2, w1, e1, e2, s2, s1, n1, n2, idx, idy):
    dxm, dxp = _eno2_pair(w2, w1, c, e1, e2, idx)
    dym, dyp = _eno2_pair(s2, s1, c, n1, n2, idy)
    return _godunov(dxm, dxp) + _godunov(dym, dyp)


@_ijit
def _weno5(v1, v2, v3, v4, v5):
    # Jiang–Shu WENO5 reconstruction of a derivative from five consecutive differences; the
    # weights d_k / (ε + β_k)² are taken times Π (ε + β_k)², which leaves one division
    t1 = v1 - 2.0 * v2 + v3
    t2 = v2 - 2.0 * v3 + v4
    t3 = v3 - 2.0 * v4 + v5
    r1 = v1 - 4.0 * v2 + 3.0 * v3
    r2 = v2 - v4
    r3 = 3.0 * v3 - 4.0 * v4 + v5
    eps = 1e-6 * max(max(max(v1 * v1, v2 * v2), max(v3 * v3, v4 * v4)), v5 * v5) + 1e-99
    e1 = 13.0 / 12.0 * t1 * t1 + 0.25 * r1 * r1 + eps
    e2 = 13.0 / 12.0 * t2 * t2 + 0.25 * r2 * r2 + eps
    e3 = 13.0 / 12.0 * t3 * t3 + 0.25 * r3 * r3 + eps
    q1 = e1 * e1
    q2 = e2 * e2
    q3 = e3 * e3
    a1 = 0.1 * q2 * q3
    a2 = 0.6 * q1 * q3
    a3 = 0.3 * q1 * q2
    p1 = v1 / 3.0 - 7.0 / 6.0 * v2 + 11.0 / 6.0 * v3
    p2 = -v2 / 6.0 + 5.0 / 6.0 * v3 + v4 / 3.0
    p3 = v3 / 3.0 + 5.0 / 6.0 * v4 - v5 / 6.0
    den = a1 + a2 + a3
    # (the products underflow only where every difference is below ~1e-50: p2 then)
    return (a1 * p1 + a2 * p2 + a3 * p3) / den if den > 0.0 else p2


@_ijit
def _weno5_pair(m3, m2, m1, c, p1, p2, p3, inv):
    d1 = (m2 - m3) * inv
    d2 = (m1 - m2) * inv
    d3 = (c - m1) * inv
    d4 = (p1 - c) * inv
    d5 = (p2 - p1) * inv
    d6 = (p3 - p2) * inv
    return _weno5(d1, d2, d3, d4, d5), _weno5(d6, d5, d4, d3, d2)


@_ijit
def _grad_weno5(c, w3, w2, w1, e1, e2, e3, s3, s2, s1, n1, n2, n3, idx, idy):
    dxm, dxp = _weno5_pair(w3, w2, w1, c, e1, e2, e3, idx)
    dym, dyp = _weno5_pair(s3, s2, s1, c, n1, n2, n3, idy)
    return _godunov(dxm, dxp) + _godunov(dym, dyp)


@_pjit
def normal_godunov1(src, base, out, spans, h, speed, idx, idy, a, b):
    """First-order Godunov stage for ``φ_t + F|∇φ| = 0`` on the band's spans."""
    for k in nb.prange(spans.shape[0]):
        J = spans[k, 0]
        r, rs1, rn1 = src[J], src[J - 1], src[J + 1]
        o, r0 = out[J], base[J]
        for I in range(np.uint64(spans[k, 1]), np.uint64(spans[k, 2])):
            c = r[I]
            g2 = _grad_godunov1(c, r[I - _U1], r[I + _U1], rs1[I], rn1[I], idx, idy)
            o[I] = a * r0[I] + b * (c - h * speed * np.sqrt(g2))


@_pjit
def normal_eno2(src, base, out, spans, h, speed, idx, idy, a, b):
    """Second-order ENO stage for ``φ_t + F|∇φ| = 0`` on the band's spans."""
    for k in nb.prange(spans.shape[0]):
        J = spans[k, 0]
        r, rs1, rs2, rn1, rn2 = src[J], src[J - 1], src[J - 2], src[J + 1], src[J + 2]
        o, r0 = out[J], base[J]
        for I in range(np.uint64(spans[k, 1]), np.uint64(spans[k, 2])):
            c = r[I]
            g2 = _grad_eno2(c, r[I - _U2], r[I - _U1], r[I + _U1], r[I + _U2], rs2[I], rs1[I],
                            rn1[I], rn2[I], idx, idy)
            o[I] = a * r0[I] + b * (c - h * speed * np.sqrt(g2))


@_pjit
def normal_weno5(src, base, out, spans, h, speed, idx, idy, a, b):
    """Fifth-order WENO stage for ``φ_t + F|∇φ| = 0`` on the band's spans."""
    for k in nb.prange(spans.shape[0]):
        J = spans[k, 0]
        r, rs1, rs2, rs3 = src[J], src[J - 1], src[J - 2], src[J - 3]
        rn1, rn2, rn3 = src[J + 1], src[J + 2], src[J + 3]
        o, r0 = out[J], base[J]
        for I in range(np.uint64(spans[k, 1]), np.uint64(spans[k, 2])):
            c = r[I]
            g2 = _grad_weno5(c, r[I - _U3], r[I - _U2], r[I - _U1], r[I + _U1], r[I + _U2],
                             r[I + _U3], rs3[I], rs2[I], rs1[I], rn1[I], rn2[I], rn3[I], idx, idy)
            o[I] = a * r0[I] + b * (c - h * speed * np.sqrt(g2))


@_jit
def normal_wall(kind, src, base, out, cells, codes, frac, h, speed, idx, idy, a, b, uf, vf):
    """The normal-motion stage of scheme ``kind`` (1, 2, 5) on the band's wall cells, their
    neighbours beyond the coast extrapolated (see the module's notes)."""
    dx = 1.0 / idx
    dy = 1.0 / idy
    for m in range(cells.shape[0]):
        J = cells[m, 0]
        I = cells[m, 1]
        code = codes[m]
        c, w3, w2, w1, e1, e2, e3, s3, s2, s1, n1, n2, n3 = _wall_row(src, J, I, code, frac, dx, dy)
        if kind == 1:
            g2 = _grad_godunov1(c, w1, e1, s1, n1, idx, idy)
        elif kind == 2:
            g2 = _grad_eno2(c, w2, w1, e1, e2, s2, s1, n1, n2, idx, idy)
        else:
            g2 = _grad_weno5(c, w3, w2, w1, e1, e2, e3, s3, s2, s1, n1, n2, n3, idx, idy)
        f = _channel_speed(speed, code, J, I, uf, vf)
        out[J, I] = a * base[J, I] + b * (c - h * f * np.sqrt(g2))


# --------------------------------------------------------------------------- advection
@_ijit
def _face(vel, m2, m1, p1, p2):
    # MC-limited upwind value at the face between m1 and p1 for a face velocity vel
    up = m1 + 0.5 * _mc(m1 - m2, p1 - m1)
    down = p1 - 0.5 * _mc(p1 - m1, p2 - p1)
    return up if vel >= 0.0 else down


@_ijit
def _rate_mc(c, w2, w1, e1, e2, s2, s1, n1, n2, ue, uw, vn, vs, idx, idy):
    # (u_e (φ_e − φ) − u_w (φ_w − φ)) / dx + (v_n (φ_n − φ) − v_s (φ_s − φ)) / dy, MC faces
    rate = (ue * (_face(ue, w1, c, e1, e2) - c) - uw * (_face(uw, w2, w1, c, e1) - c)) * idx
    rate += (vn * (_face(vn, s1, c, n1, n2) - c) - vs * (_face(vs, s2, s1, c, n1) - c)) * idy
    return rate


@_pjit
def advect_mc(src, base, out, spans, h, uf, vf, idx, idy, a, b):
    """TVD (MC limiter) stage for ``φ_t + V·∇φ = 0`` with face-centred velocities.

    ``uf[J, I]`` is u on the west face of padded cell (J, I), ``vf[J, I]`` v on its south face.
    The rate is ``(u_e (φ_e − φ) − u_w (φ_w − φ)) / dx + (v_n (φ_n − φ) − v_s (φ_s − φ)) / dy``,
    the upwind finite-volume form of ``V·∇φ`` that is exact for linear φ and any V.
    """
    for k in nb.prange(spans.shape[0]):
        J = spans[k, 0]
        r, rs1, rs2, rn1, rn2 = src[J], src[J - 1], src[J - 2], src[J + 1], src[J + 2]
        o, r0 = out[J], base[J]
        ur, vr, vrn = uf[J], vf[J], vf[J + 1]
        for I in range(np.uint64(spans[k, 1]), np.uint64(spans[k, 2])):
            c = r[I]
            rate = _rate_mc(c, r[I - _U2], r[I - _U1], r[I + _U1], r[I + _U2], rs2[I], rs1[I],
                            rn1[I], rn2[I], ur[I + _U1], ur[I], vrn[I], vr[I], idx, idy)
            o[I] = a * r0[I] + b * (c - h * rate)


@_jit
def advect_wall(src, base, out, cells, codes, frac, h, uf, vf, idx, idy, a, b):
    """The advection stage of :func:`advect_mc` on the band's wall cells, with the current on
    all four faces (a closed face too: the current there is the one a vehicle at the coast
    meets) and the neighbours beyond the coast extrapolated and floored: a current that leaves
    the coast carries in what lies beyond it, never nearer to the front than the coast is."""
    dx = 1.0 / idx
    dy = 1.0 / idy
    for m in range(cells.shape[0]):
        J = cells[m, 0]
        I = cells[m, 1]
        c, _, w2, w1, e1, e2, _, _, s2, s1, n1, n2, _ = _wall_row(src, J, I, codes[m], frac, dx, dy)
        rate = _rate_mc(c, w2, w1, e1, e2, s2, s1, n1, n2, uf[J, I + 1], uf[J, I], vf[J + 1, I],
                        vf[J, I], idx, idy)
        out[J, I] = a * base[J, I] + b * (c - h * rate)


@_jit
def _combine(out, stack, J, slots, w, m, I0, I1):
    # out[I] = Σ_q w[q] stack[slots[q]][J, I] for I0 <= I < I1, one contiguous stream per slot
    I0 = np.uint64(I0)
    I1 = np.uint64(I1)
    if m == 1:
        a = stack[slots[0]][J]
        w0 = w[0]
        for I in range(I0, I1):
            out[I] = w0 * a[I]
    elif m == 2:
        a = stack[slots[0]][J]
        b = stack[slots[1]][J]
        w0, w1 = w[0], w[1]
        for I in range(I0, I1):
            out[I] = w0 * a[I] + w1 * b[I]
    else:
        a = stack[slots[0]][J]
        b = stack[slots[1]][J]
        c = stack[slots[2]][J]
        d = stack[slots[3]][J]
        w0, w1, w2, w3 = w[0], w[1], w[2], w[3]
        for I in range(I0, I1):
            out[I] = w0 * a[I] + w1 * b[I] + w2 * c[I] + w3 * d[I]


@_pjit
def interpolate_faces(stack_u, stack_v, slots, weights, uf, vf, spans):
    """``uf, vf = Σ_q weights[q] · stack[slots[q]]`` on the faces of the band cells (time
    interpolation between knot snapshots; ``stack[q]`` is one snapshot, 1, 2 or 4 are used).

    Two spans of one row never share a face; a north face of one row may be the south face of
    a span of the next row, and both write the same value to it."""
    m = slots.shape[0]
    for k in nb.prange(spans.shape[0]):
        J = spans[k, 0]
        I0 = spans[k, 1]
        I1 = spans[k, 2]
        _combine(uf[J], stack_u, J, slots, weights, m, I0, I1 + 1)
        _combine(vf[J], stack_v, J, slots, weights, m, I0, I1)
        _combine(vf[J + 1], stack_v, J + 1, slots, weights, m, I0, I1)


# --------------------------------------------------------------------------- bookkeeping
@_pjit
def record_arrival(prev, mid, ahead, theta, arrival, spans, t, dt):
    """The level set at ``t + dt``, ``prev ← mid + θ (ahead − mid)``, and the first time each
    band cell's φ becomes ≤ 0, linear in time inside the step.

    ``mid`` is the state after the advection substep and ``ahead`` the state a normal substep
    of ``dt/2 + dt_next/2`` later; the state at ``t + dt`` lies ``θ = dt / (dt + dt_next)`` of
    the way (normal motion changes φ linearly in time where φ is a distance). ``prev`` holds the
    state at ``t`` on entry. ``arrival`` is unpadded (ny, nx), NaN where not reached yet.
    """
    ug = np.uint64(GHOST)
    for k in nb.prange(spans.shape[0]):
        J = spans[k, 0]
        pr, mr, ar, tr = prev[J], mid[J], ahead[J], arrival[J - GHOST]
        for I in range(np.uint64(spans[k, 1]), np.uint64(spans[k, 2])):
            p0 = pr[I]
            p1 = mr[I] + theta * (ar[I] - mr[I])
            pr[I] = p1
            if p1 <= 0.0 and np.isnan(tr[I - ug]):
                frac = p0 / (p0 - p1) if p0 > 0.0 else 0.0
                tr[I - ug] = t + dt * frac


@_jit
def min_abs_at(phi, cells):
    """``min |φ|`` over a list of padded cells ``cells[k] = (J, I)``."""
    m = np.inf
    for k in range(cells.shape[0]):
        v = abs(phi[cells[k, 0], cells[k, 1]])
        if v < m:
            m = v
    return m


@_jit
def bilinear_padded(phi, x, y, x0, y0, dx, dy, nx, ny, usable):
    """Bilinear value of a padded cell-centred field at a point (clamped to the centres), from
    the corners ``usable[q]`` says lie on the point's side of the coast (q = 00, 10, 01, 11) and
    are not land."""
    fx = (x - x0) / dx - 0.5
    fy = (y - y0) / dy - 0.5
    fx = min(max(fx, 0.0), nx - 1.0)
    fy = min(max(fy, 0.0), ny - 1.0)
    i = min(int(fx), nx - 2)
    j = min(int(fy), ny - 2)
    tx = fx - i
    ty = fy - j
    g = GHOST
    v00 = phi[j + g, i + g]
    v10 = phi[j + g, i + 1 + g]
    v01 = phi[j + 1 + g, i + g]
    v11 = phi[j + 1 + g, i + 1 + g]
    # a corner across the coast carries no information: weight the usable water corners only
    w00 = (1 - tx) * (1 - ty) * (usable[0] and v00 < LAND_THRESHOLD)
    w10 = tx * (1 - ty) * (usable[1] and v10 < LAND_THRESHOLD)
    w01 = (1 - tx) * ty * (usable[2] and v01 < LAND_THRESHOLD)
    w11 = tx * ty * (usable[3] and v11 < LAND_THRESHOLD)
    wsum = w00 + w10 + w01 + w11
    if wsum <= 0.0:
        return LAND_VALUE
    acc = 0.0
    if w00 > 0:
        acc += w00 * v00
    if w10 > 0:
        acc += w10 * v10
    if w01 > 0:
        acc += w01 * v01
    if w11 > 0:
        acc += w11 * v11
    return acc / wsum
