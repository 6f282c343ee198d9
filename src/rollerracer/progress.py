"""One progress reporter for the long commands (``reproduce``, ``sweep``, ``animate``).

The caller knows the number of jobs before it starts (it computes its job list first) and
reports each finished one. On a terminal the reporter draws a tqdm bar on stderr; anywhere
else (a pipe, a log file, CI) it writes exactly one plain line per finished job::

    reproduce: 12/31 fig5 done (3.2 s, 41 s elapsed)

so a log holds no carriage returns. A disabled reporter writes nothing.
"""

from __future__ import annotations

import sys
import time
from typing import IO, Self

__all__ = ["Progress"]


class Progress:
    """Progress of ``total`` jobs (``initial`` of them done before), named ``name``.

    Args:
        name: the prefix of every line, and the bar's description.
        total: the number of jobs, known before the first one ends.
        enabled: ``False`` writes nothing.
        unit: what a job is, for the bar (``"job"``, ``"chunk"``, ``"frame"``).
        initial: jobs already done (a resumed run).
        stream: where to write (default: ``sys.stderr`` at construction).
        leave: keep the bar on the terminal once closed.
    """

    def __init__(self, name: str, total: int, *, enabled: bool = True, unit: str = "job",
                 initial: int = 0, stream: IO[str] | None = None,
                 leave: bool = True) -> None:  # fmt: skip
        self.name, self.total, self.unit, self.count = name, int(total), unit, int(initial)
        self.enabled = bool(enabled)
        self.stream = sys.stderr if stream is None else stream
        self.start = time.perf_counter()
        self.bar = None
        if self.enabled and _is_terminal(self.stream):
            from tqdm import tqdm

            self.bar = tqdm(total=self.total, initial=self.count, desc=name, unit=unit,
                            file=self.stream, leave=leave, dynamic_ncols=True)  # fmt: skip

    @property
    def plain(self) -> bool:
        """Whether finished jobs are written as plain lines (enabled, not a terminal)."""
        return self.enabled and self.bar is None

    def done(self, label: str | None = None, seconds: float | None = None) -> None:
        """Count one finished job: ``label`` names it, ``seconds`` is its own duration."""
        self.count += 1
        if self.bar is not None:
            if label:
                self.bar.set_postfix_str(label, refresh=False)
            self.bar.update()
        elif self.enabled:
            what = label or self.unit
            took = f"{seconds:.1f} s, " if seconds is not None else ""
            elapsed = time.perf_counter() - self.start
            print(f"{self.name}: {self.count}/{self.total} {what} done "
                  f"({took}{elapsed:.0f} s elapsed)", file=self.stream, flush=True)  # fmt: skip

    def update(self, n: int = 1) -> None:
        """Count ``n`` finished jobs without labels (tqdm's call)."""
        for _ in range(n):
            self.done()

    def close(self) -> None:
        """Close the bar; nothing is written after this."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None
        self.enabled = False

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _is_terminal(stream: IO[str]) -> bool:
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(isatty is not None and isatty())
    except ValueError:  # a closed stream
        return False
