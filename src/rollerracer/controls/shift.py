"""A control started later: t -> control(t + offset), for a run that starts at t0 > 0.

The engines integrate from t = 0; a scenario whose horizon starts at t0 (a continued run, a
feedback segment) runs the control shifted by t0 and adds t0 to the times. Harmonic and
Fourier gaits, torques and servos shift exactly into their own kinds (their ``shifted``
methods); any other control is wrapped here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .base import AngleControl, TorqueControl, is_angle_control

__all__ = ["ShiftedAngle", "ShiftedTorque", "shift_control"]


@dataclass(frozen=True)
class ShiftedAngle(AngleControl):
    """φ(t + offset) of another angle control."""

    kind = "shifted"

    control: Any
    offset: float

    @property
    def period(self) -> float:
        """The wrapped control's period."""
        return self.control.period

    def phi(self, t: ArrayLike) -> np.ndarray:
        """φ(t + offset)."""
        return self.control.phi(np.asarray(t, dtype=float) + self.offset)

    def dphi(self, t: ArrayLike) -> np.ndarray:
        """φ'(t + offset)."""
        return self.control.dphi(np.asarray(t, dtype=float) + self.offset)

    def ddphi(self, t: ArrayLike) -> np.ndarray:
        """φ''(t + offset)."""
        return self.control.ddphi(np.asarray(t, dtype=float) + self.offset)

    def phi_bounds(self) -> tuple[float, float] | None:
        """The wrapped control's bounds (a shift does not change the range)."""
        inner = getattr(self.control, "phi_bounds", None)
        return inner() if inner else None

    def dphi_bound(self) -> float | None:
        """The wrapped control's bound of |φ'|."""
        inner = getattr(self.control, "dphi_bound", None)
        return inner() if inner else None

    def ddphi_bound(self) -> float | None:
        """The wrapped control's bound of |φ''|."""
        inner = getattr(self.control, "ddphi_bound", None)
        return inner() if inner else None

    @property
    def centre(self) -> float:
        """The wrapped control's centre."""
        return float(getattr(self.control, "centre", 0.0))

    def shifted(self, offset: float) -> ShiftedAngle:
        """The shifts add up."""
        return ShiftedAngle(self.control, self.offset + float(offset))


@dataclass(frozen=True)
class ShiftedTorque(TorqueControl):
    """τ(t + offset, φ, φ') of another torque control."""

    kind = "shifted_torque"

    control: Any
    offset: float

    @property
    def period(self) -> float:
        """The wrapped control's period."""
        return self.control.period

    def torque(self, t: ArrayLike, phi: ArrayLike, dphi: ArrayLike) -> np.ndarray:
        """τ(t + offset, φ, φ')."""
        return self.control.torque(np.asarray(t, dtype=float) + self.offset, phi, dphi)

    def shifted(self, offset: float) -> ShiftedTorque:
        """The shifts add up."""
        return ShiftedTorque(self.control, self.offset + float(offset))


def shift_control(control: Any, offset: float) -> Any:
    """``control`` started ``offset`` later (itself when offset is 0)."""
    offset = float(offset)
    if offset == 0.0:
        return control
    method = getattr(control, "shifted", None)
    if method is not None:
        return method(offset)
    return ShiftedAngle(control, offset) if is_angle_control(control) else \
        ShiftedTorque(control, offset)
