"""Quantities in scenario files: a plain number in the scenario's units, or a number and a unit.

A scenario is either ``nondimensional`` (every quantity a plain number, in the units of its
flow) or ``SI`` (metres, seconds, metres per second inside). In an SI scenario a quantity may
carry its unit, ``"27 cm/s"``, ``"20 km"``, ``"38.5 days"``; it is converted once, here.

>>> quantity("27 cm/s", "speed", "SI", "vehicles[0].speed")
0.27
"""

from __future__ import annotations

import math
import re
from typing import Literal

from oceanreach.errors import InvalidInput

__all__ = ["UNITS", "Dimension", "System", "quantity"]

Dimension = Literal["length", "speed", "time"]
System = Literal["nondimensional", "SI"]

# factor to the SI unit of the dimension
UNITS: dict[str, dict[str, float]] = {
    "length": {"m": 1.0, "km": 1e3, "cm": 1e-2, "nmi": 1852.0},
    "speed": {"m/s": 1.0, "cm/s": 1e-2, "mm/s": 1e-3, "km/h": 1.0 / 3.6, "kn": 1852.0 / 3600.0,
              "knots": 1852.0 / 3600.0, "km/day": 1e3 / 86400.0},
    "time": {"s": 1.0, "min": 60.0, "h": 3600.0, "hours": 3600.0, "hour": 3600.0, "d": 86400.0,
             "day": 86400.0, "days": 86400.0},
}
EXAMPLES = {"length": "20 km", "speed": "25 cm/s", "time": "2 days"}

_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S.*?)?\s*$")


def quantity(value, dimension: Dimension, system: System, where: str | None = None) -> float:
    """``value`` in the SI unit of ``dimension`` (or as given, in a nondimensional scenario).

    Parameters
    ----------
    value : float or str
        A number, or (SI scenarios) a string ``"<number> <unit>"``; units per dimension in
        :data:`UNITS`.
    dimension : {"length", "speed", "time"}
    system : {"nondimensional", "SI"}
    where : str, optional
        The key path, for the error message (which then starts with ``"<where> = <value>: "``).

    Raises
    ------
    InvalidInput
        Not a finite number, an unknown unit, or a unit in a nondimensional scenario.
    """
    pre = "" if where is None else f"{where} = {value!r}: "
    if isinstance(value, bool):
        raise InvalidInput(f"{pre}need a number{_hint(dimension, system)}")
    if isinstance(value, int | float):
        out = float(value)
    elif isinstance(value, str):
        m = _NUMBER_UNIT.match(value)
        if not m:
            raise InvalidInput(f"{pre}need a number{_hint(dimension, system)}")
        number, unit = float(m.group(1)), m.group(2)
        if unit is None:
            out = number
        elif system == "nondimensional":
            raise InvalidInput(
                f"{pre}this scenario is nondimensional (units: nondimensional); "
                f"give a plain number, or set units: SI to use {unit!r}"
            )
        else:
            table = UNITS[dimension]
            if unit not in table:
                raise InvalidInput(
                    f"{pre}unknown {dimension} unit {unit!r}; valid: {', '.join(table)}"
                )
            out = number * table[unit]
    else:
        raise InvalidInput(f"{pre}need a number{_hint(dimension, system)}")
    if not math.isfinite(out):
        raise InvalidInput(f"{pre}need a finite number")
    return out


def _hint(dimension: str, system: str) -> str:
    if system == "SI":
        return f" (in SI units, or with a unit such as {EXAMPLES[dimension]!r})"
    return ""
