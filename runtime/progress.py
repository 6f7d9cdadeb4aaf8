"""A progress bar on standard error for runs that take more than a moment (only on a terminal)."""

from __future__ import annotations

import sys
import time


class Progress:
    DELAY = 1.0  # seconds before the bar appears

    def __init__(self, label: str, stream=None):
        self.label = label
        self.stream = stream or sys.stderr
        self.enabled = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.began = time.perf_counter()
        self.start, self.stop, self.members = 0.0, 1.0, 1
        self.shown = False

    def span(self, start: float, stop: float, members: int) -> None:
        self.start, self.stop, self.members = start, stop, members

    def __call__(self, t: float) -> None:
        if not self.enabled:
            return
        elapsed = time.perf_counter() - self.began
        if elapsed < self.DELAY:
            return
        fraction = min(1.0, max(0.0, (t - self.start) / (self.stop - self.start)))
        width = 30
        filled = int(round(width * fraction))
        who = f"{self.members} members" if self.members > 1 else "1 run"
        self.stream.write(f"\r{self.label} ({who}) [{'#' * filled}{'.' * (width - filled)}] "
                          f"{fraction * 100:5.1f}%  t = {t:.4g} s  {elapsed:.1f} s")
        self.stream.flush()
        self.shown = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.shown:
            self.stream.write("\r\033[K")
            self.stream.flush()
        return False
