"""Positions written by people: ``"9°57'N 129°3'E"`` and friends, parsed to ``(lon, lat)``.

Accepted forms (see :func:`parse_position`):

* a pair of numbers ``[lon, lat]`` (list, tuple or array), degrees east and north;
* a string of two bare decimal numbers, ``"129.05, 9.95"`` or ``"129.05 9.95"``, also read as
  **lon, lat** — the order of GeoJSON and of the planner's ``(x, y)``, the same as the list form.
  (A string such as ``"9.95, 129.05"`` in the lat, lon order of ISO 6709 is refused with a
  hint, since its "latitude" is beyond 90°; when both numbers are within ±90° the order cannot be
  told from the values, so it is never guessed);
* hemisphere letters, in either order of latitude and longitude, before or after each value:
  ``"9°57'N 129°3'E"``, ``"9°57′N, 129°03′E"``, ``"9 57 N 129 3 E"``, ``"9.95N 129.05E"``,
  ``"N 9° 57.5' E 129° 3'"``, ``"9°57'30\"N 129°3'0\"E"`` (degrees, minutes, seconds; with
  letters, values are unsigned).
"""

from __future__ import annotations

import re

import numpy as np

from oceanreach.errors import InvalidInput

__all__ = ["format_position", "parse_position"]

_EXAMPLES = "e.g. [129.05, 9.95] (lon, lat), \"9°57'N 129°03'E\" or \"9.95N 129.05E\""

# Typographic variants of the degree, minute and second marks, mapped to ° ' ".
_MARKS = str.maketrans({"º": "°", "˚": "°", "′": "'", "’": "'", "‘": "'", "´": "'", "`": "'",
                        "″": '"', "“": '"', "”": '"'})
_TOKEN = re.compile(
    r"""\s*(?:
        (?P<num>[+-]?(?:\d+(?:\.\d*)?|\.\d+))\s*(?P<mark>°|''|'|"|d(?![a-z]))?
      | (?P<hemi>[NSEW])(?![A-Z])
      | (?P<sep>[,;/])
    )""",
    re.VERBOSE | re.IGNORECASE,
)
_UNIT = {"°": 0, "d": 0, "'": 1, "''": 2, '"': 2}


def _fail(field: str, value, why: str) -> InvalidInput:
    return InvalidInput(f"{field} = {value!r}: {why}; write a position as {_EXAMPLES}")


def _tokens(field: str, text: str) -> list[tuple[str, str, str | None]]:
    """``(kind, text, mark)`` tokens; kinds ``num``, ``hemi``, ``sep``."""
    out, pos, s = [], 0, text.translate(_MARKS).strip()
    while pos < len(s):
        m = _TOKEN.match(s, pos)
        if m is None or m.end() == pos:
            raise _fail(field, text, f"cannot read {s[pos:].strip()!r}")
        pos = m.end()
        if m.group("num") is not None:
            mark = m.group("mark")
            out.append(("num", m.group("num"), mark.lower() if mark else None))
        elif m.group("hemi") is not None:
            out.append(("hemi", m.group("hemi").upper(), None))
        else:
            out.append(("sep", m.group("sep"), None))
    return out


def _angle(field: str, text: str, parts: list[tuple[str, str | None]]) -> float:
    """Degrees from 1-3 unsigned numbers (degrees, minutes, seconds), marked or in order."""
    if not 1 <= len(parts) <= 3:
        raise _fail(field, text,
                    f"{len(parts)} numbers for one coordinate (need degrees [minutes [seconds]])")
    units = [_UNIT[mark] if mark else i for i, (_, mark) in enumerate(parts)]
    if units != list(range(len(parts))):
        raise _fail(field, text, "degrees, minutes and seconds must come in that order")
    values = [float(v) for v, _ in parts]
    if any(v.startswith(("+", "-")) for v, _ in parts):
        raise _fail(field, text, "with hemisphere letters the values take no sign (write 9.5S, not -9.5N)")
    for i, (unit, v) in enumerate(zip(("minutes", "seconds"), values[1:], strict=False), start=1):
        if not v < 60:
            raise _fail(field, text, f"{unit} = {v:g} must be below 60")
        if values[i - 1] != int(values[i - 1]):
            raise _fail(field, text, "only the last of degrees, minutes, seconds may have decimals")
    return values[0] + sum(v / 60.0**i for i, v in enumerate(values[1:], start=1))


def _lettered(field: str, text: str, tokens) -> tuple[float, float]:
    """Two coordinates, each a group of numbers with a hemisphere letter before or after it."""
    tokens = [t for t in tokens if t[0] != "sep"]
    leading = tokens[0][0] == "hemi"
    if not leading and tokens[-1][0] != "hemi":
        raise _fail(field, text, "put each hemisphere letter right after (or before) its value")
    groups, current, letters = [], [], []
    for kind, tok, mark in tokens:
        if kind == "hemi":
            if leading and current:
                groups.append(current)
                current = []
            letters.append(tok)
            if not leading:
                groups.append(current)
                current = []
        else:
            current.append((tok, mark))
    if leading:
        groups.append(current)
    if len(letters) != 2 or any(not g for g in groups):
        raise _fail(field, text, "need one value with each of two hemisphere letters (N or S, E or W)")
    out = {}
    for letter, group in zip(letters, groups, strict=True):
        axis = "lat" if letter in "NS" else "lon"
        if axis in out:
            raise _fail(field, text, f"two {'latitudes' if axis == 'lat' else 'longitudes'} given")
        out[axis] = _angle(field, text, group) * (-1.0 if letter in "SW" else 1.0)
    return out["lon"], out["lat"]


def _checked(field: str, value, lon: float, lat: float, *, bare: bool) -> tuple[float, float]:
    if not (np.isfinite(lon) and np.isfinite(lat)):
        raise _fail(field, value, "coordinates must be finite")
    if not -90 <= lat <= 90:
        hint = ""
        if bare and -90 <= lon <= 90 and -180 <= lat <= 180:
            hint = f" (bare numbers are read as lon, lat: did you mean [{lat:g}, {lon:g}]?)"
        raise _fail(field, value, f"latitude {lat:g} is outside [-90, 90]{hint}")
    if not -180 <= lon <= 180:
        raise _fail(field, value, f"longitude {lon:g} is outside [-180, 180]")
    return float(lon), float(lat)


def parse_position(value, field: str = "start") -> tuple[float, float]:
    """Read a position given as numbers or as text.

    Parameters
    ----------
    value : sequence of two numbers, or str
        ``[lon, lat]`` in degrees, or a string in one of the forms of the module notes. A string
        of two bare numbers is also ``lon, lat``; with hemisphere letters either order works.
    field : str
        Name of the input, for error messages (``"start"``, ``"goal"``, ...).

    Returns
    -------
    (float, float)
        ``(lon, lat)`` in degrees east and north, lon in [-180, 180], lat in [-90, 90].

    Raises
    ------
    InvalidInput
        Naming ``field``, the value, what was wrong, and an accepted example.
    """
    if isinstance(value, str):
        tokens = _tokens(field, value)
        if not tokens:
            raise _fail(field, value, "empty")
        if any(kind == "hemi" for kind, _, _ in tokens):
            lon, lat = _lettered(field, value, tokens)
            return _checked(field, value, lon, lat, bare=False)
        nums = [(tok, mark) for kind, tok, mark in tokens if kind == "num"]
        if len(nums) != 2 or any(mark not in (None, "°", "d") for _, mark in nums):
            raise _fail(field, value,
                        "without hemisphere letters, give exactly two decimal numbers (lon, lat)")
        lon, lat = (float(tok) for tok, _ in nums)
        return _checked(field, value, lon, lat, bare=True)
    if isinstance(value, bytes | dict):
        raise _fail(field, value, f"a {type(value).__name__} is not a position")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise _fail(field, value, "need two numbers [lon, lat] or a string") from None
    if arr.shape != (2,):
        raise _fail(field, value, f"need exactly two numbers [lon, lat], got shape {arr.shape}")
    return _checked(field, value, float(arr[0]), float(arr[1]), bare=True)


def _dm(value: float, decimals: int) -> tuple[int, str]:
    """Whole degrees and minutes text of ``|value|``, rounded once (59.96' carries to the degree)."""
    scale = 10**decimals
    ticks = round(abs(value) * 60 * scale)
    degrees, minute_ticks = divmod(ticks, 60 * scale)
    width = 2 + (decimals + 1 if decimals else 0)
    return degrees, f"{minute_ticks / scale:0{width}.{decimals}f}"


def format_position(lon: float, lat: float, decimals: int = 1) -> str:
    """A position as degrees and decimal minutes, latitude first: ``"9°57.0'N 129°03.0'E"``.

    Parameters
    ----------
    lon, lat : float
        Degrees east and north.
    decimals : int
        Decimals of the minutes (1: 0.1' ≈ 185 m; 3: ≈ 2 m).

    Returns
    -------
    str
        Readable back by :func:`parse_position`.
    """
    lon, lat = _checked("position", (lon, lat), float(lon), float(lat), bare=True)
    lat_d, lat_m = _dm(lat, decimals)
    lon_d, lon_m = _dm(lon, decimals)
    ns = "S" if lat < 0 and (lat_d or float(lat_m)) else "N"
    ew = "W" if lon < 0 and (lon_d or float(lon_m)) else "E"
    return f"{lat_d}°{lat_m}'{ns} {lon_d}°{lon_m}'{ew}"
