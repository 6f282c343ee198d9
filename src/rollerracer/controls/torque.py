"""Hinge torque controls: the hinge driven by a motor instead of a prescribed angle.

A torque control gives the torque τ that the motor in the hinge exerts on platform 2 (and -τ
on platform 1) as ``torque(t, phi, dphi)``, vectorised over arrays of equal shape; the hinge
angle φ then becomes a coordinate of the state (the ``torque`` engine).

* :class:`HarmonicTorque` -- τ(t) = amplitude sin(Ωt) + bias;
* :class:`FourierTorque` -- a finite Fourier series in t;
* :class:`TabulatedTorque` -- a quintic spline through samples (t_i, τ_i), e.g. the torque of a
  kinematic run fed back to the torque-driven model;
* :class:`~rollerracer.controls.servo.Servo` -- a PD servo tracking an angle control.

Both series share the table ``kind = "torque"``: (amplitude, Omega, bias) is harmonic,
(Omega, a0, cos, sin) a Fourier series.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validate import check_keys, finite_float, positive
from ..errors import ConfigError, InvalidParameterError
from .base import TorqueControl, register_control
from .periodic import Fourier

__all__ = ["HarmonicTorque", "FourierTorque", "TabulatedTorque", "TORQUE_KEYS"]

#: keys of a ``[control]`` table of kind "torque" (harmonic: amplitude, Omega, bias; Fourier:
#: Omega, a0, cos, sin)
TORQUE_KEYS: tuple[str, ...] = ("kind", "amplitude", "Omega", "bias", "a0", "cos", "sin")


@register_control
@dataclass(frozen=True)
class HarmonicTorque(TorqueControl):
    """τ(t) = amplitude sin(Omega t) + bias (Omega > 0)."""

    kind = "torque"

    amplitude: float
    Omega: float
    bias: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "amplitude", finite_float("amplitude", self.amplitude))
        object.__setattr__(self, "Omega", positive("Omega", self.Omega))
        object.__setattr__(self, "bias", finite_float("bias", self.bias))

    @classmethod
    def table_keys(cls) -> tuple[str, ...]:
        """The keys of both torque series (the table decides which one it is)."""
        return TORQUE_KEYS

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], where: str = "") -> TorqueControl:
        """A harmonic torque (amplitude, Omega, bias) or a Fourier one (Omega, a0, cos, sin)."""
        data = dict(data)
        check_keys(data, TORQUE_KEYS, "key(s) for a torque control", where)
        data.pop("kind", None)
        fourier = {"a0", "cos", "sin"} & set(data)
        harmonic = {"amplitude", "bias"} & set(data)
        prefix = f"{where}: " if where else ""
        if fourier and harmonic:
            raise ConfigError(
                f"{prefix}a torque control is harmonic (amplitude, Omega, bias) or Fourier "
                f"(Omega, a0, cos, sin), got both {sorted(harmonic)} and {sorted(fourier)}"
            )
        if "Omega" not in data:
            raise ConfigError(f"{prefix}missing key 'Omega' for a torque control")
        if fourier:
            return FourierTorque(**data)
        if "amplitude" not in data:
            raise ConfigError(f"{prefix}missing key 'amplitude' for a harmonic torque control")
        return cls(**data)

    @property
    def period(self) -> float:
        """2π/Omega."""
        return 2.0 * math.pi / self.Omega

    def torque(self, t: ArrayLike, phi: ArrayLike = 0.0, dphi: ArrayLike = 0.0) -> np.ndarray:
        """τ(t); the state is not used."""
        t = np.asarray(t, dtype=float)
        return self.amplitude * np.sin(self.Omega * t) + self.bias

    def series(self) -> FourierTorque:
        """The same torque as a Fourier series (a0 = bias, sin = (amplitude,))."""
        return FourierTorque(Omega=self.Omega, a0=self.bias, sin=(self.amplitude,))

    def shifted(self, offset: float) -> FourierTorque:
        """τ(t + offset), exactly, as a Fourier series."""
        return self.series().shifted(offset)


@dataclass(frozen=True)
class FourierTorque(TorqueControl):
    """τ(t) = a0 + Σ_n (cos[n-1] cos(nΩt) + sin[n-1] sin(nΩt)) (table kind "torque")."""

    kind = "torque"

    Omega: float
    a0: float = 0.0
    cos: tuple[float, ...] = ()
    sin: tuple[float, ...] = ()
    _series: Fourier = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        series = Fourier(Omega=self.Omega, a0=self.a0, cos=self.cos, sin=self.sin)  # validates
        for name in ("Omega", "a0", "cos", "sin"):
            object.__setattr__(self, name, getattr(series, name))
        object.__setattr__(self, "_series", series)

    @property
    def period(self) -> float:
        """2π/Omega."""
        return self._series.period

    def torque(self, t: ArrayLike, phi: ArrayLike = 0.0, dphi: ArrayLike = 0.0) -> np.ndarray:
        """τ(t); the state is not used."""
        return self._series.phi(t)

    def shifted(self, offset: float) -> FourierTorque:
        """τ(t + offset), exactly (the coefficients rotated)."""
        s = self._series.shifted(offset)
        return FourierTorque(Omega=s.Omega, a0=s.a0, cos=s.cos, sin=s.sin)


@register_control
@dataclass(frozen=True, eq=False)
class TabulatedTorque(TorqueControl):
    """τ(t) through samples (times, values) by a quintic interpolating spline.

    ``period`` is only a time scale for the engine (default: the sampled span). Its table
    holds the samples, so a configuration replays it exactly.
    """

    kind = "tabulated"

    times: np.ndarray
    values: np.ndarray
    period: float = 0.0  # type: ignore[assignment]

    def __post_init__(self) -> None:
        from scipy.interpolate import make_interp_spline

        try:
            times = np.asarray(self.times, dtype=float)
            values = np.asarray(self.values, dtype=float)
        except (TypeError, ValueError):
            raise InvalidParameterError(
                f"times and values must be arrays of numbers, got {self.times!r}, "
                f"{self.values!r}"
            ) from None
        if times.ndim != 1 or times.shape != values.shape or times.size < 6:
            raise InvalidParameterError(
                f"times and values must be 1-D of equal length >= 6, got shapes {times.shape} "
                f"and {values.shape}"
            )
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(values))):
            raise InvalidParameterError("times and values must be finite")
        if np.any(np.diff(times) <= 0):
            raise InvalidParameterError("times must be strictly increasing")
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "values", values)
        span = float(times[-1] - times[0])
        object.__setattr__(self, "period", positive("period", self.period or span))
        object.__setattr__(self, "_spline", make_interp_spline(times, values, k=5))

    def torque(self, t: ArrayLike, phi: ArrayLike = 0.0, dphi: ArrayLike = 0.0) -> np.ndarray:
        """τ(t) interpolated (t must lie in the sampled span)."""
        return self._spline(np.asarray(t, dtype=float))

    def as_dict(self) -> dict[str, Any]:
        """``{"kind": "tabulated", "times": [...], "values": [...], "period": ...}``."""
        return {"kind": self.kind, "times": self.times.tolist(),
                "values": self.values.tolist(), "period": self.period}  # fmt: skip

    def shifted(self, offset: float) -> TabulatedTorque:
        """τ(t + offset): the same samples at times - offset."""
        return TabulatedTorque(self.times - offset, self.values, self.period)
