"""The narrow band (Adalsteinsson & Sethian 1995) and its reinitialisation.

The band is the set of water cells within a distance ``width`` of the front. Inside it the
level-set function is kept close to a signed distance; outside it holds ``±width`` (sign: reached
or not). When the front nears the band's edge, the band is rebuilt around the front's current
position: the zero level is cut into segments by marching squares on the cell centres (each
crossing placed by a quadratic along its grid line), the cells at the corners of crossed blocks
keep their values (the front does not move), every other cell within ``width`` of the front
gets its distance to the arc through each segment (the chord's distance corrected by the local
curvature), and the spans are recomputed. Without the two corrections a rebuild would delay a
convex front by O(h²), an O(h) error over the O(1/h) rebuilds of a solve. The cost is
proportional to the length of the front times ``width``, never to the grid.

Near the coast the distance must be the distance *through the water*: a cell behind an island or
a sandbar given its straight-line distance to the front on the other side would be reached as if
the land were not there (the wall kernels take nothing across the coast, but a cell's own value
says how far the front is). So only blocks whose four sides are open faces give segments; where a
side is closed the front is located on the open faces between pairs of cells (a point); and a
cell takes the distance to a segment only when the straight path from it to the segment's block
crosses no closed face. Cells that see no segment are not in the band.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from oceanreach.levelset.kernels import FASTMATH, LAND_THRESHOLD

_jit = nb.njit(cache=True, fastmath=FASTMATH, nogil=True)
_ijit = nb.njit(cache=True, fastmath=FASTMATH, nogil=True, inline="always")


@_jit
def spans_from_mask(mask):
    """Row spans ``(J, I0, I1)`` of the True runs of a 2-D boolean mask."""
    ny, nx = mask.shape
    return _spans_within(mask, np.zeros(ny, dtype=np.int64), np.full(ny, nx - 1, dtype=np.int64))


@_jit
def _spans_within(mask, rlo, rhi):
    # the row spans of a mask that is False outside columns rlo[J] … rhi[J] of each row
    count = 0
    for J in range(mask.shape[0]):
        inside = False
        for I in range(rlo[J], rhi[J] + 1):
            if mask[J, I] and not inside:
                count += 1
                inside = True
            elif not mask[J, I]:
                inside = False
    spans = np.empty((count, 3), dtype=np.int64)
    k = 0
    for J in range(mask.shape[0]):
        I = rlo[J]
        while I <= rhi[J]:
            if mask[J, I]:
                I0 = I
                while I <= rhi[J] and mask[J, I]:
                    I += 1
                spans[k, 0] = J
                spans[k, 1] = I0
                spans[k, 2] = I
                k += 1
            else:
                I += 1
    return spans


@_jit
def edge_cells(spans, inband, codes):
    """Band cells with a neighbour across an open face outside the band (the front must not
    come near)."""
    n = 0
    for k in range(spans.shape[0]):
        n += spans[k, 2] - spans[k, 1]
    buf = np.empty((n, 2), dtype=np.int64)
    m = 0
    for k in range(spans.shape[0]):
        J = spans[k, 0]
        for I in range(spans[k, 1], spans[k, 2]):
            c = codes[J, I]
            if (((c & 3) > 0 and not inband[J, I - 1]) or ((c >> 2) & 3 > 0 and not inband[J, I + 1])
                    or ((c >> 4) & 3 > 0 and not inband[J - 1, I])
                    or ((c >> 6) & 3 > 0 and not inband[J + 1, I])):
                buf[m, 0] = J
                buf[m, 1] = I
                m += 1
    return buf[:m].copy()


@_jit
def _put(seg, m, px, py, p, q):
    seg[m, 0] = px[p]
    seg[m, 1] = py[p]
    seg[m, 2] = px[q]
    seg[m, 3] = py[q]


@_jit
def _crossing(phi, J, I, dj, di, v0, v1, lim, outer):
    """Where φ vanishes between cell (J, I) and cell (J + dj, I + di), as a fraction of the way.

    Linear interpolation misplaces the crossing of a curved φ by O(h²) always towards the same
    side of a convex front; a Newton step on the quadratic through the four cells along the line
    removes that bias. Linear where the stencil meets the coast (``outer`` False: a face beyond
    the two cells is closed) or the clamped band."""
    t = v0 / (v0 - v1)
    if not outer:
        return t
    a = phi[J - dj, I - di]
    b = phi[J + 2 * dj, I + 2 * di]
    if abs(a) >= lim or abs(b) >= lim:
        return t
    c = 0.25 * ((v1 - 2.0 * v0 + a) + (b - 2.0 * v1 + v0))
    f = c * t * (t - 1.0)
    df = (v1 - v0) + c * (2.0 * t - 1.0)
    if df == 0.0:
        return t
    t = t - f / df
    return min(max(t, 0.0), 1.0)


@_jit
def _block_curvature(phi, J, I, dx, dy):
    """Curvature ``∇·(∇φ/|∇φ|)`` at the centre of the block of cells (J..J+1, I..I+1), from the
    4 × 4 cells around it (centred differences; the caller checks that their faces are open);
    0 where that stencil touches the clamped part of the band, where φ is not smooth."""
    lim = 0.0
    for a in range(-1, 3):
        for b in range(-1, 3):
            v = abs(phi[J + a, I + b])
            if v > lim:
                lim = v
    # clamped cells hold exactly ±width: compare with the largest value a smooth stencil can
    # hold, 3 cells from a zero crossing
    if lim >= 4.5 * max(dx, dy):
        return 0.0
    p00 = phi[J, I]
    p10 = phi[J, I + 1]
    p01 = phi[J + 1, I]
    p11 = phi[J + 1, I + 1]
    fx = (p10 - p00 + p11 - p01) / (2.0 * dx)
    fy = (p01 - p00 + p11 - p10) / (2.0 * dy)
    fxy = (p11 - p10 - p01 + p00) / (dx * dy)
    fxx = 0.0
    fyy = 0.0
    for a in range(2):
        fxx += (phi[J + a, I + 2] - phi[J + a, I + 1] - phi[J + a, I] + phi[J + a, I - 1])
        fyy += (phi[J + 2, I + a] - phi[J + 1, I + a] - phi[J, I + a] + phi[J - 1, I + a])
    fxx /= 4.0 * dx * dx
    fyy /= 4.0 * dy * dy
    g2 = fx * fx + fy * fy
    if g2 <= 0.0:
        return 0.0
    k = (fxx * fy * fy - 2.0 * fx * fy * fxy + fyy * fx * fx) / (g2 * np.sqrt(g2))
    kmax = 0.5 / max(dx, dy)
    return min(max(k, -kmax), kmax)


@_ijit
def _open_block(codes, J, I):
    # whether the four sides of the block (J..J+1, I..I+1) are open faces (land cells have code 0)
    return ((codes[J, I] >> 2) & 3) > 0 and ((codes[J, I] >> 6) & 3) > 0 \
        and ((codes[J + 1, I] >> 2) & 3) > 0 and ((codes[J, I + 1] >> 6) & 3) > 0


@_ijit
def _wide_block(codes, J, I):
    # whether each corner of an open block also reaches one cell further out along both axes
    # (west and south of (J, I), east and south of (J, I + 1), west and north of (J + 1, I), east
    # and north of (J + 1, I + 1)): the 4 × 4 cross that the block's curvature and quadratic
    # crossings read is then in the water on this side of the coast
    a = codes[J, I]
    b = codes[J, I + 1]
    c = codes[J + 1, I]
    d = codes[J + 1, I + 1]
    return (a & 3) > 0 and ((a >> 4) & 3) > 0 and ((b >> 2) & 3) > 0 and ((b >> 4) & 3) > 0 \
        and (c & 3) > 0 and ((c >> 6) & 3) > 0 and ((d >> 2) & 3) > 0 and ((d >> 6) & 3) > 0


@_jit
def front_segments(phi, spans, dx, dy, codes):
    """Marching-squares segments of the zero level on the open blocks whose lower-left cell is
    in the band, and points where it crosses an open face none of whose blocks is open (next to
    the coast); coordinates in units of padded cell indices times (dx, dy). Returns (m, 7): the
    end points (equal for a point), the curvature of the level set at the block (see
    :func:`_block_curvature`), and the padded cell (J, I) the straight path from a cell to the
    segment is checked to (a reached cell of its block or face)."""
    n = 0
    for k in range(spans.shape[0]):
        n += spans[k, 2] - spans[k, 1]
    seg = np.empty((4 * n + 4, 7))
    m = 0
    px = np.empty(4)
    py = np.empty(4)
    lim = 4.5 * max(dx, dy)
    for k in range(spans.shape[0]):
        J = spans[k, 0]
        for I in range(spans[k, 1], spans[k, 2]):
            v00 = phi[J, I]
            if _open_block(codes, J, I):
                m = _block_segments(phi, J, I, dx, dy, codes, lim, px, py, seg, m)
            # crossings on the cell's east and north faces that no open block holds
            if ((codes[J, I] >> 2) & 3) > 0 and not _open_block(codes, J, I) \
                    and not _open_block(codes, J - 1, I):
                v1 = phi[J, I + 1]
                if (v00 <= 0.0) != (v1 <= 0.0):
                    t = v00 / (v00 - v1)
                    m = _point(seg, m, (I + t) * dx, J * dy, J, I if v00 <= 0.0 else I + 1)
            if ((codes[J, I] >> 6) & 3) > 0 and not _open_block(codes, J, I) \
                    and not _open_block(codes, J, I - 1):
                v1 = phi[J + 1, I]
                if (v00 <= 0.0) != (v1 <= 0.0):
                    t = v00 / (v00 - v1)
                    m = _point(seg, m, I * dx, (J + t) * dy, J if v00 <= 0.0 else J + 1, I)
    return seg[:m]


@_jit
def _point(seg, m, x, y, J, I):
    seg[m, 0] = x
    seg[m, 1] = y
    seg[m, 2] = x
    seg[m, 3] = y
    seg[m, 4] = 0.0
    seg[m, 5] = J
    seg[m, 6] = I
    return m + 1


@_jit
def _block_segments(phi, J, I, dx, dy, codes, lim, px, py, seg, m):
    # the marching-squares segments of the open block (J, I), appended at row m; returns the
    # new count
    v00 = phi[J, I]
    v10 = phi[J, I + 1]
    v11 = phi[J + 1, I + 1]
    v01 = phi[J + 1, I]
    i00 = v00 <= 0.0
    i10 = v10 <= 0.0
    i11 = v11 <= 0.0
    i01 = v01 <= 0.0
    if i00 == i10 and i10 == i11 and i11 == i01:
        return m
    wide = _wide_block(codes, J, I)
    c = 0
    # edges in counter-clockwise order: bottom, right, top, left
    if i00 != i10:
        t = _crossing(phi, J, I, 0, 1, v00, v10, lim, wide)
        px[c] = (I + t) * dx
        py[c] = J * dy
        c += 1
    if i10 != i11:
        t = _crossing(phi, J, I + 1, 1, 0, v10, v11, lim, wide)
        px[c] = (I + 1) * dx
        py[c] = (J + t) * dy
        c += 1
    if i11 != i01:
        t = _crossing(phi, J + 1, I + 1, 0, -1, v11, v01, lim, wide)
        px[c] = (I + 1 - t) * dx
        py[c] = (J + 1) * dy
        c += 1
    if i01 != i00:
        t = _crossing(phi, J + 1, I, -1, 0, v01, v00, lim, wide)
        px[c] = I * dx
        py[c] = (J + 1 - t) * dy
        c += 1
    kappa = _block_curvature(phi, J, I, dx, dy) if wide else 0.0
    # the block's reached corner the path from a cell is checked to
    AJ, AI = (J, I) if i00 else ((J, I + 1) if i10 else ((J + 1, I + 1) if i11 else (J + 1, I)))
    if c == 2:
        _put(seg, m, px, py, 0, 1)
        seg[m, 4] = kappa
        seg[m, 5] = AJ
        seg[m, 6] = AI
        m += 1
    elif c == 4:
        # saddle: pair the crossings so that the centre value's side is connected
        centre_in = (v00 + v10 + v11 + v01) <= 0.0
        # crossings 0..3 lie on the bottom, right, top, left edges
        if centre_in == i00:
            _put(seg, m, px, py, 0, 1)
            _put(seg, m + 1, px, py, 2, 3)
        else:
            _put(seg, m, px, py, 3, 0)
            _put(seg, m + 1, px, py, 1, 2)
        for q in range(2):
            seg[m + q, 4] = kappa
            seg[m + q, 5] = AJ
            seg[m + q, 6] = AI
        m += 2
    return m


@_jit
def _slab(y, ay, ax, cx, cy, lo, hi):
    # the x interval where lo <= (x − ax) cx + (y − ay) cy <= hi on the line at height y
    r = (y - ay) * cy
    if abs(cx) < 1e-12:
        if lo <= r <= hi:
            return -np.inf, np.inf
        return np.inf, -np.inf
    x1 = ax + (lo - r) / cx
    x2 = ax + (hi - r) / cx
    return min(x1, x2), max(x1, x2)


@_jit
def _region(ax, ay, bx, by, kappa, dx, dy, width):
    """Where the cells a segment can be nearest to lie: ``(strip, j0, j1, ux, uy, ll, mt)``.

    A segment of a smooth front (curvature known and small against the band: |κ| w < 0.3) is
    nearest only to cells in its perpendicular strip, widened along the front by the gap the
    turning front leaves between neighbouring strips at distance w (≈ w l |κ| / 2) and a cell
    and a half; elsewhere (corners, land, saddles: κ unknown) the whole box within w."""
    ex = bx - ax
    ey = by - ay
    ll = np.sqrt(ex * ex + ey * ey)
    strip = kappa != 0.0 and abs(kappa) * width < 0.3 and ll > 0.0
    if strip:
        ux = ex / ll
        uy = ey / ll
        mt = 1.5 * max(dx, dy) + 0.5 * width * ll * abs(kappa)
        ymin = np.inf
        ymax = -np.inf
        for ta in (-mt, ll + mt):
            for na in (-width, width):
                yy = ay + ta * uy + na * ux
                ymin = min(ymin, yy)
                ymax = max(ymax, yy)
        return True, int(np.floor(ymin / dy)), int(np.ceil(ymax / dy)), ux, uy, ll, mt
    return (False, int(np.floor((min(ay, by) - width) / dy)), int(np.ceil((max(ay, by) + width) / dy)),
            0.0, 0.0, ll, 0.0)


@_jit
def _columns(J, ax, ay, bx, by, strip, ux, uy, ll, mt, dx, dy, width, NX):
    """The cells ``i0 … i1`` of row J that the segment's region covers."""
    lo = min(ax, bx) - width
    hi = max(ax, bx) + width
    if strip:
        y = J * dy
        a0, a1 = _slab(y, ay, ax, ux, uy, -mt, ll + mt)   # along the segment
        b0, b1 = _slab(y, ay, ax, -uy, ux, -width, width)  # across it
        lo = max(lo, a0, b0)
        hi = min(hi, a1, b1)
    return max(int(np.ceil(lo / dx)), 0), min(int(np.floor(hi / dx)), NX - 1)


@_ijit
def _any_blocked(blocked, J0, I0, J1, I1):
    # whether a cell of the box of rows J0..J1, columns I0..I1 (inclusive, any order) is blocked
    # (land, or a water cell with a closed face): ``blocked`` holds the box sums from (0, 0)
    ja, jb = min(J0, J1), max(J0, J1) + 1
    ia, ib = min(I0, I1), max(I0, I1) + 1
    return blocked[jb, ib] - blocked[ja, ib] - blocked[jb, ia] + blocked[ja, ia] > 0


@_ijit
def _step_open(codes, J, I, dj, di):
    # whether the face from cell (J, I) to its neighbour (J + dj, I + di) is open
    c = codes[J, I]
    if di > 0:
        return ((c >> 2) & 3) > 0
    if di < 0:
        return (c & 3) > 0
    if dj > 0:
        return ((c >> 6) & 3) > 0
    return ((c >> 4) & 3) > 0


@_jit
def sees(codes, J0, I0, J1, I1):
    """Whether the straight segment between the centres of cells (J0, I0) and (J1, I1) stays in
    the water: the cells it passes, walked in order, are joined by open faces (through a corner it
    passes exactly, either way round will do)."""
    dj = J1 - J0
    di = I1 - I0
    sj = 1 if dj > 0 else -1
    si = 1 if di > 0 else -1
    aj = abs(dj)
    ai = abs(di)
    J = J0
    I = I0
    kx = 0
    ky = 0
    while kx < ai or ky < aj:
        # the next crossings at fractions (2 kx + 1) / (2 ai) and (2 ky + 1) / (2 aj), compared
        # exactly in integers
        if ky >= aj:
            cmp = -1
        elif kx >= ai:
            cmp = 1
        else:
            lhs = (2 * kx + 1) * aj
            rhs = (2 * ky + 1) * ai
            cmp = -1 if lhs < rhs else (1 if lhs > rhs else 0)
        if cmp < 0:
            if not _step_open(codes, J, I, 0, si):
                return False
            I += si
            kx += 1
        elif cmp > 0:
            if not _step_open(codes, J, I, sj, 0):
                return False
            J += sj
            ky += 1
        else:
            via_x = _step_open(codes, J, I, 0, si) and _step_open(codes, J, I + si, sj, 0)
            via_y = _step_open(codes, J, I, sj, 0) and _step_open(codes, J + sj, I, 0, si)
            if not (via_x or via_y):
                return False
            I += si
            J += sj
            kx += 1
            ky += 1
    return True


@_jit
def hide_unseen(phi, codes, blocked, J0, I0, width, dx, dy):
    """``phi`` (padded) where the straight path from cell (J0, I0) would reach a cell only
    across the coast: the start front's distances are straight-line distances, true only where
    the start sees the cell; the others take their distance through the water from the cells
    that do (not reached: the start front does not reach across the coast either)."""
    NY, NX = phi.shape
    hidden = np.zeros((NY, NX), dtype=np.bool_)
    dist = np.full((NY, NX), np.inf)
    rlo = np.zeros(NY, dtype=np.int64)
    rhi = np.full(NY, NX - 1, dtype=np.int64)
    any_hidden = False
    for J in range(NY):
        for I in range(NX):
            v = phi[J, I]
            if abs(v) >= width:
                continue
            if _any_blocked(blocked, J, I, J0, I0) and not sees(codes, J0, I0, J, I):
                hidden[J, I] = True
                any_hidden = True
            elif v > 0.0:
                dist[J, I] = v
            else:
                dist[J, I] = 0.0
    if not any_hidden:
        return
    through_water(dist, hidden, codes, rlo, rhi, dx, dy, width)
    for J in range(NY):
        for I in range(NX):
            if hidden[J, I]:
                phi[J, I] = min(dist[J, I], width)


@_ijit
def _heap_push(keys, cells, n, key, J, I):
    # a binary min-heap of (key, cell) in arrays; returns the new size
    k = n
    keys[k] = key
    cells[k, 0] = J
    cells[k, 1] = I
    while k > 0:
        p = (k - 1) // 2
        if keys[p] <= keys[k]:
            break
        keys[p], keys[k] = keys[k], keys[p]
        a, b = cells[p, 0], cells[p, 1]
        cells[p, 0], cells[p, 1] = cells[k, 0], cells[k, 1]
        cells[k, 0], cells[k, 1] = a, b
        k = p
    return n + 1


@_ijit
def _heap_pop(keys, cells, n):
    # removes the least entry (returned) from a heap of size n
    key, J, I = keys[0], cells[0, 0], cells[0, 1]
    n -= 1
    keys[0] = keys[n]
    cells[0, 0], cells[0, 1] = cells[n, 0], cells[n, 1]
    k = 0
    while True:
        a = 2 * k + 1
        if a >= n:
            break
        if a + 1 < n and keys[a + 1] < keys[a]:
            a += 1
        if keys[k] <= keys[a]:
            break
        keys[k], keys[a] = keys[a], keys[k]
        x, y = cells[k, 0], cells[k, 1]
        cells[k, 0], cells[k, 1] = cells[a, 0], cells[a, 1]
        cells[a, 0], cells[a, 1] = x, y
        k = a
    return key, J, I, n


@_jit
def through_water(dist, hidden, codes, rlo, rhi, dx, dy, width):
    """The cells marked ``hidden`` (which see no segment of the front that is near them in a
    straight line) take the shortest distance to the front through the water: Dijkstra's
    algorithm over open faces (and diagonals whose two sides are open) from their neighbours'
    distances, up to ``width``. The steps of the grid make it at most 8 % longer than the true
    distance, never shorter: such a cell is never reached early. ``hidden`` is cleared."""
    NY = dist.shape[0]
    n = 0
    for J in range(NY):
        for I in range(rlo[J], rhi[J] + 1):
            if hidden[J, I]:
                n += 1
    if n == 0:
        return
    cap = 9 * n + 8
    keys = np.empty(cap)
    cells = np.empty((cap, 2), dtype=np.int64)
    size = 0
    dg = np.sqrt(dx * dx + dy * dy)
    # the hidden cells next to cells with a distance (a cell hidden from one segment may see
    # another: the straight distance to that one is a path too, and its value a source)
    for J in range(NY):
        for I in range(rlo[J], rhi[J] + 1):
            if not hidden[J, I]:
                continue
            best = min(dist[J, I], _neighbour_best(dist, hidden, codes, J, I, dx, dy, dg))
            if best < width:
                dist[J, I] = best
                size = _heap_push(keys, cells, size, best, J, I)
    while size > 0:
        key, J, I, size = _heap_pop(keys, cells, size)
        if key > dist[J, I] or not hidden[J, I]:
            continue
        hidden[J, I] = False  # settled
        for q in range(8):
            dj = (-1, 1, 0, 0, -1, -1, 1, 1)[q]
            di = (0, 0, -1, 1, -1, 1, -1, 1)[q]
            Jn, In = J + dj, I + di
            if not hidden[Jn, In] or not _joined(codes, J, I, dj, di):
                continue
            w = dg if (dj != 0 and di != 0) else (dy if dj != 0 else dx)
            d = key + w
            if d < dist[Jn, In] and d < width and size < cap:
                dist[Jn, In] = d
                size = _heap_push(keys, cells, size, d, Jn, In)
    for J in range(NY):  # the ones left (too far) stay out of the band
        for I in range(rlo[J], rhi[J] + 1):
            hidden[J, I] = False


@_ijit
def _joined(codes, J, I, dj, di):
    # whether cell (J, I) and its neighbour (J + dj, I + di) (4- or 8-) are joined by open faces
    # (a diagonal by both of its L-shaped paths)
    if dj == 0 or di == 0:
        return _step_open(codes, J, I, dj, di)
    return (_step_open(codes, J, I, 0, di) and _step_open(codes, J, I + di, dj, 0)) and \
        (_step_open(codes, J, I, dj, 0) and _step_open(codes, J + dj, I, 0, di))


@_ijit
def _neighbour_best(dist, hidden, codes, J, I, dx, dy, dg):
    # the least distance through a joined neighbour that is not hidden
    best = np.inf
    for q in range(8):
        dj = (-1, 1, 0, 0, -1, -1, 1, 1)[q]
        di = (0, 0, -1, 1, -1, 1, -1, 1)[q]
        Jn, In = J + dj, I + di
        if hidden[Jn, In] or not np.isfinite(dist[Jn, In]) or not _joined(codes, J, I, dj, di):
            continue
        d = dist[Jn, In]
        if d < 0.0:  # a cell listed by pass 2 holds -1 - distance (not here: pass 1 only)
            continue
        w = dg if (dj != 0 and di != 0) else (dy if dj != 0 else dx)
        best = min(best, d + w)
    return best


@_jit
def reinitialise(buffers, cur, water, spans, dist, dx, dy, width, codes, blocked, hidden):
    """Rebuild the band around the zero level of ``buffers[cur]``.

    ``buffers`` (nb, NY, NX): all level-set buffers, kept equal outside the band; ``water``
    padded bool mask; ``dist`` padded scratch array filled with +inf (restored on return;
    it holds distances, then ``-1 - distance`` for the cells listed);
    ``width`` the band half-width in length units; ``codes`` the cells' reach codes
    (:func:`oceanreach.levelset.walls.reach_codes`) and ``blocked`` the box sums of the cells
    next to the coast (:func:`oceanreach.levelset.walls.blocked_sums`); ``hidden`` a padded
    scratch mask, False (restored on return). Returns ``(spans, inband)`` of the new band.
    """
    phi = buffers[cur]
    NY, NX = phi.shape
    seg = front_segments(phi, spans, dx, dy, codes)
    # the columns pass 1 visits in each row, for pass 2
    rlo = np.full(NY, NX, dtype=np.int64)
    rhi = np.full(NY, -1, dtype=np.int64)
    # pass 1: distance to the nearest arc. A chord of length l through two points of a front of
    # curvature κ misses the front by e(t) = κ l² t (1 − t) / 2 at parameter t, towards φ > 0;
    # without this correction every rebuild would delay a convex front by its sagitta, an O(h)
    # error over a solve. The signed distance is σ d − e, σ the side of the cell.
    for s in range(seg.shape[0]):
        ax, ay, bx, by, kappa = seg[s, 0], seg[s, 1], seg[s, 2], seg[s, 3], seg[s, 4]
        AJ, AI = int(seg[s, 5]), int(seg[s, 6])
        ex = bx - ax
        ey = by - ay
        ll2 = ex * ex + ey * ey
        inv = 1.0 / ll2 if ll2 > 0.0 else 0.0
        half_kl2 = 0.5 * kappa * ll2
        strip, j0, j1, ux, uy, ll, mt = _region(ax, ay, bx, by, kappa, dx, dy, width)
        j0 = max(j0, 0)
        j1 = min(j1, NY - 1)
        # near the coast a cell takes the distance only if it sees the segment's block
        lo = max(int(np.floor((min(ax, bx) - width) / dx)), 0)
        hi = min(int(np.ceil((max(ax, bx) + width) / dx)), NX - 1)
        near_coast = j1 >= j0 and _any_blocked(blocked, j0, lo, j1, hi)
        # cell (J, I) has its centre at (I, J) * (dx, dy) in these coordinates
        for J in range(j0, j1 + 1):
            i0, i1 = _columns(J, ax, ay, bx, by, strip, ux, uy, ll, mt, dx, dy, width, NX)
            if i1 >= i0:
                rlo[J] = min(rlo[J], i0)
                rhi[J] = max(rhi[J], i1)
            py = J * dy - ay
            drow = dist[J]
            prow = phi[J]
            if not near_coast:
                for I in range(np.uint64(i0), np.uint64(max(i1 + 1, i0))):  # unsigned: vectorises
                    px = I * dx - ax
                    t = min(max((px * ex + py * ey) * inv, 0.0), 1.0)
                    qx = px - t * ex
                    qy = py - t * ey
                    sigma = 1.0 if prow[I] > 0.0 else -1.0
                    d = max(np.sqrt(qx * qx + qy * qy) - sigma * half_kl2 * t * (1.0 - t), 0.0)
                    drow[I] = min(drow[I], d)
                continue
            for I in range(i0, i1 + 1):
                px = I * dx - ax
                t = min(max((px * ex + py * ey) * inv, 0.0), 1.0)
                qx = px - t * ex
                qy = py - t * ey
                sigma = 1.0 if prow[I] > 0.0 else -1.0
                d = max(np.sqrt(qx * qx + qy * qy) - sigma * half_kl2 * t * (1.0 - t), 0.0)
                if d >= drow[I] or not water[J, I]:
                    continue
                if _any_blocked(blocked, J, I, AJ, AI) and not sees(codes, J, I, AJ, AI):
                    hidden[J, I] = True
                    continue
                drow[I] = d
    # cells that see no segment that is near take their distance through the water
    through_water(dist, hidden, codes, rlo, rhi, dx, dy, width)
    # pass 2: the cells within width of the front, each once (a cell pass 1 did not visit
    # holds +inf)
    nt = 0
    for J in range(NY):
        for I in range(rlo[J], rhi[J] + 1):
            if dist[J, I] < width and water[J, I]:
                nt += 1
    touched = np.empty((nt, 2), dtype=np.int64)
    nt = 0
    for J in range(NY):
        drow = dist[J]
        wrow = water[J]
        for I in range(rlo[J], rhi[J] + 1):
            d = drow[I]
            if d < width and wrow[I]:
                touched[nt, 0] = J
                touched[nt, 1] = I
                nt += 1
                drow[I] = -1.0 - d  # marks "listed", keeps the distance
            else:
                drow[I] = np.inf
    nbuf = buffers.shape[0]
    # cells at the corners of a block the front crosses keep their values: the zero level stays
    # exactly where the scheme put it (replacing them by the distance to the chords would move a
    # convex front inward by its sagitta at every rebuild, an O(h) bias over a solve)
    keep = np.zeros((NY, NX), dtype=np.bool_)
    for k in range(spans.shape[0]):
        J = spans[k, 0]
        for I in range(spans[k, 1], spans[k, 2]):
            for dj in range(-1, 1):
                for di in range(-1, 1):
                    v00 = phi[J + dj, I + di]
                    v10 = phi[J + dj, I + di + 1]
                    v01 = phi[J + dj + 1, I + di]
                    v11 = phi[J + dj + 1, I + di + 1]
                    n_in = (v00 <= 0.0) + (v10 <= 0.0) + (v01 <= 0.0) + (v11 <= 0.0)
                    mx = max(v00, v10, v01, v11)
                    if 0 < n_in < 4 and mx < LAND_THRESHOLD and _open_block(codes, J + dj, I + di):
                        keep[J, I] = True
            # and the two cells of a crossed open face that no open block holds (at the coast)
            c = codes[J, I]
            v = phi[J, I]
            if ((c >> 2) & 3) > 0 and (v <= 0.0) != (phi[J, I + 1] <= 0.0) \
                    and not _open_block(codes, J, I) and not _open_block(codes, J - 1, I):
                keep[J, I] = True
                keep[J, I + 1] = True
            if ((c >> 6) & 3) > 0 and (v <= 0.0) != (phi[J + 1, I] <= 0.0) \
                    and not _open_block(codes, J, I) and not _open_block(codes, J, I - 1):
                keep[J, I] = True
                keep[J + 1, I] = True
    # the old band falls back to ±width ...
    for k in range(spans.shape[0]):
        J = spans[k, 0]
        prow = phi[J]
        krow = keep[J]
        for I in range(np.uint64(spans[k, 1]), np.uint64(spans[k, 2])):
            v = prow[I]
            if not krow[I]:
                prow[I] = width if v > 0.0 else -width
        for q in range(nbuf):
            if q != cur:
                buffers[q, J, spans[k, 1]:spans[k, 2]] = prow[spans[k, 1]:spans[k, 2]]
    # ... and every cell within width of the front gets its signed distance (the sign is read
    # from the old band value, which the loop above kept)
    inband = np.zeros((NY, NX), dtype=np.bool_)
    for k in range(nt):
        J = touched[k, 0]
        I = touched[k, 1]
        d = -1.0 - dist[J, I]
        dist[J, I] = np.inf
        if d < width:
            if not keep[J, I]:
                v = d if phi[J, I] > 0.0 else -d
                for q in range(nbuf):
                    buffers[q, J, I] = v
            inband[J, I] = True
    return _spans_within(inband, rlo, rhi), inband
