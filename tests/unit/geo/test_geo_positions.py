"""parse_position and format_position: a catalogue of what people write."""

import numpy as np
import pytest

from oceanreach.errors import InvalidInput
from oceanreach.geo.positions import format_position, parse_position

LON, LAT = 129.05, 9.95  # 9°57'N 129°03'E


@pytest.mark.parametrize(("text", "lonlat"), [
    ([LON, LAT], (LON, LAT)),
    ((LON, LAT), (LON, LAT)),
    (np.array([LON, LAT]), (LON, LAT)),
    ("9°57'N 129°3'E", (LON, LAT)),
    ("9°57′N, 129°03′E", (LON, LAT)),  # typographic primes
    ("9º57’N 129º03’E", (LON, LAT)),  # ordinal sign and apostrophe
    ("9 57 N 129 3 E", (LON, LAT)),
    ("9.95N 129.05E", (LON, LAT)),
    ("9.95n 129.05e", (LON, LAT)),
    ("9.95N129.05E", (LON, LAT)),
    ("129.05E 9.95N", (LON, LAT)),  # longitude first
    ("129°3'E, 9°57'N", (LON, LAT)),
    ("N 9° 57' E 129° 3'", (LON, LAT)),  # letters before the values (GPS style)
    ("N9°57.0' E129°03.0'", (LON, LAT)),
    ("9°57'00\"N 129°03'00\"E", (LON, LAT)),
    ("9°57'00''N 129°03'00''E", (LON, LAT)),
    ("9°57′00″N 129°03′00″E", (LON, LAT)),
    ("9d57'N 129d3'E", (LON, LAT)),
    ("  9.95 N ; 129.05 E ", (LON, LAT)),
    ("9.5S 129.1W", (-129.1, -9.5)),
    ("0°30'S 0°15'W", (-0.25, -0.5)),
    ("129.05, 9.95", (LON, LAT)),  # bare numbers: lon, lat
    ("129.05 9.95", (LON, LAT)),
    ("-70.5, -33.25", (-70.5, -33.25)),
    ("129.05°, 9.95°", (LON, LAT)),
    ("90N 180E", (180.0, 90.0)),
])
def test_accepted(text, lonlat):
    lon, lat = parse_position(text)
    assert lon == pytest.approx(lonlat[0], abs=1e-12) and lat == pytest.approx(lonlat[1], abs=1e-12)
    assert isinstance(lon, float) and isinstance(lat, float)


@pytest.mark.parametrize(("value", "why"), [
    ("-9.5, 129.1", "did you mean [129.1, -9.5]"),  # lat, lon order: refused with the fix
    ("9.95, 129.05", "latitude 129.05"),
    ("9.5N", "two hemisphere letters"),
    ("9.5N 10S", "two latitudes"),
    ("129E 130W", "two longitudes"),
    ("-9.5N 129E", "take no sign"),
    ("9 57 61 N 129 3 E", "below 60"),
    ("9 61 N 129 3 E", "below 60"),
    ("9.5 30 N 129 E", "only the last"),
    ("57' 9° N 129 E", "in that order"),
    ("9 57 0 1 N 129 E", "4 numbers"),
    ("95N 129E", "latitude 95"),
    ("9N 190E", "longitude 190"),
    ("9N 129E 5", "right after"),
    ("N9 129E", "two hemisphere letters"),
    ("1 2 3", "exactly two"),
    ("9°57' 129°3'", "exactly two"),  # minutes need hemisphere letters
    ("somewhere", "cannot read"),
    ("9.95N 129.05E near Samar", "cannot read"),
    ("", "empty"),
    ([1, 2, 3], "exactly two numbers"),
    ([[1, 2]], "exactly two numbers"),
    ([np.nan, 2], "finite"),
    ([200, 10], "longitude 200"),
    ({"lon": 1, "lat": 2}, "dict"),
    (None, "exactly two numbers"),
])
def test_refused_with_field_value_and_example(value, why):
    with pytest.raises(InvalidInput) as err:
        parse_position(value, field="goal")
    message = str(err.value)
    assert message.startswith(f"goal = {value!r}") and why in message
    assert "9°57'N 129°03'E" in message  # an accepted example


@pytest.mark.parametrize(("lon", "lat", "text"), [
    (LON, LAT, "9°57.0'N 129°03.0'E"),
    (-129.1, -9.5, "9°30.0'S 129°06.0'W"),
    (123.99999, 10.99999, "11°00.0'N 124°00.0'E"),  # minutes carry into the degree
    (-0.00001, -0.00001, "0°00.0'N 0°00.0'E"),  # no "0°00.0'S"
    (180.0, -90.0, "90°00.0'S 180°00.0'E"),
])
def test_format(lon, lat, text):
    assert format_position(lon, lat) == text


def test_format_decimals_and_round_trip():
    assert format_position(123.9, 10.3, decimals=3) == "10°18.000'N 123°54.000'E"
    assert format_position(123.9, 10.3, decimals=0) == "10°18'N 123°54'E"
    rng = np.random.default_rng(0)
    for lon, lat in rng.uniform([-180, -90], [180, 90], (500, 2)):
        back = parse_position(format_position(lon, lat, decimals=3))
        # 0.0005' of rounding is 8.3e-6 degree
        assert abs(back[0] - lon) < 8.4e-6 and abs(back[1] - lat) < 8.4e-6


def test_format_refuses_bad_latitude():
    with pytest.raises(InvalidInput, match="latitude 91"):
        format_position(0.0, 91.0)
