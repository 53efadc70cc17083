"""LocalProjection and GeoRegion against pyproj.Geod (geodesics on WGS84) and finite differences."""

import numpy as np
import pyproj
import pytest

from oceanreach.errors import InvalidInput
from oceanreach.geo.projection import MAX_SCALE_ERROR, GeoRegion, LocalProjection

PHILIPPINES = GeoRegion(lon=(117.0, 130.0), lat=(5.0, 18.0), resolution=3000.0)
GEOD = pyproj.Geod(ellps="WGS84")


def _random_lonlat(n, region=PHILIPPINES, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(*region.lon, n), rng.uniform(*region.lat, n)


def test_round_trip():
    # PROJ's tmerc forward and inverse are series accurate far below these bounds (measured:
    # 1e-14 degree and 1e-9 m at 700 km from the centre)
    proj = PHILIPPINES.projection
    lon, lat = _random_lonlat(10_000)
    x, y = proj.forward(lon, lat)
    lon2, lat2 = proj.inverse(x, y)
    assert np.max(np.abs(lon2 - lon)) < 1e-9 and np.max(np.abs(lat2 - lat)) < 1e-9
    x2, y2 = proj.forward(lon2, lat2)
    assert np.max(np.abs(x2 - x)) < 1e-6 and np.max(np.abs(y2 - y)) < 1e-6


def test_centre_maps_to_origin_and_shapes_are_kept():
    proj = LocalProjection(123.5, 11.5)
    x, y = proj.forward(123.5, 11.5)
    assert np.ndim(x) == 0 and abs(x) < 1e-9 and abs(y) < 1e-9
    lon, lat = np.meshgrid(np.linspace(120, 127, 4), np.linspace(8, 15, 3))
    assert proj.forward(lon, lat)[0].shape == (3, 4)


def test_distance_against_geodesic_200km():
    """A conformal map stretches a short line by the mean point scale k along it, so
    d_map / d_geodesic = mean k (Simpson's rule over the ends and middle) up to the chord-vs-arc
    difference of the geodesic's curved image, θ²/24 with θ ≲ L x / R² ≈ 3e-3 (5e-7): 1e-5 is
    a safe bound. And since k ≥ 1 grows away from the central meridian, the map never shortens a
    distance and stretches it by at most max k - 1."""
    proj = PHILIPPINES.projection
    lon1, lat1 = _random_lonlat(300, seed=1)
    azimuth = np.random.default_rng(2).uniform(0, 360, lon1.size)
    length = np.full(lon1.size, 200e3)
    lon2, lat2, _ = GEOD.fwd(lon1, lat1, azimuth, length)
    lonm, latm, _ = GEOD.fwd(lon1, lat1, azimuth, length / 2)
    x1, y1 = proj.forward(lon1, lat1)
    x2, y2 = proj.forward(lon2, lat2)
    ratio = np.hypot(x2 - x1, y2 - y1) / length
    k1, km, k2 = (proj.scale_factor(a, b) for a, b in ((lon1, lat1), (lonm, latm), (lon2, lat2)))
    assert np.max(np.abs(ratio - (k1 + 4 * km + k2) / 6)) < 1e-5
    assert np.all(ratio > 1 - 1e-6)
    assert np.all(ratio - 1 <= np.maximum.reduce([k1, km, k2]) - 1 + 1e-6)


def test_scale_error_of_the_philippine_box():
    # k - 1 ≈ x² / (2 R²) at the grid's east and west edges, x ≈ 723 km: 0.64 %
    x_edge = PHILIPPINES.extent[1]
    assert PHILIPPINES.scale_error == pytest.approx(x_edge**2 / (2 * 6371e3**2), rel=0.05)
    assert PHILIPPINES.scale_error < MAX_SCALE_ERROR


@pytest.mark.parametrize("lat0", [11.5, -20.0])
def test_vectors_rotate_like_finite_differences_of_forward(lat0):
    """A northward (eastward) current must point along the image of the meridian (parallel),
    found here by differencing forward() by ±1e-6 degree (error ~1e-12 rad)."""
    proj = LocalProjection(123.5, lat0)
    for lon in (123.5 - 5, 123.5, 123.5 + 5):
        lat, d = lat0 + 2.0, 1e-6
        xn = np.subtract(proj.forward(lon, lat + d), proj.forward(lon, lat - d))
        xe = np.subtract(proj.forward(lon + d, lat), proj.forward(lon - d, lat))
        un = proj.vectors_to_grid(lon, lat, 0.0, 0.7)
        ue = proj.vectors_to_grid(lon, lat, 0.7, 0.0)
        for got, want in ((un, xn), (ue, xe)):
            angle = np.arctan2(got[1], got[0]) - np.arctan2(want[1], want[0])
            assert abs(np.angle(np.exp(1j * angle))) < 1e-8
            assert np.hypot(*got) == pytest.approx(0.7, rel=1e-12)
    # the sign, in words: east of the central meridian, north leans towards -x in the
    # northern hemisphere and towards +x in the southern one
    ux, _ = proj.vectors_to_grid(128.5, lat0 + 2.0, 0.0, 1.0)
    assert np.sign(ux) == -np.sign(lat0 + 2.0)


def test_vector_rotation_preserves_speed_and_inverts():
    proj = PHILIPPINES.projection
    lon, lat = _random_lonlat(1000, seed=3)
    rng = np.random.default_rng(4)
    u, v = rng.normal(size=(2, 5, lon.size))  # (time, point): positions broadcast
    ux, uy = proj.vectors_to_grid(lon, lat, u, v)
    assert ux.shape == (5, lon.size)
    np.testing.assert_allclose(np.hypot(ux, uy), np.hypot(u, v), rtol=1e-12)
    x, y = proj.forward(lon, lat)
    u2, v2 = proj.vectors_to_geo(x, y, ux, uy)
    np.testing.assert_allclose(u2, u, atol=1e-12)
    np.testing.assert_allclose(v2, v, atol=1e-12)


@pytest.mark.parametrize(("heading", "bearing"), [
    (0.0, 90.0), (np.pi / 2, 0.0), (np.pi, 270.0), (-np.pi / 2, 180.0), (np.pi / 4, 45.0),
    (np.pi / 2 + 1e-15, 0.0),  # a hair west of north must give 0, not 360
])
def test_bearing_at_the_centre(heading, bearing):
    b = PHILIPPINES.projection.bearing(heading, 0.0, 0.0)
    assert 0.0 <= b < 360.0
    assert abs((b - bearing + 180) % 360 - 180) < 1e-9


def test_bearing_off_centre_matches_geodesic_azimuth():
    """Step 1 m along the heading in the map; the geodesic azimuth to where that lands is the
    true bearing (to ~1e-6 degree: the step's curvature and rounding)."""
    proj = PHILIPPINES.projection
    lon, lat = _random_lonlat(200, seed=5)
    heading = np.random.default_rng(6).uniform(-np.pi, np.pi, lon.size)
    x, y = proj.forward(lon, lat)
    lon2, lat2 = proj.inverse(x + np.cos(heading), y + np.sin(heading))
    azimuth, _, _ = GEOD.inv(lon, lat, lon2, lat2)
    diff = (proj.bearing(heading, x, y) - azimuth + 180) % 360 - 180
    assert np.max(np.abs(diff)) < 1e-5


def test_region_grid_covers_the_region_in_whole_cells():
    grid = PHILIPPINES.grid()
    assert grid.dx == pytest.approx(3000.0) and grid.dy == pytest.approx(3000.0)
    s = np.linspace(0, 1, 200)
    lon = np.concatenate([117 + 13 * s, 117 + 13 * s, np.full_like(s, 117), np.full_like(s, 130)])
    lat = np.concatenate([np.full_like(s, 5), np.full_like(s, 18), 5 + 13 * s, 5 + 13 * s])
    x, y = PHILIPPINES.projection.forward(lon, lat)
    assert x.min() >= grid.x[0] and x.max() <= grid.x[1] and y.min() >= grid.y[0] and y.max() <= grid.y[1]
    # and by less than a cell more than the region's bounding box on each side
    assert x.min() - grid.x[0] < grid.dx and grid.y[1] - y.max() < grid.dy
    west, south, east, north = PHILIPPINES.domain_bounds
    assert west < 117 and east > 130 and south < 5 and north > 18


def test_cell_lonlat():
    region = GeoRegion(lon=(123.0, 125.0), lat=(9.0, 11.0), resolution=5000.0)
    grid = region.grid()
    lon, lat = region.cell_lonlat(grid)
    assert lon.shape == lat.shape == (grid.ny, grid.nx)
    x, y = region.projection.forward(lon[3, 7], lat[3, 7])
    assert x == pytest.approx(grid.xc[7], abs=1e-6) and y == pytest.approx(grid.yc[3], abs=1e-6)
    assert np.all(np.diff(lat[:, grid.nx // 2]) > 0) and np.all(np.diff(lon[grid.ny // 2]) > 0)


def test_region_grid_takes_a_mask():
    region = GeoRegion(lon=(123.0, 125.0), lat=(9.0, 11.0), resolution=5000.0)
    grid = region.grid()
    mask = np.zeros((grid.ny, grid.nx), dtype=bool)
    mask[0, 0] = True
    assert region.grid(land=mask).land.sum() == 1


@pytest.mark.parametrize(("kwargs", "words"), [
    (dict(lon=(130, 117), lat=(5, 18)), ["GeoRegion.lon", "(130, 117)", "west < east", "antimeridian"]),
    (dict(lon=(170, 190), lat=(5, 18)), ["GeoRegion.lon", "[-180, 180]"]),
    (dict(lon=(117, 130), lat=(5, 95)), ["GeoRegion.lat", "[-90, 90]"]),
    (dict(lon=(117, 130), lat=(18, 5)), ["GeoRegion.lat", "south < north"]),
    (dict(lon=(117,), lat=(5, 18)), ["GeoRegion.lon", "two numbers"]),
    (dict(lon=(117, 130), lat=(5, 18), resolution=0), ["GeoRegion.resolution", "> 0"]),
    (dict(lon=(117, 130), lat=(5, 18), resolution=float("nan")), ["GeoRegion.resolution"]),
    (dict(lon=(117, 130), lat=(5, 18), resolution=1e6), ["resolution", "at least 4"]),
    (dict(lon=(0, 80), lat=(0, 10)), ["too large", "%"]),
])
def test_region_errors_name_field_value_and_remedy(kwargs, words):
    with pytest.raises(InvalidInput) as err:
        GeoRegion(**kwargs)
    for word in words:
        assert word in str(err.value)


@pytest.mark.parametrize(("lon0", "lat0", "field"), [(200, 0, "lon0"), (0, -91, "lat0"), ("x", 0, "lon0")])
def test_projection_errors(lon0, lat0, field):
    with pytest.raises(InvalidInput, match=f"LocalProjection.{field}"):
        LocalProjection(lon0, lat0)


def test_latitude_beyond_a_pole_is_refused():
    with pytest.raises(InvalidInput, match="latitude = 95"):
        PHILIPPINES.projection.forward([120.0, 121.0], [10.0, 95.0])
