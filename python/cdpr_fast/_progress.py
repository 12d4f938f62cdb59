"""A tiny text progress bar for long CLI and report work (no dependency).

It draws on a stream (stderr by default) only when enabled; ``enabled=None`` means "only when
the stream is a terminal", so logs and pipes never get carriage returns.
"""

from __future__ import annotations

import sys
import time
from types import TracebackType
from typing import TextIO

__all__ = ["ProgressBar"]


class ProgressBar:
    """Progress of ``total`` steps, redrawn in place: ``label [#####.....] 3/7 note``.

    Parameters
    ----------
    total : int
        Number of steps.
    label : str
        Text before the bar.
    enabled : bool, optional
        Draw at all; default: only when ``stream`` is a terminal.
    stream : file-like, optional
        Where to draw (default ``sys.stderr``).
    width : int, optional
        Characters of the bar.
    """

    def __init__(
        self,
        total: int,
        label: str = "",
        *,
        enabled: bool | None = None,
        stream: TextIO | None = None,
        width: int = 30,
    ) -> None:
        self.stream = sys.stderr if stream is None else stream
        if enabled is None:
            isatty = getattr(self.stream, "isatty", None)
            enabled = bool(isatty()) if callable(isatty) else False
        self.enabled = enabled
        self.total = max(int(total), 1)
        self.label = label
        self.width = width
        self.done = 0
        self._start = time.perf_counter()
        self._drawn = False

    def update(self, steps: int = 1, note: str = "") -> None:
        """Advance by ``steps`` and redraw with ``note`` after the counter."""
        self.done = min(self.done + steps, self.total)
        if not self.enabled:
            return
        filled = round(self.width * self.done / self.total)
        bar = "#" * filled + "." * (self.width - filled)
        elapsed = time.perf_counter() - self._start
        text = f"\r{self.label} [{bar}] {self.done}/{self.total} {elapsed:5.1f} s {note}"
        self.stream.write(text[:120].ljust(80))
        self.stream.flush()
        self._drawn = True

    def close(self) -> None:
        """End the line the bar was drawn on (if it was drawn)."""
        if self.enabled and self._drawn:
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = False

    def __enter__(self) -> ProgressBar:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
