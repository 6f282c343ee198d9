"""The prescribed hinge angles (kept for older imports: the controls live in
:mod:`rollerracer.controls`).

``Control`` is the structural protocol of an angle control (``phi``, ``dphi``, ``ddphi``,
``period``, ``as_dict``), so a duck-typed control of an older script still passes
``isinstance(c, Control)``; new controls subclass :class:`rollerracer.controls.AngleControl`.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from .controls import AngleControl, Fourier, Harmonic, control_class, control_kinds
from .controls import control_from_mapping as _any_control_from_mapping

__all__ = ["Control", "Harmonic", "Fourier", "control_from_mapping", "CONTROL_KEYS"]


@runtime_checkable
class Control(Protocol):
    """What the model and the integrator need from a prescribed angle (structural)."""

    @property
    def period(self) -> float: ...

    def phi(self, t: ArrayLike) -> np.ndarray: ...

    def dphi(self, t: ArrayLike) -> np.ndarray: ...

    def ddphi(self, t: ArrayLike) -> np.ndarray: ...

    def as_dict(self) -> dict[str, Any]: ...


#: allowed keys of an angle control's table, by kind (``kind`` itself is always allowed)
CONTROL_KEYS: dict[str, tuple[str, ...]] = {
    kind: control_class(kind).table_keys()
    for kind in control_kinds() if issubclass(control_class(kind), AngleControl)
}


def control_from_mapping(mapping) -> Any:
    """Any registered control from its table (:func:`rollerracer.controls.control_from_mapping`)."""
    return _any_control_from_mapping(mapping)
