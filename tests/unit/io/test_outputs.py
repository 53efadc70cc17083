"""Output files are written atomically, with ordinary permissions."""

import os
import stat

import pytest

from oceanreach.files import atomic_write


def test_success_replaces_the_file_with_umask_permissions(tmp_path):
    target = tmp_path / "sub" / "summary.json"
    with atomic_write(target) as fh:
        fh.write("{}\n")
    assert target.read_text() == "{}\n"
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~umask
    assert [p.name for p in target.parent.iterdir()] == ["summary.json"]


def test_a_failure_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "routes.csv"
    target.write_text("old\n")
    with pytest.raises(RuntimeError, match="disk full"), atomic_write(target) as fh:
        fh.write("half a fi")
        raise RuntimeError("disk full")
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["routes.csv"]
