"""Quantities in scenario files: a plain number in the scenario's units, or a number and a unit.

A scenario is either ``nondimensional`` (every quantity a plain number, in the units of its
flow) or ``SI`` (metres, seconds, metres per second inside). In an SI scenario a quantity may
carry its unit, ``"27 cm/s"``, ``"0.5 kt"``, ``"25 cm s-1"``, ``"20 NM"``, ``"1 week"``; it is
converted once, here, by pint with the UDUNITS spellings of cf_xarray's registry (the one that
reads the units of current files too), ``NM`` being the nautical mile.

>>> quantity("27 cm/s", "speed", "SI", "vehicles[0].speed")
0.27
"""

from __future__ import annotations

import math
import re
from typing import Literal

from oceanreach.errors import InvalidInput, shown

__all__ = ["Dimension", "System", "factor", "plain", "quantity", "registry"]

Dimension = Literal["length", "speed", "time"]
System = Literal["nondimensional", "SI"]

#: the SI unit of each dimension
SI = {"length": "m", "speed": "m/s", "time": "s"}
EXAMPLES = {"length": "'20 km', '5 NM', '500 m'", "speed": "'25 cm/s', '0.5 kt', '0.3 m s-1'",
            "time": "'2 days', '1 week', '12 h', '30 minutes'"}
#: the largest magnitude of a quantity, and where it comes from
LIMITS = {
    ("SI", "speed"): (25.0, "m/s", "faster than any vehicle or current this planning is for: "
                      "gliders fly 0.2–0.5 m/s, AUVs 1–3 m/s, the fastest tidal currents about 10 m/s"),
    ("SI", "length"): (4.0e7, "m", "longer than the Earth's circumference"),
    ("SI", "time"): (3.2e8, "s", "more than ten years from t = 0"),
}
#: nondimensional quantities are of order one (lengths in units of the domain, times in the
#: flow's time scale); a million bounds them well inside double precision
NONDIMENSIONAL_LIMIT = 1.0e6
#: spellings of the field that pint does not know, as whole words
_ALIASES = {"NM": "nmi"}

_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S.*?)?\s*$")


def quantity(value, dimension: Dimension, system: System, where: str | None = None) -> float:
    """``value`` in the SI unit of ``dimension`` (or as given, in a nondimensional scenario).

    Parameters
    ----------
    value : float or str
        A number, or (SI scenarios) a string ``"<number> <unit>"``, any unit of the dimension
        that pint (UDUNITS spellings) reads.
    dimension : {"length", "speed", "time"}
    system : {"nondimensional", "SI"}
    where : str, optional
        The key path, for the error message (which then starts with ``"<where> = <value>: "``).

    Raises
    ------
    InvalidInput
        Not a finite number, an unknown unit, or a unit in a nondimensional scenario.
    """
    pre = "" if where is None else f"{where} = {shown(value)}: "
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
            out = _convert(number, unit, dimension, pre)
    else:
        raise InvalidInput(f"{pre}need a number{_hint(dimension, system)}")
    if not math.isfinite(out):
        raise InvalidInput(f"{pre}need a finite number")
    _check_range(out, dimension, system, pre)
    return out


def _check_range(value: float, dimension: str, system: str, pre: str) -> None:
    if system == "SI":
        limit, unit, why = LIMITS[(system, dimension)]
    else:
        limit, unit, why = NONDIMENSIONAL_LIMIT, "", "nondimensional values are of order one"
    if abs(value) > limit:
        raise InvalidInput(f"{pre}beyond ±{limit:g}{' ' + unit if unit else ''} ({why})")


def plain(value, where: str | None = None) -> float:
    """A plain number (no unit) of order one: finite, at most :data:`NONDIMENSIONAL_LIMIT`."""
    pre = "" if where is None else f"{where} = {shown(value)}: "
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise InvalidInput(f"{pre}need a number")
    try:
        out = float(value)
    except ValueError:
        raise InvalidInput(f"{pre}need a number") from None
    if not math.isfinite(out):
        raise InvalidInput(f"{pre}need a finite number")
    if abs(out) > NONDIMENSIONAL_LIMIT:
        raise InvalidInput(f"{pre}beyond ±{NONDIMENSIONAL_LIMIT:g} (a parameter of order one)")
    return out


def _hint(dimension: str, system: str) -> str:
    if system == "SI":
        return f" (in SI units, or with a unit such as {EXAMPLES[dimension]})"
    return ""


def registry():
    """The unit registry: pint with the UDUNITS spellings (cf_xarray's), shared with xarray."""
    from cf_xarray.units import units

    return units


def factor(unit: str, to: str) -> float | None:
    """How many ``to`` one ``unit`` is (``unit`` in UDUNITS or pint spelling, ``NM`` the
    nautical mile); None when ``unit`` is not a unit pint reads. Raises pint's
    ``DimensionalityError`` when it is one of another dimension."""
    import tokenize

    import pint

    ureg = registry()
    spelled = re.sub(r"\b\w+\b", lambda m: _ALIASES.get(m.group(0), m.group(0)), unit)
    try:
        parsed = ureg.Unit(spelled)
    except (pint.errors.PintError, tokenize.TokenError, SyntaxError, AttributeError, ValueError,
            TypeError, AssertionError):
        return None
    return float(ureg.Quantity(1.0, parsed).to(to).magnitude)


def _convert(number: float, unit: str, dimension: str, pre: str) -> float:
    import pint

    try:
        scale = factor(unit, SI[dimension])
    except pint.errors.DimensionalityError as exc:
        raise InvalidInput(f"{pre}{unit!r} is not a {dimension} unit ({exc.dim1}); give a "
                           f"{dimension} such as {EXAMPLES[dimension]}") from None
    if scale is None:
        raise InvalidInput(f"{pre}unknown unit {unit!r}; give a {dimension} such as "
                           f"{EXAMPLES[dimension]}")
    return number * scale
