"""A run's output folder: what may be written there, and what may be replaced.

A run writes into a hidden staging folder beside its output folder and, when everything is
written, puts it in the output folder's place in one step; a crash leaves the earlier result
as it was. That replacement deletes the old folder, so a folder is replaced only if it holds an
oceanreach result and nothing else: files of the names a run writes (no subfolders, so never
another run's folder), never the current folder, a folder above it, the home folder or the
root. Staging folders left by a run that was killed are removed by the next run to the same
folder (and said so).
"""

from __future__ import annotations

import contextlib
import fnmatch
import logging
import os
import secrets
import shutil
from pathlib import Path

from oceanreach.errors import InvalidInput

__all__ = ["OUTPUT_FILES", "OutputExists", "prepare_out", "staging"]

#: the names of the files a run writes (figures as redrawn by ``oceanreach plot`` too)
OUTPUT_FILES = ("summary.json", "scenario.yaml", "routes.csv", "reach.nc", "formations.nc",
                "plan.png", "routes.png", "formation.png", "formation-*.png", "routes.gif",
                "routes.mp4", "routes.geojson", "points.geojson", "routes.gpx", "routes.kml")

_log = logging.getLogger("oceanreach")


class OutputExists(InvalidInput):
    """The output folder cannot take this run's result (an earlier result without ``force``,
    a folder of other files, a folder that is not a run's own)."""


def prepare_out(out: Path, force: bool) -> None:
    """Refuse an output folder this run may not write or replace; remove what killed runs
    left beside it."""
    _own_folder(out)
    _remove_stale(out)
    if not out.exists() and not out.is_symlink():
        return
    if not out.is_dir() or out.is_symlink():
        raise OutputExists(f"--out {out}: {'a link' if out.is_symlink() else 'a file'}, not a "
                           "folder; choose another --out")
    entries = sorted(out.iterdir())
    if not entries:
        return
    if not (out / "summary.json").is_file():
        raise OutputExists(f"--out {out}: the folder holds other files ({_names(entries)}), not an "
                           "oceanreach result; choose another --out")
    foreign = [p for p in entries if not _is_output(p)]
    if foreign:
        raise OutputExists(f"--out {out}: holds {_names(foreign)} besides a result, which replacing "
                           "it would delete; choose another --out, or move them")
    if not force:
        raise OutputExists(f"--out {out}: holds an earlier result; use --force to replace it, or "
                           "choose another --out")


def _own_folder(out: Path) -> None:
    """Refuse the folders a run's folder can never be: the root, the home folder, the current
    folder and those above it."""
    where = out.resolve()
    cwd = Path.cwd().resolve()
    shared = {p: "a folder above the current one" for p in cwd.parents} | {
        cwd: "the current folder", Path.home().resolve(): "the home folder",
        Path(where.anchor): "the root folder"}
    if where in shared:
        raise OutputExists(f"--out {out}: {shared[where]}; a run needs a folder of its own (it "
                           "replaces it whole), e.g. runs/NAME")


def _is_output(path: Path) -> bool:
    return path.is_file() and not path.is_symlink() and any(
        fnmatch.fnmatchcase(path.name, pattern) for pattern in OUTPUT_FILES)


def _names(paths: list[Path], most: int = 3) -> str:
    shown = [p.name + ("/" if p.is_dir() else "") for p in paths[:most]]
    return ", ".join(shown) + (f" and {len(paths) - most} more" if len(paths) > most else "")


def _remove_stale(out: Path) -> None:
    """Remove the staging (and replaced) folders of runs to ``out`` that are no longer alive."""
    if not out.parent.is_dir():
        return
    for pattern in (f".{out.name}.partial-*", f".{out.name}.old-*"):
        for stale in out.parent.glob(pattern):
            pid = stale.name.rsplit("-", 2)[-2]
            if stale.is_dir() and not (pid.isdigit() and _alive(int(pid))):
                shutil.rmtree(stale, ignore_errors=True)
                _log.warning("removed %s, left unfinished by a run that was stopped", stale)


@contextlib.contextmanager
def staging(out: Path):
    """A hidden folder beside ``out``; on success it replaces ``out`` in one step."""
    out.parent.mkdir(parents=True, exist_ok=True)
    stage = out.parent / f".{out.name}.partial-{os.getpid()}-{secrets.token_hex(3)}"
    stage.mkdir()
    try:
        yield stage
        if out.exists():
            old = out.parent / f".{out.name}.old-{os.getpid()}-{secrets.token_hex(3)}"
            os.replace(out, old)
            os.replace(stage, out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(stage, out)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True
