"""The periodic prescribed angles: the paper's harmonic gait, Fourier series, and a hold.

* :class:`Harmonic` -- φ(t) = α sin Ωt + β, the control of every figure of the paper;
* :class:`Fourier` -- any finite Fourier series with base frequency Ω;
* :class:`Hold` -- a constant angle (a segment of a schedule that keeps the hinge still).

A harmonic gait is the Fourier series a0 = β, sin = (α,): :meth:`Harmonic.fourier` is the one
place that says so; the grid engine, the optimiser and the shift of a gait in time use it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validate import check_keys, finite_float, positive
from ..errors import InvalidParameterError
from .base import PeriodicControl, register_control

__all__ = ["Harmonic", "Fourier", "Hold"]


def _coefficients(name: str, values: Any) -> tuple[float, ...]:
    if isinstance(values, str | bytes) or not hasattr(values, "__iter__"):
        raise InvalidParameterError(f"{name} must be a sequence of numbers, got {values!r}")
    return tuple(finite_float(f"{name}[{i}]", v) for i, v in enumerate(values))


def _check_coefficients(control: Any, names: tuple[str, ...]) -> None:
    """ConfigError naming a coefficient that ``control`` does not have."""
    check_keys(names, control.coefficient_names(), f"coefficient(s) of a {control.kind} control")


@register_control
@dataclass(frozen=True)
class Harmonic(PeriodicControl):
    """φ(t) = alpha sin(Omega t) + beta, the control used for every figure of the paper.

    Attributes:
        alpha: amplitude (any finite value; 0 gives the constant angle beta).
        Omega: angular frequency (> 0); the period is 2π/Omega.
        beta: mean angle.
    """

    kind = "harmonic"

    alpha: float
    Omega: float
    beta: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "alpha", finite_float("alpha", self.alpha))
        object.__setattr__(self, "Omega", positive("Omega", self.Omega))
        object.__setattr__(self, "beta", finite_float("beta", self.beta))

    @property
    def period(self) -> float:
        """The period T = 2π/Omega."""
        return 2.0 * math.pi / self.Omega

    def phi(self, t: ArrayLike) -> np.ndarray:
        """φ(t)."""
        t = np.asarray(t, dtype=float)
        return self.alpha * np.sin(self.Omega * t) + self.beta

    def dphi(self, t: ArrayLike) -> np.ndarray:
        """φ'(t) = alpha Omega cos(Omega t)."""
        t = np.asarray(t, dtype=float)
        return self.alpha * self.Omega * np.cos(self.Omega * t)

    def ddphi(self, t: ArrayLike) -> np.ndarray:
        """φ''(t) = -alpha Omega**2 sin(Omega t)."""
        t = np.asarray(t, dtype=float)
        return -self.alpha * self.Omega**2 * np.sin(self.Omega * t)

    @property
    def centre(self) -> float:
        """The mean angle beta."""
        return self.beta

    def exact_range(self) -> tuple[float, float, float]:
        """φ attains exactly ``[beta - |alpha|, beta + |alpha|]``."""
        return self.beta, -abs(self.alpha), abs(self.alpha)

    def phi_bounds(self) -> tuple[float, float]:
        """``[beta - |alpha|, beta + |alpha|]`` (exact)."""
        return self.beta - abs(self.alpha), self.beta + abs(self.alpha)

    def dphi_bound(self) -> float:
        """``|alpha| Omega``."""
        return abs(self.alpha) * self.Omega

    def ddphi_bound(self) -> float:
        """``|alpha| Omega**2``."""
        return abs(self.alpha) * self.Omega**2

    def fourier(self) -> Fourier:
        """The same φ as a Fourier series: a0 = beta, sin = (alpha,)."""
        return Fourier(Omega=self.Omega, a0=self.beta, sin=(self.alpha,))

    def shifted(self, offset: float) -> Fourier:
        """φ(t + offset), exactly, as a Fourier series."""
        return self.fourier().shifted(offset)

    def coefficient_names(self) -> tuple[str, ...]:
        """The coefficients :meth:`input_derivatives` differentiates by: alpha, Omega, beta."""
        return ("alpha", "Omega", "beta")

    def input_derivatives(self, t: ArrayLike, names: tuple[str, ...]) -> np.ndarray:
        """d(φ, φ', φ'')/d(coefficient) at ``t``, exactly.

        Returns an array of shape ``(len(names), 3, *t.shape)``: by alpha (sin, Ω cos, -Ω² sin
        of Ωt), by beta (1, 0, 0), by Omega the derivatives of α sin Ωt, α Ω cos Ωt and
        -α Ω² sin Ωt (written out here: the run's right-hand side calls this every step).
        """
        _check_coefficients(self, names)
        t = np.asarray(t, dtype=float)
        a, w = self.alpha, self.Omega
        s, c = np.sin(w * t), np.cos(w * t)
        rows = {
            "alpha": (s, w * c, -w**2 * s),
            "beta": (np.ones_like(t), np.zeros_like(t), np.zeros_like(t)),
            "Omega": (a * t * c, a * c - a * w * t * s, -2.0 * a * w * s - a * w**2 * t * c),
        }
        return np.array([rows[n] for n in names], dtype=float).reshape(len(names), 3, *t.shape)


@register_control
@dataclass(frozen=True)
class Fourier(PeriodicControl):
    """A finite Fourier series with base frequency Omega.

    φ(t) = a0 + Σ_{n>=1} (cos[n-1] cos(nΩt) + sin[n-1] sin(nΩt)).

    Attributes
    ----------
    Omega
        base angular frequency (> 0); the period is 2π/Omega.
    a0
        constant term (the mean angle).
    cos
        coefficients of cos(nΩt), n = 1, 2, ...; stored as a tuple of floats.
    sin
        coefficients of sin(nΩt), n = 1, 2, ...; a tuple of floats, possibly of another
        length than ``cos``.
    """

    kind = "fourier"

    Omega: float
    a0: float = 0.0
    cos: tuple[float, ...] = ()
    sin: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "Omega", positive("Omega", self.Omega))
        object.__setattr__(self, "a0", finite_float("a0", self.a0))
        object.__setattr__(self, "cos", _coefficients("cos", self.cos))
        object.__setattr__(self, "sin", _coefficients("sin", self.sin))

    @property
    def period(self) -> float:
        """The period T = 2π/Omega."""
        return 2.0 * math.pi / self.Omega

    @property
    def harmonics(self) -> int:
        """The number of harmonics N (the longer of ``cos`` and ``sin``)."""
        return max(len(self.cos), len(self.sin))

    def coefficient_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(a, b, w): the cos and sin coefficients padded to N, and the frequencies nΩ."""
        n = self.harmonics
        a = np.zeros(n)
        b = np.zeros(n)
        a[: len(self.cos)] = self.cos
        b[: len(self.sin)] = self.sin
        return a, b, self.Omega * np.arange(1, n + 1)

    def _terms(self, t: ArrayLike) -> tuple[np.ndarray, ...]:
        """(cos nΩt, sin nΩt, a_n, b_n, nΩ) for the harmonics n = 1..N."""
        t = np.asarray(t, dtype=float)
        a, b, w = self.coefficient_arrays()
        arg = np.multiply.outer(t, w)
        return np.cos(arg), np.sin(arg), a, b, w

    def phi(self, t: ArrayLike) -> np.ndarray:
        """φ(t)."""
        c, s, a, b, _ = self._terms(t)
        return self.a0 + c @ a + s @ b

    def dphi(self, t: ArrayLike) -> np.ndarray:
        """φ'(t) = Σ nΩ (sin[n-1] cos nΩt - cos[n-1] sin nΩt)."""
        c, s, a, b, w = self._terms(t)
        return c @ (w * b) - s @ (w * a)

    def ddphi(self, t: ArrayLike) -> np.ndarray:
        """φ''(t) = -Σ (nΩ)**2 (cos[n-1] cos nΩt + sin[n-1] sin nΩt)."""
        c, s, a, b, w = self._terms(t)
        return -(c @ (w**2 * a) + s @ (w**2 * b))

    @property
    def centre(self) -> float:
        """The mean angle a0."""
        return self.a0

    def dphi_bound(self) -> float:
        """Σ nΩ sqrt(a_n² + b_n²)."""
        a, b, w = self.coefficient_arrays()
        return float(np.sum(w * np.hypot(a, b)))

    def ddphi_bound(self) -> float:
        """Σ (nΩ)² sqrt(a_n² + b_n²)."""
        a, b, w = self.coefficient_arrays()
        return float(np.sum(w**2 * np.hypot(a, b)))

    def phi_bounds(self, samples: int = 4096) -> tuple[float, float]:
        """A rigorous enclosure of the range of φ: the extremes of ``samples`` values over a
        period widened by K h²/8 (K the bound of ``|φ''|``, h the spacing), the most φ can pass
        a sampled value between two samples."""
        t = np.linspace(0.0, self.period, samples + 1)
        phi = self.phi(t)
        slack = self.ddphi_bound() * (self.period / samples) ** 2 / 8.0
        return float(phi.min() - slack), float(phi.max() + slack)

    def fourier(self) -> Fourier:
        """Itself."""
        return self

    def coefficient_names(self) -> tuple[str, ...]:
        """The coefficients :meth:`input_derivatives` differentiates by: Omega, a0,
        ``cos[i]`` and ``sin[i]`` (the i-th entry of ``cos``/``sin``, from 0)."""
        return ("Omega", "a0", *(f"cos[{i}]" for i in range(len(self.cos))),
                *(f"sin[{i}]" for i in range(len(self.sin))))  # fmt: skip

    def input_derivatives(self, t: ArrayLike, names: tuple[str, ...]) -> np.ndarray:
        """d(φ, φ', φ'')/d(coefficient) at ``t``, exactly.

        Returns an array of shape ``(len(names), 3, *t.shape)``. With φ(t) = g(Ωt):
        dφ/dΩ = t φ'/Ω, dφ'/dΩ = (φ' + t φ'')/Ω, dφ''/dΩ = (2 φ'' + t φ^(3))/Ω; each
        harmonic's coefficient enters linearly.
        """
        _check_coefficients(self, names)
        t = np.asarray(t, dtype=float)
        out = np.zeros((len(names), 3, *t.shape))
        c, s, a, b, w = self._terms(t)
        for row, name in enumerate(names):
            if name == "a0":
                out[row, 0] = 1.0
            elif name == "Omega":
                d1, d2 = self.dphi(t), self.ddphi(t)
                d3 = s @ (w**3 * a) - c @ (w**3 * b)
                out[row] = np.stack((t * d1, d1 + t * d2, 2.0 * d2 + t * d3)) / self.Omega
            else:
                n = int(name[4:-1])
                cn, sn, wn = c[..., n], s[..., n], w[n]
                if name.startswith("cos"):
                    out[row] = np.stack((cn, -wn * sn, -wn**2 * cn))
                else:
                    out[row] = np.stack((sn, wn * cn, -wn**2 * sn))
        return out

    def shifted(self, offset: float) -> Fourier:
        """φ(t + offset), exactly: each harmonic's (a_n, b_n) rotated by nΩ offset."""
        a, b, w = self.coefficient_arrays()
        c, s = np.cos(w * offset), np.sin(w * offset)
        return Fourier(Omega=self.Omega, a0=self.a0, cos=tuple(a * c + b * s),
                       sin=tuple(b * c - a * s))  # fmt: skip


@register_control
@dataclass(frozen=True)
class Hold(PeriodicControl):
    """φ(t) = angle: the hinge held still (periodic with any period; ``period`` is nominal).

    Attributes:
        angle: the held angle.
        period: a nominal time scale (> 0; default 1): the engines' step scale.
    """

    kind = "hold"

    angle: float = 0.0
    period: float = 1.0  # type: ignore[assignment]

    def __post_init__(self) -> None:
        object.__setattr__(self, "angle", finite_float("angle", self.angle))
        object.__setattr__(self, "period", positive("period", self.period))

    def phi(self, t: ArrayLike) -> np.ndarray:
        """The held angle, at every t."""
        return np.full(np.shape(t), self.angle)

    def dphi(self, t: ArrayLike) -> np.ndarray:
        """0."""
        return np.zeros(np.shape(t))

    def ddphi(self, t: ArrayLike) -> np.ndarray:
        """0."""
        return np.zeros(np.shape(t))

    @property
    def centre(self) -> float:
        """The held angle."""
        return self.angle

    def exact_range(self) -> tuple[float, float, float]:
        """The single value ``angle``."""
        return self.angle, 0.0, 0.0

    def phi_bounds(self) -> tuple[float, float]:
        """(angle, angle)."""
        return self.angle, self.angle

    def dphi_bound(self) -> float:
        """0."""
        return 0.0

    def ddphi_bound(self) -> float:
        """0."""
        return 0.0

    def fourier(self) -> Fourier:
        """The constant series a0 = angle (base frequency 2π/period)."""
        return Fourier(Omega=2.0 * math.pi / self.period, a0=self.angle)

    def shifted(self, offset: float) -> Hold:
        """Itself (a constant does not change with time)."""
        return self
