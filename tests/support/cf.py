"""The IOOS compliance checker's CF-1.8 verdict on a NetCDF file."""

from __future__ import annotations

import json
import tempfile
import warnings
from pathlib import Path

#: the checker's warnings a file of ours may keep, each explained in docs/scenarios.md: node
#: coordinates of the fronts (which CF 7.5 requires to have an axis X/Y) read as longitude and
#: latitude, and the check that a geometry's data variable carries the node dimension (CF 7.5
#: puts the instance dimension, that of node_count, on the data variable)
EXPLAINED = (
    "latitude variable 'front_y' should define valid units for latitude",
    "longitude variable 'front_x' should define valid units for longitude",
    "Parent variable 'front_time' does not include geometry dimension 'front_node' used in "
    "geometry variable 'front_geometry'",
)


def cf_verdict(path) -> dict:
    """``{"errors": [...], "warnings": [...]}``: the messages of the high-priority checks,
    and of the medium-priority ones not in :data:`EXPLAINED`."""
    with warnings.catch_warnings():  # (its own deprecations, of checkers not used here)
        warnings.simplefilter("ignore", DeprecationWarning)
        from compliance_checker.runner import CheckSuite, ComplianceChecker

        CheckSuite.load_all_available_checkers()
    with tempfile.TemporaryDirectory() as tmp:
        report = Path(tmp) / "report.json"
        ComplianceChecker.run_checker(str(path), ["cf:1.8"], 0, "normal", output_filename=str(report),
                                      output_format="json")
        doc = json.loads(report.read_text())["cf:1.8"]
    messages = {level: [m for item in doc[level] for m in item["msgs"]]
                for level in ("high_priorities", "medium_priorities")}
    return {"errors": messages["high_priorities"],
            "warnings": [m for m in messages["medium_priorities"] if m not in EXPLAINED]}
