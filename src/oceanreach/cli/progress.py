"""Progress on the terminal: one line per stage, a live line for the front as it advances."""

from __future__ import annotations

import sys
import time

__all__ = ["Progress"]


class Progress:
    """The reporter of :func:`oceanreach.scenarios.run`, writing to ``stream`` (stderr).

    On a terminal the front's line is rewritten in place (``\\r``) at most five times a second;
    into a file or pipe, a line every ten seconds of work.
    """

    def __init__(self, stream=None, *, enabled: bool = True) -> None:
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._open = False
        self._t0 = time.perf_counter()

    def _end_line(self) -> None:
        if self._open:
            self.stream.write("\n")
            self._open = False

    def say(self, message: str) -> None:
        if not self.enabled:
            return
        self._end_line()
        self.stream.write(f"oceanreach: {message} ...\n")
        self.stream.flush()

    def front(self, label: str):
        """A ``progress(t, steps)`` callback for the forward solve."""
        if not self.enabled:
            return None
        self.say(label)
        state = {"last": 0.0}
        every = 0.2 if self.tty else 10.0

        def update(t: float, steps: int) -> None:
            now = time.perf_counter()
            if now - state["last"] < every:
                return
            state["last"] = now
            line = f"  front at t = {t:.5g} after {steps} steps ({now - self._t0:.0f} s)"
            if self.tty:
                self.stream.write("\r" + line.ljust(60))
                self._open = True
            else:
                self.stream.write(line + "\n")
            self.stream.flush()

        return update

    def count(self, label: str):
        """A ``progress(k, n)`` callback for ``n`` steps of work (pattern optimisations)."""
        if not self.enabled:
            return None
        self.say(label)

        def update(k: int, n: int) -> None:
            line = f"  {k}/{n} [{'#' * round(20 * k / n):20s}] ({time.perf_counter() - self._t0:.0f} s)"
            if self.tty:
                self.stream.write("\r" + line.ljust(60))
                self._open = k < n
                if k == n:
                    self.stream.write("\n")
            elif k == n or k % max(1, n // 5) == 0:
                self.stream.write(line + "\n")
            self.stream.flush()

        return update

    def done(self) -> None:
        if self.enabled:
            self._end_line()
