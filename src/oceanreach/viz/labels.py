"""Words for times, durations and speeds in figure labels and titles.

Nondimensional figures write numbers as they are (``t = 8.1``, ``F = 0.2``). Geographic maps
(``geo`` given: SI inside, seconds after the scenario's start date and m/s) write dates in UTC
(``2026-02-07 12:00 UTC``), days after the start (``day 2.5``), durations in days or hours
(``1.5 d``, ``12 hours``) and speeds in cm/s, the unit of the paper's Philippine figures.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "date_text",
    "duration_short",
    "duration_words",
    "fmt",
    "nice_step",
    "speed_text",
    "time_step",
    "when",
]

MINUTE = 60.0
HOUR = 3600.0
DAY = 86400.0

#: Round front spacings of geographic maps, seconds: minutes to months.
_DURATIONS = np.array([10 * MINUTE, 15 * MINUTE, 30 * MINUTE, HOUR, 2 * HOUR, 3 * HOUR, 6 * HOUR,
                       12 * HOUR, DAY, 2 * DAY, 5 * DAY, 10 * DAY, 20 * DAY, 50 * DAY, 100 * DAY])


def fmt(x: float) -> str:
    """A number in at most four significant digits (``0.2``, ``5.765e+05``)."""
    return f"{float(x):.4g}"


def start_date(geo):
    """The date of t = 0 (``numpy.datetime64``) of a geographic frame, or None."""
    return None if geo is None else getattr(geo, "start_date", None)


def date_text(t: float, geo) -> str:
    """The date ``t`` seconds after ``geo.start_date``, to the minute: ``"2026-02-07 12:00 UTC"``."""
    start = np.datetime64(start_date(geo), "ms")
    d = start + np.timedelta64(round(float(t) * 1e3), "ms")
    return str((d + np.timedelta64(30, "s")).astype("datetime64[m]")).replace("T", " ") + " UTC"


def when(t: float, geo=None) -> str:
    """A time for a title: ``"t = 8.1"`` (nondimensional), ``"2026-02-07 12:00 UTC (day 2.5)"``
    (geographic with a start date) or ``"day 2.5"`` (geographic without one)."""
    if geo is None:
        return f"t = {float(t):.3g}"
    day = f"day {float(t) / DAY:.3g}"
    return f"{date_text(t, geo)} ({day})" if start_date(geo) is not None else day


def duration_short(seconds: float) -> str:
    """A short duration for a label along a line: ``"1.5 d"``, ``"12 h"``, ``"30 min"``."""
    s = float(seconds)
    if abs(s) >= DAY * (1 - 1e-9):
        return f"{s / DAY:.3g} d"
    if abs(s) >= HOUR * (1 - 1e-9):
        return f"{s / HOUR:.3g} h"
    return f"{s / MINUTE:.3g} min"


def duration_words(seconds: float) -> str:
    """A duration in words: ``"1 day"``, ``"6.67 days"``, ``"12 hours"``, ``"30 minutes"``."""
    s = float(seconds)
    for size, unit in ((DAY, "day"), (HOUR, "hour"), (MINUTE, "minute")):
        if abs(s) >= size * (1 - 1e-9) or unit == "minute":
            n = f"{s / size:.3g}"
            return f"{n} {unit}" + ("" if n == "1" else "s")
    raise AssertionError("unreachable")


def speed_text(speed: float, geo=None) -> str:
    """A vehicle speed: ``"0.2"`` (nondimensional) or ``"25 cm/s"`` (geographic, from m/s)."""
    return fmt(speed) if geo is None else f"{100.0 * float(speed):.3g} cm/s"


def nice_step(span: float, n: int) -> float:
    """The round number (1, 2, 2.5 or 5 times a power of ten) nearest to ``span / n``."""
    raw = span / n
    exp = np.floor(np.log10(raw))
    candidates = np.array([1.0, 2.0, 2.5, 5.0, 10.0]) * 10.0**exp
    return float(candidates[np.argmin(np.abs(np.log(candidates / raw)))])


def time_step(span: float, n: int, geo=None) -> float:
    """About ``span / n`` rounded: :func:`nice_step` for nondimensional times, a round number of
    minutes, hours or days (seconds) for geographic ones."""
    if geo is None:
        return nice_step(span, n)
    raw = span / n
    return float(_DURATIONS[np.argmin(np.abs(np.log(_DURATIONS / raw)))])
