"""The vehicle's speed and the solve's times, checked against what a solve can represent."""

from __future__ import annotations

import numpy as np

from oceanreach.errors import InvalidInput, shown
from oceanreach.grid import Grid

__all__ = ["MAX_SPEED", "MAX_TIME", "check_speed", "check_speed_and_times"]

#: Largest vehicle speed accepted, in the grid's length unit per time unit of the flow (m/s in
#: SI scenarios, domain lengths per time unit in nondimensional ones): far above any vehicle,
#: and below the speeds whose start front (radius over speed) and time step (a cell over speed)
#: underflow.
MAX_SPEED = 1e6
#: Largest ``|t|`` accepted for the release time and ``t_max`` (31 700 years in seconds): a
#: float64 time there still has a round-off unit of 1.2e-4.
MAX_TIME = 1e12
#: A cell's crossing time must span this many round-off units of the solve's times, or its time
#: steps are lost in their round-off.
TIME_RESOLUTION = 1e6


def check_speed(speed) -> float:
    """``speed`` as a float: finite and > 0."""
    try:
        F = float(speed)
    except (TypeError, ValueError):
        raise InvalidInput(f"speed = {shown(speed)}: need a positive number") from None
    if not (np.isfinite(F) and F > 0.0):
        raise InvalidInput(f"speed = {shown(speed)}: the vehicle speed must be a finite number > 0")
    return F


def check_speed_and_times(grid: Grid, speed, t0, t_max) -> tuple[float, float]:
    """The speed and release time as floats, after checking them (and ``t_max``) against the
    bounds the solve can represent; raises :class:`InvalidInput` naming the field."""
    F = check_speed(speed)
    if F > MAX_SPEED:
        raise InvalidInput(
            f"speed = {shown(speed)}: more than {MAX_SPEED:g}, the largest speed accepted, in the "
            "grid's length unit per time unit of the flow (1e6 m/s in SI units, a million domain "
            "lengths per time unit in nondimensional ones): far above any vehicle, and faster ones "
            "underflow the start front and the time step; check the speed's units")
    t0 = _check_time("t0", t0, "the release time must be finite")
    if t_max is not None:
        try:
            t_max = float(t_max)
        except (TypeError, ValueError):
            raise InvalidInput(f"t_max = {shown(t_max)}: need a number") from None
        if not t_max > t0:
            raise InvalidInput(f"t_max = {t_max!r}: must be later than t0 = {t0!r}")
        _check_time("t_max", t_max, f"need a finite time, |t_max| <= {MAX_TIME:g}")
    _check_resolution(grid, F, t0, t_max)
    return F, t0


def _check_time(name: str, t, not_finite: str) -> float:
    try:
        value = float(t)
    except (TypeError, ValueError):
        raise InvalidInput(f"{name} = {shown(t)}: need a number") from None
    if not np.isfinite(value):
        raise InvalidInput(f"{name} = {shown(t)}: {not_finite}")
    if abs(value) > MAX_TIME:
        raise InvalidInput(
            f"{name} = {shown(t)}: more than {MAX_TIME:g} from t = 0, the largest |{name}| accepted "
            f"(31 700 years in seconds; further out a float64 time keeps too few digits for the "
            "time steps): shift the time origin")
    return value


def _check_resolution(grid: Grid, F: float, t0: float, t_max) -> None:
    # a time step (at most a cell's crossing time) must not vanish in the round-off of the
    # times it is added to
    cell = min(grid.dx, grid.dy) / F
    latest = max(abs(t0), abs(t_max) if t_max is not None else 0.0)
    ulp = float(np.spacing(latest))
    if cell < TIME_RESOLUTION * ulp:
        raise InvalidInput(
            f"speed = {F!r} with t0 = {t0:g}: a cell is crossed in min(dx, dy) / speed = {cell:.3g}, "
            f"less than a million round-off units of the solve's times ({ulp:.3g} each at |t| = "
            f"{latest:g}), so its time steps would be lost in round-off: release nearer t = 0 "
            "(shift the time origin), or use larger cells or a slower speed")
