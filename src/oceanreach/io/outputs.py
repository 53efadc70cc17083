"""Output files, written atomically: a crash leaves no half-written file."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Sequence

import numpy as np

from oceanreach.files import atomic_write
from oceanreach.planning.route import Route

__all__ = ["atomic_write", "write_routes_csv", "write_summary"]


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def write_summary(path, *, scenario: str, units: dict, routes: Sequence[Route], **extra) -> dict:
    """``summary.json``: scenario, units, and per vehicle name, start, goal, speed, t0,
    arrival_time, duration, length (plus miss distance)."""
    doc = {"scenario": scenario, "units": units,
           "vehicles": [r.summary() for r in routes], **extra}
    doc = _jsonable(doc)
    with atomic_write(path) as fh:
        json.dump(doc, fh, indent=2)
        fh.write("\n")
    return doc


def write_routes_csv(path, routes: Sequence[Route]) -> None:
    """``routes.csv`` with header ``vehicle,t,x,y,heading`` (heading in radians from +x)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["vehicle", "t", "x", "y", "heading"])
    for r in routes:
        for t, (x, y), h in zip(r.t, r.xy, r.heading, strict=True):
            w.writerow([r.name, f"{t:.10g}", f"{x:.10g}", f"{y:.10g}", f"{h:.10g}"])
    with atomic_write(path) as fh:
        fh.write(buf.getvalue())
