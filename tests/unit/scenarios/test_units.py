"""Quantities with units in scenario files, and SI scenarios."""

import re

import pytest

from oceanreach.errors import InvalidInput
from oceanreach.scenarios.schema import ScenarioError, validate
from oceanreach.scenarios.units import quantity


@pytest.mark.parametrize(("text", "dimension", "si"), [
    ("27 cm/s", "speed", 0.27), ("0.5 m/s", "speed", 0.5), ("1 kn", "speed", 1852 / 3600),
    ("3.6 km/h", "speed", 1.0), ("20 km", "length", 20e3), ("1 nmi", "length", 1852.0),
    ("38.5 days", "time", 38.5 * 86400), ("5 min", "time", 300.0), ("2 h", "time", 7200.0),
    ("1e3 m", "length", 1000.0), ("-0.2 m/s", "speed", -0.2), (12, "time", 12.0),
    ("0.5 kt", "speed", 0.5 * 1852 / 3600), ("1 knot", "speed", 1852 / 3600), ("25 cm s-1", "speed", 0.25),
    ("1 week", "time", 7 * 86400), ("30 minutes", "time", 1800.0), ("1.5 hr", "time", 5400.0),
    ("5 kilometers", "length", 5e3), ("20 NM", "length", 20 * 1852.0), ("3 km / day", "speed", 3e3 / 86400),
])
def test_si_quantities(text, dimension, si):
    assert quantity(text, dimension, "SI") == pytest.approx(si, rel=1e-15)


@pytest.mark.parametrize(("value", "system", "message"), [
    ("25 cm/s", "nondimensional", "this scenario is nondimensional"),
    ("25 furlongs", "SI", "'furlongs' is not a speed unit ([length]); give a speed such as '25 cm/s'"),
    ("20 kmh", "SI", "unknown unit 'kmh'; give a speed such as '25 cm/s', '0.5 kt', '0.3 m s-1'"),
    ("5 )m", "SI", "unknown unit ')m'"),
    ("fast", "SI", "need a number (in SI units, or with a unit such as '25 cm/s', '0.5 kt', '0.3 m s-1')"),
    (True, "SI", "need a number"),
    ("nan", "SI", "need a number"),
    (float("inf"), "nondimensional", "need a finite number"),
])
def test_bad_quantities(value, system, message):
    with pytest.raises(InvalidInput, match=re.escape(message)):
        quantity(value, "speed", system, "vehicles[0].speed")


def test_an_si_scenario_converts_once():
    spec = validate({
        "name": "si", "units": "SI",
        "domain": {"x": [0, "100 km"], "y": [0, "50 km"], "resolution": "1 km"},
        "flow": {"kind": "uniform", "u": "10 cm/s"},
        "vehicles": [{"name": "g", "start": ["10 km", "25 km"], "goal": ["90 km", "25 km"],
                      "speed": "25 cm/s", "release": "1 day"}],
    })
    v = spec.vehicles[0]
    assert spec.domain.x == (0.0, 1e5) and spec.domain.resolution == 1e3
    assert v.start == (1e4, 2.5e4) and v.speed == 0.25 and v.release == 86400.0
    assert spec.flow.u == pytest.approx(0.1)
    with pytest.raises(ScenarioError,
                       match=r"^scenario: flow.u = '10 knots per hour': 'knots per hour' is not a speed"):
        validate({**spec.model_dump(), "flow": {"kind": "uniform", "u": "10 knots per hour"}})
