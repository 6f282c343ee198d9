"""Export of a physical scenario to other simulators' model formats.

* :mod:`.mjcf` -- an MJCF model for MuJoCo (written as XML text with the standard library;
  MuJoCo itself is not imported here) and the tabulated gait beside it.
"""

from __future__ import annotations

from . import mjcf

__all__ = ["mjcf"]
