"""The synthetic Philippine ocean (``oceanreach.ocean.philippines``): full run, figure, numbers.

Runs (or reads from the cache) the default configuration, 10 km cells over 117–130°E, 5–18°N,
spun up from rest for 20 days, then 45 days of hourly snapshots; prints the wall time, the
velocity scales, the NEC bifurcation latitude and the mean and M2 transports through the main
straits, and saves ``docs/philippines-currents.png`` (mean speed and one snapshot, with
streamlines; land grey).

    PYTHONPATH=src python validation/philippines_model.py [--fresh] [--resolution 10e3]

``--fresh`` recomputes the run in a temporary cache (to measure its wall time).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import cmocean
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from oceanreach.geo.projection import LocalProjection
from oceanreach.ocean.philippines import M2_PERIOD, philippines_currents

ROOT = Path(__file__).resolve().parents[1]

#: Sections across the passages: (lon, lat) polylines from shore to shore; positive transport
#: is to the right of the direction of travel, the sense given.
STRAITS = {
    "San Bernardino": ([(124.00, 12.66), (124.36, 12.44)], "Pacific -> Samar/Sibuyan Seas"),
    "Surigao": ([(125.12, 10.05), (125.60, 10.05)], "Leyte Gulf -> Bohol Sea"),
    "Verde Island": ([(121.00, 13.85), (121.00, 13.35)], "Sibuyan Sea -> South China Sea"),
    "Tablas": ([(121.45, 12.60), (122.05, 12.60)], "Sibuyan Sea -> Panay/Sulu Sea"),
    "Mindoro": ([(119.95, 12.25), (121.05, 12.25)], "South China Sea -> Sulu Sea"),
    "Dipolog": ([(123.20, 9.15), (123.20, 8.50)], "Bohol Sea -> Sulu Sea"),
    "Balabac": ([(117.05, 7.95), (117.20, 7.20)], "Sulu Sea -> South China Sea"),
    "Sulu Archipelago (Sibutu to Basilan)": (
        [(118.20, 4.95), (119.90, 5.10), (121.00, 5.95), (122.00, 6.50), (122.10, 6.95)],
        "Sulu Sea -> Celebes Sea"),
}


def section(ds, projection, points):
    """Cells ``(j, i)``, unit normals (grid axes) and lengths (m) of samples along a polyline."""
    x, y = projection.forward(*np.array(points, dtype=float).T)
    h = float(ds.x[1] - ds.x[0])
    cells, normals, lengths = [], [], []
    for k in range(len(x) - 1):
        d = np.array([x[k + 1] - x[k], y[k + 1] - y[k]])
        length = float(np.hypot(*d))
        n = int(np.ceil(4 * length / h))  # four samples per cell: a Riemann sum over the cells
        t = (np.arange(n) + 0.5) / n
        i = np.clip(np.round((x[k] + t * d[0] - float(ds.x[0])) / h).astype(int), 0, ds.x.size - 1)
        j = np.clip(np.round((y[k] + t * d[1] - float(ds.y[0])) / h).astype(int), 0, ds.y.size - 1)
        cells.append(np.stack([j, i], axis=1))
        normals.append(np.tile(np.array([d[1], -d[0]]) / length, (n, 1)))
        lengths.append(np.full(n, length / n))
    return np.concatenate(cells), np.concatenate(normals), np.concatenate(lengths)


def transport(ds, projection, points) -> tuple[np.ndarray, int]:
    """Transport through the section per metre of depth (m²/s) at every time, and the number of
    water cells the section crosses."""
    cells, normals, lengths = section(ds, projection, points)
    u = np.nan_to_num(ds.u.values[:, cells[:, 0], cells[:, 1]])
    v = np.nan_to_num(ds.v.values[:, cells[:, 0], cells[:, 1]])
    water = {tuple(c) for c in cells if not ds.land.values[c[0], c[1]]}
    return ((u * normals[:, 0] + v * normals[:, 1]) * lengths).sum(axis=1), len(water)


def m2_fit(t: np.ndarray, q: np.ndarray) -> tuple[float, float]:
    """Least-squares ``mean + a cos(w t) + b sin(w t)`` at the M2 frequency: (mean, amplitude)."""
    w = 2 * np.pi / M2_PERIOD
    A = np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t)])
    c = np.linalg.lstsq(A, q, rcond=None)[0]
    return float(c[0]), float(np.hypot(c[1], c[2]))


def bifurcation_latitude(ds, mean_v: np.ndarray) -> float:
    """Latitude where the time-mean along-shore flow off the Philippine east coast turns from
    southward to northward (v averaged over 20–80 km offshore of the easternmost coast cell
    between 121 and 127°E, on each row from 9 to 17°N)."""
    lat_rows, v_rows = [], []
    lon, lat, land = ds.lon.values, ds.lat.values, ds.land.values.astype(bool)
    for j in range(ds.y.size):
        row = np.flatnonzero(land[j] & (lon[j] > 121) & (lon[j] < 127))
        if row.size == 0 or not 9 < lat[j, row[-1]] < 17:
            continue
        east = row[-1] + 2 + np.arange(6)
        lat_rows.append(lat[j, row[-1]])
        v_rows.append(np.nanmean(mean_v[j, east]))
    lat_rows, v_rows = np.array(lat_rows), np.array(v_rows)
    flips = np.flatnonzero((v_rows[:-1] < 0) & (v_rows[1:] >= 0))
    if flips.size == 0:
        return float("nan")
    k = flips[np.argmin(np.abs(lat_rows[flips] - 13.0))]  # the crossing nearest the NEC core
    return float(np.interp(0.0, v_rows[k:k + 2], lat_rows[k:k + 2]))


def figure(ds, projection, path: Path) -> None:
    """Mean speed and the last snapshot, streamlines, land grey, strait sections in red."""
    xk, yk = ds.x.values / 1e3, ds.y.values / 1e3
    panels = [(ds.u.mean("time").values, ds.v.mean("time").values,
               f"mean over {float(ds.time[-1]) / 86400:.1f} days"),
              (ds.u[-1].values, ds.v[-1].values,
               f"snapshot, day {float(ds.time[-1]) / 86400:.1f} after spin-up")]
    fig, axes = plt.subplots(1, 2, figsize=(15, 7.4), constrained_layout=True)
    for ax, (u, v, title) in zip(axes, panels, strict=True):
        speed = np.hypot(u, v)
        mesh = ax.pcolormesh(xk, yk, speed, cmap=cmocean.cm.speed, vmin=0, vmax=0.8, shading="nearest")
        ax.pcolormesh(xk, yk, np.where(ds.land.values == 1, 1.0, np.nan), cmap="Greys", vmin=0, vmax=2,
                      shading="nearest")
        ax.streamplot(xk, yk, np.nan_to_num(u), np.nan_to_num(v), density=2.2, color="k", linewidth=0.45,
                      arrowsize=0.6)
        grat = ax.contour(xk, yk, ds.lon.values, levels=np.arange(118, 130, 2), colors="0.4",
                          linewidths=0.4, linestyles=":")
        ax.clabel(grat, fmt="%d°E", fontsize=6)
        grat = ax.contour(xk, yk, ds.lat.values, levels=np.arange(6, 18, 2), colors="0.4", linewidths=0.4,
                          linestyles=":")
        ax.clabel(grat, fmt="%d°N", fontsize=6)
        for points, _ in STRAITS.values():
            x, y = projection.forward(*np.array(points).T)
            ax.plot(x / 1e3, y / 1e3, color="r", linewidth=1.2)
        ax.set(title=title, xlabel="x (km)", ylabel="y (km)", aspect="equal")
    fig.colorbar(mesh, ax=axes, shrink=0.8, label="speed (m/s), 0–400 m mean")
    fig.suptitle("Synthetic Philippine ocean (oceanreach; not the MSEAS re-analysis): NEC inflow, "
                 "Kuroshio, Mindanao Current, NE monsoon, M2 tide", fontsize=10)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fresh", action="store_true", help="recompute in a temporary cache")
    parser.add_argument("--resolution", type=float, default=10e3, help="cell size, m")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        ds = philippines_currents(cache_dir=tmp if args.fresh else None, resolution=args.resolution)
        wall = time.perf_counter() - start
    projection = LocalProjection(float(ds.attrs["projection_lon0"]), float(ds.attrs["projection_lat0"]))
    water = ds.land.values == 0
    speed = np.hypot(ds.u.values, ds.v.values)
    mean_u, mean_v = ds.u.mean("time").values, ds.v.mean("time").values
    print(f"grid {ds.x.size} x {ds.y.size} cells of {float(ds.x[1] - ds.x[0]) / 1e3:g} km, "
          f"{int(water.sum())} water; dt = {ds.attrs['dt_seconds']:g} s; {ds.time.size} snapshots over "
          f"{float(ds.time[-1]) / 86400:g} days after {ds.attrs['setup_spinup'] / 86400:g} days of spin-up")
    print(f"wall time {wall:.1f} s ({'computed' if args.fresh else 'cached or computed'}); "
          f"max |div| {float(ds.div_max.max()):.1e} 1/s")
    print(f"speed: max {np.nanmax(speed):.2f} m/s, 99th percentile {np.nanpercentile(speed, 99):.2f}, "
          f"mean over water {np.nanmean(speed):.3f}; "
          f"time-mean flow: max {np.nanmax(np.hypot(mean_u, mean_v)):.2f}")
    ke = np.nanmean(speed**2, axis=(1, 2))
    print(f"mean speed² first/last day: {ke[:24].mean():.4f} / {ke[-24:].mean():.4f} m²/s²")
    print(f"NEC bifurcation latitude (time-mean, off the coast): {bifurcation_latitude(ds, mean_v):.1f}°N")
    t = ds.time.values
    depth = float(ds.attrs["setup_depth"])
    print(f"{'strait':38s} {'cells':>5s} {'mean':>8s} {'M2 amp':>8s} {'mean':>6s} {'M2':>6s} "
          f"{'max |v|':>7s}  sense")
    print(f"{'':38s} {'':>5s} {'m2/s':>8s} {'m2/s':>8s} {'Sv':>6s} {'m/s':>6s} {'m/s':>7s}")
    for name, (points, sense) in STRAITS.items():
        q, cells = transport(ds, projection, points)
        mean, amp = m2_fit(t, q)
        width = max(cells, 1) * float(ds.x[1] - ds.x[0])
        idx = section(ds, projection, points)[0]
        vmax = float(np.nanmax(speed[:, idx[:, 0], idx[:, 1]])) if cells else 0.0
        print(f"{name:38s} {cells:5d} {mean:8.0f} {amp:8.0f} {mean * depth / 1e6:6.2f} {amp / width:6.2f} "
              f"{vmax:7.2f}  {sense}")
    out = ROOT / "docs" / "philippines-currents.png"
    figure(ds, projection, out)
    print(f"figure: {out.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
