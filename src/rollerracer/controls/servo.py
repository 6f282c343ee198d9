"""A PD servo in the hinge: a torque control that tracks a prescribed angle."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validate import non_negative, positive
from ..errors import ConfigError, InvalidParameterError
from .base import (
    AngleControl,
    TorqueControl,
    check_control_table,
    control_class,
    control_from_mapping,
    control_kinds,
    is_angle_control,
    register_control,
)
from .shift import shift_control

__all__ = ["Servo", "SERVO_KEYS"]

#: keys of a ``[control]`` table of kind "servo" (the reference is a sub-table)
SERVO_KEYS: tuple[str, ...] = ("kind", "kp", "kd", "torque_limit", "reference")


@register_control
@dataclass(frozen=True)
class Servo(TorqueControl):
    """A PD servo in the hinge tracking the angle control ``reference``.

    τ = clip(kp (φ_ref(t) - φ) + kd (φ_ref'(t) - φ'), -torque_limit, torque_limit).

    Attributes
    ----------
    reference
        any angle control (:class:`~rollerracer.controls.Harmonic`, ...).
    kp
        stiffness (> 0).
    kd
        damping (>= 0).
    torque_limit
        the motor's largest ``|τ|`` (> 0; ``inf`` = unlimited).
    """

    kind = "servo"
    nested = ("reference",)

    reference: AngleControl
    kp: float
    kd: float = 0.0
    torque_limit: float = math.inf

    def __post_init__(self) -> None:
        if not is_angle_control(self.reference):
            raise InvalidParameterError(
                f"a servo's reference must be an angle control (harmonic, fourier, ...), got "
                f"{self.reference!r}"
            )
        object.__setattr__(self, "kp", positive("kp", self.kp))
        object.__setattr__(self, "kd", non_negative("kd", self.kd))
        limit = self.torque_limit
        limit = float(limit) if isinstance(limit, int | float) and not isinstance(limit, bool) \
            else None
        if limit is None or math.isnan(limit) or not limit > 0:
            raise InvalidParameterError(
                f"torque_limit must be > 0 (or inf), got {self.torque_limit!r}"
            )
        object.__setattr__(self, "torque_limit", limit)

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], where: str = "") -> Servo:
        """Build from a ``[control]`` table with a ``[control.reference]`` angle table."""
        data = dict(data)
        cls.check_table(data, where)
        reference = data.get("reference")
        prefix = f"{where}: " if where else ""
        if not isinstance(reference, Mapping):
            raise ConfigError(
                f"{prefix}a servo needs a [control.reference] table holding an angle control, "
                f"got {reference!r}"
            )
        kind = reference.get("kind", "harmonic")
        if not issubclass(control_class(kind, where), AngleControl):
            angle = [k for k in control_kinds() if issubclass(control_class(k), AngleControl)]
            raise ConfigError(
                f"{prefix}[control.reference] must be an angle control, got kind {kind!r}; "
                f"allowed kinds: {', '.join(angle)}"
            )
        check_control_table(reference, f"{where} [control.reference]".strip())
        kwargs = {k: v for k, v in data.items() if k not in ("kind", "reference")}
        return cls(reference=control_from_mapping(reference, where), **kwargs)

    def as_dict(self) -> dict[str, Any]:
        """``{"kind": "servo", "kp", "kd", "torque_limit", "reference": {...}}``."""
        return {"kind": "servo", "kp": self.kp, "kd": self.kd, "torque_limit": self.torque_limit,
                "reference": self.reference.as_dict()}  # fmt: skip

    @property
    def period(self) -> float:
        """The reference's period."""
        return self.reference.period

    def initial(self) -> tuple[float, float]:
        """(φ, φ') of the reference at t = 0: the default initial hinge state."""
        return float(self.reference.phi(0.0)), float(self.reference.dphi(0.0))

    def torque(self, t: ArrayLike, phi: ArrayLike, dphi: ArrayLike) -> np.ndarray:
        """The PD law with saturation."""
        ref = self.reference
        raw = self.kp * (ref.phi(t) - np.asarray(phi)) + self.kd * (ref.dphi(t) - np.asarray(dphi))
        return np.clip(raw, -self.torque_limit, self.torque_limit)

    def shifted(self, offset: float) -> Servo:
        """The same servo tracking its reference started ``offset`` later."""
        return Servo(shift_control(self.reference, offset), self.kp, self.kd, self.torque_limit)
