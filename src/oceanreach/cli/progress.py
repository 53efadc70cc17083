"""Progress on the terminal: stages as log records, a bar with percentage and ETA for the work.

Stages (``say``) go to the ``oceanreach`` logger at INFO (``--log-level`` sets what is shown).
The work in between gets a tqdm bar on stderr when stderr is a terminal, none otherwise (a log
file then holds the stages only):

* a forward solve: model time from release to an estimate of the last arrival (the longest
  start–goal distance at the vehicle's speed, or ``t_max`` if sooner), the estimate pushed on as
  the front passes it, so that the percentage and the ETA are estimates (marked ``≈``);
* a count of steps of work (pattern optimisations): exact.
"""

from __future__ import annotations

import logging
import sys

__all__ = ["Progress"]

log = logging.getLogger("oceanreach")


class Progress:
    """The reporter of :func:`oceanreach.scenarios.run`: ``say(message)``, ``front(label, t0,
    t_estimate) -> progress(t, steps)``, ``count(label) -> progress(k, n)``, ``done()``.

    ``bars``: draw the bars (default: when ``stream``, stderr by default, is a terminal).
    """

    def __init__(self, stream=None, *, bars: bool | None = None) -> None:
        self.stream = stream or sys.stderr
        tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.bars = tty if bars is None else bars
        self._bar = None

    def _close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def _new_bar(self, **kwargs):
        import shutil

        from tqdm import tqdm

        self._close()
        size = shutil.get_terminal_size((80, 24))  # (a terminal that says 0 × 0: tqdm would hide the bar)
        self._bar = tqdm(file=self.stream, leave=False, ncols=min(size.columns or 80, 100),
                         nrows=size.lines or 24, mininterval=0.2, **kwargs)
        return self._bar

    def say(self, message: str) -> None:
        self._close()
        log.info("%s ...", message)

    def front(self, label: str, t0: float | None = None, t_estimate: float | None = None):
        """A ``progress(t, steps)`` callback for the forward solve."""
        self.say(label)
        if not self.bars or t0 is None or t_estimate is None or not t_estimate > t0:
            return None
        scale = 1000.0 / (t_estimate - t0)  # the bar counts thousandths of the estimate
        bar = self._new_bar(total=1000, bar_format="  front ≈{percentage:3.0f}% |{bar}| {desc} "
                                                   "[{elapsed}<≈{remaining}]")

        def update(t: float, steps: int) -> None:
            done = (t - t0) * scale
            if done >= 0.99 * bar.total:  # past the estimate: push it on
                bar.total = int(done / 0.9) + 1
            bar.set_description_str(f"t = {t:.5g}, {steps} steps", refresh=False)
            bar.update(max(0, int(done) - bar.n))

        return update

    def count(self, label: str):
        """A ``progress(k, n)`` callback for ``n`` steps of work (pattern optimisations)."""
        self.say(label)
        if not self.bars:
            return None
        bar = self._new_bar(total=None, bar_format="  {n_fmt}/{total_fmt} |{bar}| {percentage:3.0f}% "
                                                   "[{elapsed}<{remaining}]")

        def update(k: int, n: int) -> None:
            bar.total = n
            bar.update(k - bar.n)

        return update

    def done(self) -> None:
        self._close()
