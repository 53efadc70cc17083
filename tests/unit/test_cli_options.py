"""The command line's own options: version, help without the numerical stack, log level,
threads, warmup."""

import subprocess
import sys

import pytest

from oceanreach import __version__
from oceanreach.cli.main import main


def test_help_and_version_load_no_numerical_module():
    # what `oceanreach --help` and `-V` import: none of Numba, SciPy, xarray, matplotlib
    code = ("import sys; from oceanreach.cli.main import main\n"
            "for argv in (['--help'], ['-V']):\n"
            "    main(argv)\n"
            "heavy = [m for m in ('numba', 'scipy', 'xarray', 'matplotlib', 'shapely') if m in sys.modules]\n"
            "print('heavy:', heavy)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert f"oceanreach {__version__}" in done.stdout
    assert "heavy: []" in done.stdout


def test_version(capsys):
    assert main(["-V"]) == 0
    assert capsys.readouterr().out == f"oceanreach {__version__}\n"


@pytest.mark.parametrize("threads", ["0", "64"])
def test_threads_out_of_range_is_one_line(capsys, threads):
    assert main(["check", "double-gyre-kinematic", "--threads", threads]) == 2
    err = capsys.readouterr().err
    assert f"--threads {threads}: choose 1 to" in err and err.count("\n") == 1


def test_log_level_and_threads(tmp_path, capsys):
    import numba

    before = numba.get_num_threads()
    args = ["run", "double-gyre-kinematic", "--set", "domain.cells=[41, 21]", "--set", "outputs.figure=false"]
    assert main([*args, "--out", str(tmp_path / "a"), "--threads", "1"]) == 0
    assert "oceanreach: front for vehicle ..." in capsys.readouterr().err
    assert numba.get_num_threads() == before  # given back
    assert main([*args, "--out", str(tmp_path / "b"), "--log-level", "warning"]) == 0
    captured = capsys.readouterr()
    assert captured.err == "" and "arrives at t = " in captured.out
    assert (tmp_path / "a" / "routes.csv").read_bytes() == (tmp_path / "b" / "routes.csv").read_bytes()


def test_warmup(capsys):
    assert main(["warmup"]) == 0
    assert capsys.readouterr().out.startswith("kernels ready (")


class _Terminal:
    """A stream that says it is a terminal."""

    def __init__(self):
        self.text = []

    def isatty(self):
        return True

    def write(self, s):
        self.text.append(s)

    def flush(self):
        pass


def test_bars_with_percentage_on_a_terminal_and_none_elsewhere():
    import io
    import time

    from oceanreach.cli.progress import Progress

    term = _Terminal()
    report = Progress(term)
    update = report.front("front", 0.0, 10.0)
    time.sleep(0.25)  # (a bar redraws at most five times a second)
    update(5.0, 40)
    report.done()
    shown = "".join(term.text)
    assert "front ≈ 50%" in shown and "t = 5, 40 steps" in shown
    count = report.count("optimisations")
    time.sleep(0.25)
    count(3, 4)
    report.done()
    assert "3/4" in "".join(term.text) and "75%" in "".join(term.text)
    plain = io.StringIO()
    quiet = Progress(plain)
    assert quiet.front("front", 0.0, 10.0) is None and quiet.count("x") is None
    assert plain.getvalue() == ""


def test_a_bug_is_a_failure_not_bad_input(monkeypatch, capsys):
    import sys

    import oceanreach.scenarios.run  # noqa: F401  (the module; the package's run() shadows it)
    from oceanreach.cli.main import main

    def broken(*args, **kwargs):
        raise ValueError("cannot reshape array of size 0")

    monkeypatch.setattr(sys.modules["oceanreach.scenarios.run"], "build", broken)
    assert main(["run", "double-gyre-kinematic", "--out", "never-written", "--quiet"]) == 1
    err = capsys.readouterr().err
    assert err == "oceanreach: failed: ValueError: cannot reshape array of size 0\n"
