"""Model runs cached on disk, keyed by what determines them.

A run is fixed by the configuration (the factory that builds the model, and its ``revision``
attribute where it has one: a configuration whose runs change without a change of parameters,
its initial state say, raises it), its parameters, the end time, the snapshot interval and the
version of oceanreach; :func:`cached_run` hashes these,
returns the stored run when a valid file with that key exists, and otherwise runs the model and
stores the result (atomically, so an interrupted write leaves nothing behind). A file that cannot
be read, or whose stored key does not match, is ignored and recomputed.

>>> from oceanreach.ocean import double_gyre
>>> from oceanreach.ocean.cache import cached_run
>>> ds = cached_run(double_gyre, {"n": 64}, t_end=0.1, save_every=1e-3)   # runs the model
>>> ds = cached_run(double_gyre, {"n": 64}, t_end=0.1, save_every=1e-3)   # reads the file
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import warnings
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from oceanreach.errors import InvalidInput
from oceanreach.ocean.output import read_netcdf, write_netcdf

__all__ = ["RunTooLarge", "cache_key", "cached_run", "default_cache_dir"]

ENV_VAR = "OCEANREACH_CACHE"


def default_cache_dir() -> Path:
    """``$OCEANREACH_CACHE`` if set, else the user's cache folder for oceanreach (platformdirs:
    ``~/.cache/oceanreach`` on Linux, or under ``$XDG_CACHE_HOME``; ``~/Library/Caches`` on
    macOS; ``%LOCALAPPDATA%`` on Windows)."""
    env = os.environ.get(ENV_VAR)
    if env:
        return Path(env).expanduser()
    import platformdirs

    return Path(platformdirs.user_cache_dir("oceanreach", appauthor=False))


def _config_name(factory: Callable) -> str:
    return f"{getattr(factory, '__module__', '?')}.{getattr(factory, '__qualname__', repr(factory))}"


def _canonical(value, where: str):
    """A JSON-able form of a parameter that is equal exactly when the parameters are.

    Numbers become floats (``150`` and ``150.0`` build the same model); frozen dataclasses
    (``Numerics``) their type and fields; functions their qualified name (not ``repr``, which
    holds a memory address).
    """
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, int | float | np.integer | np.floating):
        v = float(value)
        if not np.isfinite(v):
            return repr(v)
        return v
    if isinstance(value, Mapping):
        return {str(k): _canonical(v, f"{where}[{k!r}]") for k, v in sorted(value.items(), key=str)}
    if isinstance(value, list | tuple):
        return [_canonical(v, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, np.ndarray):
        return {"ndarray": str(value.dtype), "shape": list(value.shape),
                "sha256": hashlib.sha256(np.ascontiguousarray(value).tobytes()).hexdigest()}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: getattr(value, f.name) for f in dataclasses.fields(value)}
        return {"type": type(value).__qualname__, **_canonical(fields, where)}
    if callable(value) and hasattr(value, "__qualname__") and "<" not in value.__qualname__:
        return {"callable": f"{value.__module__}.{value.__qualname__}"}
    raise InvalidInput(
        f"cached_run params{where} = {value!r}: cannot be hashed reproducibly; use numbers, "
        "strings, None, lists, dicts, arrays, dataclasses or named functions"
    )


def cache_key(model_factory: Callable, params: Mapping, t_end: float, save_every: float | None) -> str:
    """SHA-256 (hex) of the configuration name (and revision), parameters, ``t_end``,
    ``save_every`` and the oceanreach version."""
    from oceanreach import __version__  # the package root imports this module's parents

    doc = {"config": _config_name(model_factory), "params": _canonical(dict(params), ""),
           "t_end": _canonical(t_end, ".t_end"), "save_every": _canonical(save_every, ".save_every"),
           "version": __version__}
    revision = getattr(model_factory, "revision", None)
    if revision is not None:
        doc["revision"] = int(revision)
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()


def _load(path: Path, key: str) -> xr.Dataset | None:
    """The stored run, or None when the file is missing, unreadable or for another key."""
    if not path.is_file():
        return None
    try:
        ds = read_netcdf(path)
    except Exception as exc:  # a truncated or foreign file: any reader error means "recompute"
        warnings.warn(f"ignoring unreadable cache file {path} ({type(exc).__name__}: {exc}); "
                      "recomputing", RuntimeWarning, stacklevel=3)
        return None
    if ds.attrs.get("cache_key") != key or not {"u", "v"} <= set(ds.data_vars) or "time" not in ds.coords:
        warnings.warn(f"ignoring cache file {path}: not the run of this key; recomputing",
                      RuntimeWarning, stacklevel=3)
        return None
    return ds


def cached_run(model_factory: Callable, params: Mapping, t_end: float, save_every: float | None,
               cache_dir: str | os.PathLike | None = None, progress=None, *,
               max_steps: int | None = None, max_bytes: float | None = None) -> xr.Dataset:
    """``model_factory(**params).run(t_end, save_every)``, computed once and then read from disk.

    Parameters
    ----------
    model_factory : callable
        Builds an :class:`~oceanreach.ocean.OceanModel` from keyword arguments (a configuration
        such as :func:`~oceanreach.ocean.double_gyre`). Its module and qualified name are part of
        the key: two lambdas share a name, so give a factory a ``def``.
    params : mapping
        Keyword arguments of the factory (numbers, strings, lists, arrays, dataclasses such as
        ``Numerics``, named functions).
    t_end, save_every : float
        As in :meth:`OceanModel.run`.
    cache_dir : path, optional
        Folder of the cache files; default :func:`default_cache_dir`.
    progress : callable(k, n), optional
        Passed to the model's ``run`` when the run is computed (not when read back).
    max_steps, max_bytes : optional
        Refuse (:class:`~oceanreach.errors.InvalidInput`, before any step) a run that is not
        cached and would take more time steps, or keep snapshots of more bytes, than these.

    Returns
    -------
    xarray.Dataset
        The run, with ``attrs['cache_key']`` (the hash) and ``attrs['cache_params']`` (the
        hashed parameters as JSON) added; identical whether computed or read back.
    """
    if not callable(model_factory):
        raise InvalidInput(f"cached_run model_factory = {model_factory!r}: must be callable")
    if not isinstance(params, Mapping):
        raise InvalidInput(f"cached_run params = {params!r}: must be a dict of keyword arguments")
    key = cache_key(model_factory, params, t_end, save_every)
    folder = Path(cache_dir).expanduser() if cache_dir is not None else default_cache_dir()
    name = getattr(model_factory, "__name__", "model").strip("<>") or "model"
    path = folder / f"{name}-{key[:20]}.nc"
    ds = _load(path, key)
    if ds is not None:
        return ds
    model = model_factory(**params)
    _check_work(model, t_end, save_every, max_steps, max_bytes)
    ds = model.run(t_end, save_every) if progress is None else model.run(t_end, save_every, progress=progress)
    ds.attrs.update(cache_key=key, cache_params=json.dumps(
        {"config": _config_name(model_factory), "params": _canonical(dict(params), ""),
         "t_end": _canonical(t_end, ".t_end"), "save_every": _canonical(save_every, ".save_every")},
        sort_keys=True))
    write_netcdf(ds, path)
    return read_netcdf(path)


class RunTooLarge(InvalidInput):
    """A model run that would take more steps or memory than allowed (nothing was run)."""


def _check_work(model, t_end, save_every, max_steps, max_bytes) -> None:
    if save_every is not None and save_every < 0.5 * model.dt:
        raise RunTooLarge(f"save_every = {save_every:g}: shorter than the model's time step dt = "
                           f"{model.dt:g} (snapshots are taken at steps)")
    steps, snapshots, size = model.work(t_end, save_every)
    if max_steps is not None and steps > max_steps:
        raise RunTooLarge(f"t_end = {t_end:g}: {steps:.3g} time steps of dt = {model.dt:.3g} on "
                           f"{model.grid.nx} x {model.grid.ny} cells, more than max_steps = "
                           f"{max_steps:.3g}; a shorter run (or a larger max_steps)")
    if max_bytes is not None and size > max_bytes:
        raise RunTooLarge(f"save_every = {save_every:g}: {snapshots:.3g} snapshots of "
                           f"{model.grid.nx} x {model.grid.ny} cells take {size / 2**30:.3g} GiB, more "
                           f"than the {max_bytes / 2**30:.3g} GiB allowed; save less often (or allow "
                           "more memory)")
