"""The jet exiting a strait of the paper's Section 5.2: a plane sudden expansion of ratio 3.

Geometry (nondimensional, lengths in units of the channel width ``H = 1``)::

    y = 1  +------------------------------------------------------+
           | land  |                                              |
    y = 2/3|-------+                                              |
           | U = 1 ->  conduit (h = 1/3)        channel (H = 1)   -> open outflow
    y = 1/3|-------+                                              |
           | land  |                                              |
    y = 0  +-------+----------------------------------------------+
           x = 0   x = 1                                          x = 11

Uniform inflow ``u = 1`` across the conduit at ``x = 0``, no-slip on every wall (the land
blocks included), zero-gradient outflow with ``p = 0`` at ``x = 11``. The expansion ratio is
``H / h = 3`` and the step height ``s = (H - h) / 2 = 1/3`` equals the conduit width.

Reynolds number. ``re`` is based on the mean inlet velocity ``U = 1`` and the conduit width
``h``: ``Re_h = U h / nu``, the scaling of Drikakis (1997) and Battaglia et al. (1997); the
model's viscosity is then ``nu = h / re`` and its own Reynolds number (``Physics.re``, on the
unit length H) is ``Re_H = re / h = 3 re``. Other scalings in the literature:

- ``Re_Fearn = U_max (h / 2) / nu = (3/4) Re_h`` (peak velocity of the developed inlet
  parabola, inlet half-width: Fearn, Mullin & Cliffe 1990);
- ``Re_Durst = U_max h / nu = (3/2) Re_h`` (Durst, Pereira & Tropea 1993).

With ``Re_h = 250`` (the paper's value; ``Re_Fearn = 187.5``) the 2-D flow is far past the
symmetry-breaking pitchfork of the 1:3 expansion (``Re_Fearn = 40.45``). Read as ``Re_H = 250``
instead (``Re_h = 83``, ``Re_Fearn = 62.5``; ``re=250 / 3``) the asymmetry grows slowly and the
flow settles into one long and one short zone: 3.42 and 1.23 H past the step at t = 100-120 on
660 x 60 (3.35 and 1.23 at t = 80; 330 x 30 gives 3.32 and 1.22 at t = 80).
Measured (``validation/strait_expansion.py``, 660 x 60): with the default perturbation the
first recirculation zones on the south and north walls end 2.95 and 1.15 H past the step at
t = 6, 2.94 and 2.25 at t = 10, 4.76 and 5.10 at t = 20; from t = 60 to 120 the north wall's
stays at 1.57 while the south wall's grows from 2.86 to 5.33 (a long second zone on the north
wall reaching the outflow): one long and one short zone.

Symmetry breaking (the paper: "a small initial perturbation on the flow in the narrow conduit
region"). The initial state is the potential flow of the inflow (the projection of rest) plus
one eddy in the conduit, the flow of the streamfunction
``psi = perturbation * (h / pi) * sin^2(pi x / l) * sin^2(pi (y - y_lo) / h)`` for ``0 <= x <= l``,
``y_lo <= y <= y_lo + h`` (``l = 1`` the conduit's length, ``h = 1/3`` its width, ``y_lo = 1/3``
its south wall): ``u = dpsi/dy`` is ``perturbation`` faster than the inflow near the south wall
and as much slower near the north one, ``v = -dpsi/dx`` a third of that, and both vanish on the
walls and at the conduit's two ends. It is taken on the faces as the discrete curl of psi on the
cell corners, so its divergence is zero cell by cell and the projection keeps it whole. With
the default 0.05 (5 % of the inflow) the jet on 660 x 60 cells is 25 % asymmetric at t = 6 and
73 % at t = 10 (the largest ``|u(x, y) - u(x, 1 - y)|`` over the largest ``|u|`` for
``1.5 <= x <= 6``, ``validation/strait_symmetry.py``; 4 % and 20 % with the earlier transverse
bump of the same amplitude, which the projection mostly removed); ``-perturbation`` gives the
mirror image (to 2e-13) and 0 a flow symmetric to round-off.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields, replace

import numpy as np
import xarray as xr

from oceanreach.errors import InvalidInput
from oceanreach.grid import Grid
from oceanreach.ocean.boundaries import Boundaries, Boundary
from oceanreach.ocean.model import OceanModel
from oceanreach.ocean.parameters import MAX_CELLS, MAX_N, Numerics, Physics

__all__ = ["StraitModel", "StraitSetup", "flux_through", "reattachment_lengths", "strait", "strait_grid"]


@dataclass(frozen=True, kw_only=True)
class StraitSetup:
    """Parameters of the strait configuration (all nondimensional).

    Parameters
    ----------
    n : int
        Cells per unit length, the same along x and y (60: 660 x 60 cells, the paper's grid).
        ``n * conduit_width`` and ``n * conduit_length`` must be whole numbers of cells.
    re : float
        Reynolds number ``U h / nu`` (mean inlet velocity, conduit width); see the module doc.
    dt : float
        Fixed time step (the paper's 2e-3; CFL ``U_max dt (1/dx + 1/dy)`` = 0.36 at n = 60 with
        a jet of speed 1.5).
    perturbation : float
        Amplitude of the initial eddy in the conduit (velocity units, see the module doc; its
        sign picks the side the jet breaks to, 0 keeps the flow symmetric up to round-off).
    skew : float
        A steady odd tilt of the inflow, ``U (1 + skew sin(2π (y - y_lo) / h))`` (its flux is
        ``U h`` whatever the skew): a lasting asymmetry, where the initial eddy is flushed out.
    spinup : float
        Time run from the initial state before the clock starts: the model's t = 0 is then a
        developed flow (with ``re = 250 / 3``, ``spinup = 100`` starts from the steady long/short
        state). 0: the clock starts at the initial state.
    t_end : float
        Default end time of :meth:`StraitModel.run` (the paper releases vehicles at t = 6).
    length : float
        Length of the domain, the conduit included (11: 10 units past the expansion).
    conduit_length, conduit_width : float
        The inlet conduit, centred on ``y = 1/2`` (1 and 1/3).
    inflow : float
        The uniform inflow speed ``U`` (1).
    """

    n: int = 60
    re: float = 250.0
    dt: float = 2e-3
    perturbation: float = 0.05
    skew: float = 0.0
    spinup: float = 0.0
    t_end: float = 12.0
    length: float = 11.0
    conduit_length: float = 1.0
    conduit_width: float = 1.0 / 3.0
    inflow: float = 1.0

    def __post_init__(self) -> None:
        n = self.n
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 6 <= n <= MAX_N:
            raise InvalidInput(f"strait n = {str(n)[:20]}: must be an integer from 6 to {MAX_N} "
                               "(cells per unit length)")
        for name in ("re", "dt", "t_end", "length", "conduit_length", "conduit_width", "inflow"):
            _number(name, getattr(self, name), positive=True)
        _number("perturbation", self.perturbation, positive=False)
        _number("skew", self.skew, positive=False)
        _number("spinup", self.spinup, positive=False)
        if self.spinup < 0:
            raise InvalidInput(f"strait spinup = {self.spinup!r}: must be >= 0")
        if abs(self.skew) >= 1.0:
            raise InvalidInput(f"strait skew = {self.skew!r}: must be in (-1, 1) (the inflow stays positive)")
        if not self.conduit_width < 1.0:
            raise InvalidInput(f"strait conduit_width = {self.conduit_width!r}: must be < 1 (H)")
        if not self.conduit_length < self.length:
            raise InvalidInput(f"strait conduit_length = {self.conduit_length!r}: must be < "
                               f"length = {self.length!r}")
        for name in ("conduit_width", "conduit_length", "length"):
            cells = getattr(self, name) * n
            if abs(cells - round(cells)) > 1e-9 or round(cells) < 2:
                raise InvalidInput(f"strait {name} = {getattr(self, name)!r}: must be a whole number "
                                   f"(>= 2) of cells 1/n = 1/{n} (got {cells:g} cells)")
        if self.length * n * n > MAX_CELLS:
            raise InvalidInput(f"strait length = {self.length:g} with n = {n}: {self.length * n * n:.3g} "
                               f"cells, more than the model's {MAX_CELLS:.3g}")
        band = (1.0 - self.conduit_width) / 2 * n  # land rows below the conduit
        if abs(band - round(band)) > 1e-9:
            raise InvalidInput(f"strait conduit_width = {self.conduit_width!r} with n = {n}: the "
                               "land on each side must be a whole number of cells")

    @property
    def shape(self) -> tuple[int, int]:
        """``(nx, ny)`` cells."""
        return round(self.length * self.n), self.n

    @property
    def conduit_rows(self) -> tuple[int, int]:
        """First and one-past-last cell rows of the conduit."""
        lo = round((1.0 - self.conduit_width) / 2 * self.n)
        return lo, self.n - lo


def _number(name: str, value, *, positive: bool) -> None:
    try:
        ok = bool(np.isfinite(float(value))) and not isinstance(value, bool)
    except (TypeError, ValueError):
        ok = False
    if not ok or (positive and float(value) <= 0):
        need = "a finite number > 0" if positive else "a finite number"
        raise InvalidInput(f"strait {name} = {value!r}: must be {need}")


def strait_grid(setup: StraitSetup) -> Grid:
    """The grid with the land blocks beside the conduit, ``land`` shape (ny, nx)."""
    nx, ny = setup.shape
    lo, hi = setup.conduit_rows
    land = np.zeros((ny, nx), dtype=bool)
    ncond = round(setup.conduit_length * setup.n)
    land[:lo, :ncond] = True
    land[hi:, :ncond] = True
    return Grid(x=(0.0, setup.length), y=(0.0, 1.0), shape=(nx, ny), land=land)


def _initial_faces(grid: Grid, setup: StraitSetup) -> tuple[np.ndarray, np.ndarray]:
    """The conduit's initial eddy on the u faces (ny, nx + 1) and v faces (ny + 1, nx): the
    discrete curl of the streamfunction of the module doc on the cell corners, so that its
    divergence is zero cell by cell and the projection of the initial state keeps it whole."""
    y_lo = (1.0 - setup.conduit_width) / 2
    h, length = setup.conduit_width, setup.conduit_length
    X, Y = np.meshgrid(grid.xf, grid.yf)
    inside = (X <= length) & (Y >= y_lo) & (Y <= y_lo + h)
    psi = np.where(inside, setup.perturbation * h / np.pi * np.sin(np.pi * X / length) ** 2
                   * np.sin(np.pi * (Y - y_lo) / h) ** 2, 0.0)
    return np.diff(psi, axis=0) / grid.dy, -np.diff(psi, axis=1) / grid.dx


class StraitModel(OceanModel):
    """:class:`OceanModel` of the strait, with its :class:`StraitSetup` and a default ``t_end``."""

    def __init__(self, setup: StraitSetup) -> None:
        grid = strait_grid(setup)
        lo, hi = setup.conduit_rows
        y_lo, y_hi = grid.yf[lo], grid.yf[hi]
        speed = setup.inflow

        skew = setup.skew
        width = y_hi - y_lo

        def profile(y: np.ndarray) -> np.ndarray:
            # uniform across the conduit, tilted by an odd (flux-free) skew; the land rows are
            # masked by the frame anyway
            tilt = 1.0 + skew * np.sin(2.0 * np.pi * (y - y_lo) / width)
            return np.where((y > y_lo) & (y < y_hi), speed * tilt, 0.0)

        boundaries = Boundaries(west=Boundary(kind="inflow", profile=profile),
                                east=Boundary(kind="outflow"))
        u0, v0 = _initial_faces(grid, setup)
        super().__init__(grid=grid, boundaries=boundaries, physics=Physics(re=setup.re / setup.conduit_width),
                         numerics=Numerics(dt=setup.dt), u=u0, v=v0)
        self.setup = setup
        if setup.spinup > 0:
            super().run(setup.spinup)
            self.state = replace(self.state, t=0.0, step=0)

    def attrs(self) -> dict:
        out = super().attrs()
        out.update({f"strait_{k}": float(v) for k, v in asdict(self.setup).items()})
        out["strait_reynolds_scales"] = ("strait_re = U h / nu (mean inflow speed U, conduit width "
                                         "h); physics_re = U H / nu = strait_re / h; "
                                         "Re_Fearn = U_max (h/2) / nu = 0.75 strait_re")
        return out

    def run(self, t_end: float | None = None, save_every: float | None = None, *,
            progress=None) -> xr.Dataset:
        """:meth:`OceanModel.run` to ``t_end`` (default ``setup.t_end``)."""
        return super().run(self.setup.t_end if t_end is None else t_end, save_every, progress=progress)


def strait(**overrides) -> StraitModel:
    """The strait of Section 5.2, ready to run from its perturbed initial state.

    Parameters
    ----------
    **overrides
        Fields of :class:`StraitSetup` (``n``, ``re``, ``dt``, ``perturbation``, ``t_end``,
        ``length``, ``conduit_length``, ``conduit_width``, ``inflow``).

    Raises
    ------
    InvalidInput
        An unknown key or an invalid value (the message names the key).

    >>> ds = strait(n=24, t_end=1.0).run(save_every=0.5)   # 264 x 24 cells
    """
    names = [f.name for f in fields(StraitSetup)]
    unknown = sorted(set(overrides) - set(names))
    if unknown:
        raise InvalidInput(f"strait: unknown parameter {unknown[0]!r}; valid: {', '.join(names)}")
    return StraitModel(replace(StraitSetup(), **overrides))


#: runs cached before the conduit's eddy (the earlier transverse bump) are not reused
strait.revision = 2


def _crossings(x: np.ndarray, u: np.ndarray) -> list[tuple[float, float]]:
    """``(start, end)`` of the intervals where ``u < 0`` along ``x`` (linear crossings)."""
    neg = u < 0.0
    zones, start = [], None
    for i in range(x.size):
        if neg[i] and start is None:
            start = x[0] if i == 0 else x[i - 1] - u[i - 1] * (x[i] - x[i - 1]) / (u[i] - u[i - 1])
        if not neg[i] and start is not None:
            end = x[i - 1] - u[i - 1] * (x[i] - x[i - 1]) / (u[i] - u[i - 1])
            zones.append((float(start), float(end)))
            start = None
    if start is not None:
        zones.append((float(start), float(x[-1])))
    return zones


def reattachment_lengths(model: StraitModel) -> dict[str, list[tuple[float, float]]]:
    """Recirculation zones along the south and north walls of the channel, past the step.

    The zones are the intervals of reversed flow (``u < 0``) on the row of u faces next to each
    wall (``dy / 2`` from it), found from ``x = conduit_length``; each is ``(start, end)``
    measured from the step, in units of ``H``. The first zone of each wall starts at the step
    corner and its end is that wall's reattachment length ``x_r``; later zones are secondary
    separation bubbles. Divide by the step height ``s = (1 - h) / 2`` (= h for ratio 3) for
    ``x_r / s``.
    """
    grid, setup = model.grid, model.setup
    ncond = round(setup.conduit_length * setup.n)
    x = grid.xf[ncond + 1:] - setup.conduit_length
    out = {}
    for wall, row in (("south", 0), ("north", grid.ny - 1)):
        u = model.state.u[row, ncond + 1:]
        out[wall] = _crossings(x, u)
    return out


def flux_through(model: StraitModel, column: int) -> float:
    """Volume flux ``sum(u dy)`` through the x-faces of ``column`` (velocity x length)."""
    return float(np.sum(model.state.u[:, column]) * model.grid.dy)

