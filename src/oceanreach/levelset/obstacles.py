"""Moving obstacles inside the fractional steps (Eq. 9–11).

At each substep the band cells inside an obstacle are listed (a compiled pass over each
obstacle's bounding box), and after every Runge–Kutta stage of the level-set kernels those
cells are recomputed: with a zero right-hand side in the normal-motion substeps (F̃ = 0,
Eq. 10) and with the obstacle's velocity in place of the current in the advection substep
(Eq. 11). Cells outside obstacles keep the current and the full speed, so a front that never
meets an obstacle is exactly the obstacle-free front.

A cell counts as inside when its centre is closer than ``margin`` to the region (signed
distance < margin): the front stops at the centres of such cells, so a margin of one cell keeps
the discrete front — and the routes backtracked in it — outside the exact region, at the price
of an obstacle up to one cell larger.

The solver only needs objects with ``kernel() -> (kind, params, vertices)``,
``state(t) -> (x, y, u, v)``, ``max_speed(t0, t1)``, ``signed_distance(x, y, t)`` and
``shape.extent``, and optionally ``speed_bound`` (a bound at all times, or None)
(:class:`oceanreach.obstacles.Obstacle`).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from oceanreach.levelset import kernels as K
from oceanreach.obstacles.shapes import ELLIPSE  # the shapes' kernel code of an ellipse

__all__ = ["ObstacleCells", "advect_cells", "freeze_cells"]

_jit = nb.njit(cache=True, fastmath=K.FASTMATH, nogil=True)


@_jit
def _ellipse_distance(u, v, a, b):
    # first-order distance (q − 1)/|∇q| with q = |(u/a, v/b)|: exact for circles, accurate
    # near the boundary otherwise (only the sign of d − margin matters, with margin ~ a cell)
    q = np.sqrt((u / a) ** 2 + (v / b) ** 2)
    g = np.sqrt((u / (a * a)) ** 2 + (v / (b * b)) ** 2)
    if g == 0.0:
        return -min(a, b)
    return q * (q - 1.0) / g


@_jit
def _polygon_distance(px, py, verts, i0, n):
    # exact signed distance to the polygon verts[i0:i0+n] (negative inside, crossing number)
    best = np.inf
    inside = False
    for k in range(n):
        ax = verts[i0 + k, 0]
        ay = verts[i0 + k, 1]
        j = i0 + (k + 1) % n
        bx = verts[j, 0]
        by = verts[j, 1]
        ex = bx - ax
        ey = by - ay
        wx = px - ax
        wy = py - ay
        s = (wx * ex + wy * ey) / (ex * ex + ey * ey)
        s = min(max(s, 0.0), 1.0)
        d = np.hypot(wx - s * ex, wy - s * ey)
        if d < best:
            best = d
        if (ay > py) != (by > py):
            xc = ax + (py - ay) * ex / ey
            if px < xc:
                inside = not inside
    return -best if inside else best


@_jit
def list_cells(kinds, params, vstart, vcount, verts, centres, vels, extents, inband,
               x0, y0, dx, dy, margin, slot, depth, out_cells, out_vel, band_only):
    """Band cells whose centre is within ``margin`` of an obstacle: padded ``(J, I)`` in
    ``out_cells[:n]``; in ``out_vel[:n]`` the obstacle's velocity (the deepest obstacle's
    where several overlap) and ``margin − d`` (d the signed distance of the centre to the
    region; the smallest level-set value an unreached cell there has); returns n. With
    ``band_only`` False, water cells off the band are listed too. ``slot`` (padded, −1) and
    ``depth`` are scratch."""
    g = K.GHOST
    NY, NX = inband.shape
    m_obs = kinds.shape[0]
    # obstacles whose discs of radius extent + margin are apart share no cell: no need then to
    # look for the deepest of several
    apart = True
    for k in range(m_obs):
        for q in range(k + 1, m_obs):
            reach = extents[k] + extents[q] + 2.0 * margin + dx + dy
            if (centres[k, 0] - centres[q, 0]) ** 2 + (centres[k, 1] - centres[q, 1]) ** 2 < reach * reach:
                apart = False
    n = 0
    for k in range(m_obs):
        cx = centres[k, 0]
        cy = centres[k, 1]
        a = params[k, 0]
        circle = kinds[k] == ELLIPSE and params[k, 1] == a
        r = extents[k] + margin
        J0 = max(int(np.floor((cy - r - y0) / dy - 0.5)) + g, g)
        J1 = min(int(np.ceil((cy + r - y0) / dy - 0.5)) + g + 1, NY - g)
        uk = vels[k, 0]
        vk = vels[k, 1]
        for J in range(J0, J1):
            py = y0 + (J - g + 0.5) * dy - cy
            # the row's cells within r of the centre (the region lies within its extent)
            half = r * r - py * py
            if half < 0.0:
                continue
            half = np.sqrt(half)
            I0 = max(int(np.floor((cx - half - x0) / dx - 0.5)) + g, g)
            I1 = min(int(np.ceil((cx + half - x0) / dx - 0.5)) + g + 1, NX - g)
            for I in range(I0, I1):
                if band_only and not inband[J, I]:
                    continue
                px = x0 + (I - g + 0.5) * dx - cx
                if circle:
                    d = np.sqrt(px * px + py * py) - a
                elif kinds[k] == ELLIPSE:
                    c = params[k, 2]
                    s = params[k, 3]
                    d = _ellipse_distance(c * px + s * py, -s * px + c * py, a, params[k, 1])
                else:
                    d = _polygon_distance(px, py, verts, vstart[k], vcount[k])
                if d >= margin:
                    continue
                m = n
                if not apart:  # a cell already listed keeps the deepest obstacle's velocity
                    if slot[J, I] >= 0:
                        m = slot[J, I]
                        if d >= depth[J, I]:
                            continue
                    else:
                        slot[J, I] = n
                    depth[J, I] = d
                if m == n:
                    out_cells[n, 0] = J
                    out_cells[n, 1] = I
                    n += 1
                out_vel[m, 0] = uk
                out_vel[m, 1] = vk
                out_vel[m, 2] = margin - d
    if not apart:
        for m in range(n):
            slot[out_cells[m, 0], out_cells[m, 1]] = -1
    return n


@_jit
def list_step(kinds, params, vstart, vcount, verts, states, extents, inband, geom, margin, slot,
              depth, mid_cells, mid_info, end_cells, end_info):
    """The two lists of one step in one call: the band cells inside the obstacles at mid-step
    (``states[0]``: rows ``(x, y, u, v)`` per obstacle) and every water cell inside them at
    the step's end (``states[1]``); returns both counts (see :func:`list_cells`)."""
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    n_mid = list_cells(kinds, params, vstart, vcount, verts, states[0, :, :2], states[0, :, 2:],
                       extents, inband, x0, y0, dx, dy, margin, slot, depth, mid_cells, mid_info,
                       True)
    n_end = list_cells(kinds, params, vstart, vcount, verts, states[1, :, :2], states[1, :, 2:],
                       extents, inband, x0, y0, dx, dy, margin, slot, depth, end_cells, end_info,
                       False)
    return n_mid, n_end


@_jit
def freeze_cells(src, base, out, cells, info, a, b):
    """Normal-motion stage with ``F̃ = 0`` (Eq. 10) on the listed cells:
    ``out = a · base + b · src``, kept unreached (``≥ info[:, 2] > 0``)."""
    for m in range(cells.shape[0]):
        J = cells[m, 0]
        I = cells[m, 1]
        out[J, I] = max(a * base[J, I] + b * src[J, I], info[m, 2])


@_jit
def advect_cells(src, base, out, cells, info, h, idx, idy, a, b):
    """Advection stage on the listed cells with the obstacle's velocity ``info[:, :2]`` on all
    four faces (Eq. 11), the MC-limited upwind form of :func:`kernels.advect_mc`.

    The region inside an obstacle is never reached (in Eq. 9 it is carried unreached from
    the start), so the result is kept at least ``info[:, 2] > 0`` there: the upwind stencil
    would otherwise drag reached values a cell or two in across its trailing edge."""
    for m in range(cells.shape[0]):
        J = cells[m, 0]
        I = cells[m, 1]
        u = info[m, 0]
        v = info[m, 1]
        c = src[J, I]
        w1 = K._wall(src[J, I - 1], c)
        w2 = K._wall(src[J, I - 2], w1)
        e1 = K._wall(src[J, I + 1], c)
        e2 = K._wall(src[J, I + 2], e1)
        s1 = K._wall(src[J - 1, I], c)
        s2 = K._wall(src[J - 2, I], s1)
        n1 = K._wall(src[J + 1, I], c)
        n2 = K._wall(src[J + 2, I], n1)
        rate = (u * (K._face(u, w1, c, e1, e2) - c) - u * (K._face(u, w2, w1, c, e1) - c)) * idx
        rate += (v * (K._face(v, s1, c, n1, n2) - c) - v * (K._face(v, s2, s1, c, n1) - c)) * idy
        out[J, I] = max(a * base[J, I] + b * (c - h * rate), info[m, 2])


@_jit
def hold_arrival(arrival, cells, value):
    """Keep the listed (covered) cells from being recorded as reached in this step: their
    unreached (NaN) entries become ``value`` (−inf) before the record, and back to NaN after
    (``value`` NaN)."""
    g = K.GHOST
    for m in range(cells.shape[0]):
        j = cells[m, 0] - g
        i = cells[m, 1] - g
        if np.isnan(value):
            if arrival[j, i] == -np.inf:
                arrival[j, i] = np.nan
        elif np.isnan(arrival[j, i]):
            arrival[j, i] = value


@_jit
def carve(buffers, level, cells, info, inband, water, swept):
    """An obstacle that moves over cells the front reached long ago (off the band, where no
    kernel runs) makes them unreached: every buffer and ``level`` are raised to ``info[:, 2]``
    there. Cells off the band that change sign are marked, with their neighbours, in
    ``swept``. Returns 2 when there are any (the band must then be rebuilt around the new
    piece of front), else 1 when ``level`` changed off the band, else 0."""
    code = 0
    for m in range(cells.shape[0]):
        J = cells[m, 0]
        I = cells[m, 1]
        if inband[J, I] or not water[J, I]:
            continue
        floor = info[m, 2]
        if buffers[0, J, I] <= 0.0:
            code = 2
            for dj in range(-1, 2):
                for di in range(-1, 2):
                    swept[J + dj, I + di] = True
        for q in range(buffers.shape[0]):
            if buffers[q, J, I] < floor:
                buffers[q, J, I] = floor
        if level[J, I] < floor:
            level[J, I] = floor
            code = max(code, 1)
    return code


class ObstacleCells:
    """The obstacles packed for the compiled cell lists of one solve."""

    def __init__(self, obstacles, grid, margin: float) -> None:
        self.obstacles = list(obstacles)
        m = len(self.obstacles)
        self.kinds = np.zeros(m, dtype=np.int64)
        self.params = np.zeros((m, 4))
        self.vstart = np.zeros(m, dtype=np.int64)
        self.vcount = np.zeros(m, dtype=np.int64)
        verts = []
        total = 0
        for k, ob in enumerate(self.obstacles):
            kind, params, v = ob.kernel()
            self.kinds[k] = kind
            self.params[k] = params
            self.vstart[k] = total
            self.vcount[k] = v.shape[0]
            total += v.shape[0]
            verts.append(np.asarray(v, dtype=float).reshape(-1, 2))
        self.verts = np.vstack(verts) if total else np.zeros((1, 2))
        self.extents = np.array([ob.shape.extent for ob in self.obstacles], dtype=float)
        self.margin = float(margin)
        self.geom = (grid.x[0], grid.y[0], grid.dx, grid.dy)
        g = K.GHOST
        shape = (grid.ny + 2 * g, grid.nx + 2 * g)
        self.slot = np.full(shape, -1, dtype=np.int64)
        self.depth = np.zeros(shape)
        # room for every cell of every bounding box
        h = min(grid.dx, grid.dy)
        cap = sum(int((2 * (e + margin) / h + 3) ** 2) for e in self.extents)
        self.cap = max(cap, 1)
        self.empty = (np.zeros((0, 2), dtype=np.int64), np.zeros((0, 3)))
        self.centres = np.zeros((m, 2))
        self.vels = np.zeros((m, 2))
        self.geom_array = np.array(self.geom, dtype=float)
        # the two lists of a step (see step): filled again at every step
        self._states = np.zeros((2, m, 4))
        self._mid = (np.empty((self.cap, 2), dtype=np.int64), np.empty((self.cap, 3)))
        self._end = (np.empty((self.cap, 2), dtype=np.int64), np.empty((self.cap, 3)))
        # a speed bound that holds at all times, when every motion has one
        bounds = [getattr(ob, "speed_bound", None) for ob in self.obstacles]
        self._speed = max(bounds, default=0.0) if all(b is not None for b in bounds) else None

    def __len__(self) -> int:
        return len(self.obstacles)

    def max_speed(self, t0: float, t1: float) -> float:
        if self._speed is not None:
            return self._speed
        return max((ob.max_speed(t0, t1) for ob in self.obstacles), default=0.0)

    def step(self, t_mid: float, t_end: float, inband: np.ndarray):
        """``(cells, info)`` of the band cells inside obstacles at ``t_mid`` and of every water
        cell inside them at ``t_end`` (see :meth:`at`), in one compiled pass. The arrays are
        overwritten by the next call."""
        if not self.obstacles:
            return self.empty, self.empty
        st = self._states
        for k, ob in enumerate(self.obstacles):
            st[0, k] = ob.state(t_mid)
            st[1, k] = ob.state(t_end)
        n_mid, n_end = list_step(self.kinds, self.params, self.vstart, self.vcount, self.verts, st,
                                 self.extents, inband, self.geom_array, self.margin, self.slot,
                                 self.depth, self._mid[0], self._mid[1], self._end[0], self._end[1])
        return ((self._mid[0][:n_mid], self._mid[1][:n_mid]),
                (self._end[0][:n_end], self._end[1][:n_end]))

    def at(self, t: float, inband: np.ndarray, band_only: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """``(cells (n, 2), info (n, 3))`` of the band cells inside obstacles at ``t``: the
        obstacle's velocity (u, v) and the least level-set value there (see :func:`list_cells`)."""
        if not self.obstacles:
            return self.empty
        centres = self.centres
        vels = self.vels
        for k, ob in enumerate(self.obstacles):
            centres[k, 0], centres[k, 1], vels[k, 0], vels[k, 1] = ob.state(t)
        cells = np.empty((self.cap, 2), dtype=np.int64)
        vel = np.empty((self.cap, 3))
        x0, y0, dx, dy = self.geom
        n = list_cells(self.kinds, self.params, self.vstart, self.vcount, self.verts, centres, vels,
                       self.extents, inband, x0, y0, dx, dy, self.margin, self.slot, self.depth,
                       cells, vel, band_only)
        return cells[:n], vel[:n]

