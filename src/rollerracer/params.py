"""Parameters of the Roller Racer.

Two immutable, validated parameter sets:

* :class:`ReducedParams` -- the combinations that enter the reduced equation (2.6) of the paper
  (J1, J2, M, c1, c2, delta, eps, and the friction data k1, k2, b1, b2). The paper's figures are
  given in these numbers, which are dimensionless: any consistent units will do.
* :class:`PhysicalParams` -- masses, lengths, central moments of inertia, wheel radii and
  friction coefficients of the two platforms, converted by :meth:`PhysicalParams.reduced`.

Validation happens in ``__post_init__`` so an invalid object can never exist; every message
quotes the offending value, e.g. ``"M must be > 0, got -1.0"``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ._validate import check_keys, finite_float, non_negative, positive
from .errors import ConfigError, InvalidParameterError

__all__ = ["ReducedParams", "PhysicalParams"]


def _field_names(cls: type) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(cls) if f.init)


def _required_names(cls: type) -> tuple[str, ...]:
    return tuple(
        f.name
        for f in dataclasses.fields(cls)
        if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
    )


def _from_mapping(cls: type, mapping: Mapping[str, Any], what: str):
    """Build ``cls`` from a mapping: unknown and missing keys are ConfigErrors."""
    check_keys(mapping, _field_names(cls), f"{what} key(s)")
    missing = [k for k in _required_names(cls) if k not in mapping]
    if missing:
        raise ConfigError(
            f"missing {what} key(s) {', '.join(map(repr, missing))}; "
            f"required keys: {', '.join(_required_names(cls))}"
        )
    return cls(**dict(mapping))


@dataclass(frozen=True)
class ReducedParams:
    """The paper's reduced parameters (notation of (2.6)).

    Attributes:
        J1, J2: inertia combinations of (2.6) (J1 > 0; J2 may have either sign).
        M: total mass m1 + m2 (> 0).
        c1, c2: distances from the hinge P to the wheel-pair centres C1 and C2.
        delta: c1 a2 m2 - c2 a1 m1.
        eps: m1 a1 - c1 m2.
        k1, k2: viscous friction coefficients kappa_i / h_i**2 (>= 0; 0 = no friction).
        b1, b2: half-tracks of the wheel pairs (>= 0; they matter only with friction).

    All values are coerced to float and must be finite.
    """

    J1: float
    J2: float
    M: float
    c1: float
    c2: float
    delta: float
    eps: float
    k1: float = 0.0
    k2: float = 0.0
    b1: float = 0.0
    b2: float = 0.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, finite_float(f.name, getattr(self, f.name)))
        positive("M", self.M)
        positive("J1", self.J1)
        for name in ("k1", "k2", "b1", "b2"):
            non_negative(name, getattr(self, name))

    @property
    def has_friction(self) -> bool:
        """True when viscous friction acts (k1 > 0 or k2 > 0)."""
        return self.k1 > 0 or self.k2 > 0

    def replace(self, **changes: float) -> ReducedParams:
        """Return a copy with some fields changed (validated again).

        Raises:
            ConfigError: a key is not a field; the message lists the fields.
        """
        check_keys(changes, _field_names(ReducedParams), "parameter key(s)")
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, float]:
        """The fields as a plain ``{name: float}`` dict, in declaration order."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any]) -> ReducedParams:
        """Build from a mapping such as a TOML ``[params]`` table.

        Raises
        ------
        ConfigError
            unknown keys (the message lists the allowed ones) or missing
            required keys.
        InvalidParameterError
            a value is out of range or not finite.
        """
        return _from_mapping(cls, mapping, "parameter")


@dataclass(frozen=True)
class PhysicalParams:
    """Physical description of the two platforms, converted to :class:`ReducedParams`.

    Geometry (Fig. 2 of the paper), with tau_i the unit vector along the wheel plane of platform
    i: C1 = P + c1 tau1 (ahead of the hinge), A1 = P + (c1 + a1) tau1, C2 = P - c2 tau2 (behind
    the hinge), A2 = P - (c2 - a2) tau2.

    Attributes:
        m1, m2: platform masses (> 0).
        a1, a2: offsets of the centres of mass A1, A2 from C1, C2 (see the geometry above).
        c1, c2: distances from the hinge P to the wheel-pair centres C1, C2.
        I1, I2: CENTRAL moments of inertia of the platforms (about A1, A2; > 0).
        b1, b2: half-tracks of the wheel pairs (>= 0).
        h1, h2: wheel radii (> 0), or None when unknown (then no wheel angles and no friction).
        kappa1, kappa2: viscous friction coefficients of the Rayleigh function (>= 0).

    Why central moments: the paper's kinetic energy T is written with the moments about P, but
    the J1 and J2 printed with (2.6) are correct only when I1, I2 are the moments about the
    centres of mass. This class therefore takes central moments; the moments about the hinge
    are available as :attr:`moment_about_hinge_1` and :attr:`moment_about_hinge_2`.

    ``formal=True`` lifts the positivity of I1 and I2 (and nothing else): the paper's figures
    have no realisation with positive central moments, yet their equations are those of a
    formal mechanical system, which the Newton-Euler check of the reactions uses.
    """

    m1: float
    m2: float
    a1: float
    a2: float
    c1: float
    c2: float
    I1: float
    I2: float
    b1: float = 0.0
    b2: float = 0.0
    h1: float | None = None
    h2: float | None = None
    kappa1: float = 0.0
    kappa2: float = 0.0
    formal: bool = dataclasses.field(default=False, kw_only=True)

    def __post_init__(self) -> None:
        if not isinstance(self.formal, bool):
            raise InvalidParameterError(f"formal must be True or False, got {self.formal!r}")
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.name == "formal" or (f.name in ("h1", "h2") and value is None):
                continue
            object.__setattr__(self, f.name, finite_float(f.name, value))
        for name in ("m1", "m2") + (() if self.formal else ("I1", "I2")):
            positive(name, getattr(self, name))
        for name in ("b1", "b2", "kappa1", "kappa2"):
            non_negative(name, getattr(self, name))
        for i in (1, 2):
            h = getattr(self, f"h{i}")
            if h is not None:
                positive(f"h{i}", h)
            kappa = getattr(self, f"kappa{i}")
            if kappa > 0 and h is None:
                raise InvalidParameterError(
                    f"kappa{i} = {kappa!r} > 0 needs the wheel radius h{i}, got None"
                )

    @property
    def moment_about_hinge_1(self) -> float:
        """Moment of inertia of platform 1 about the hinge P: I1 + m1 (c1 + a1)**2."""
        return self.I1 + self.m1 * (self.c1 + self.a1) ** 2

    @property
    def moment_about_hinge_2(self) -> float:
        """Moment of inertia of platform 2 about the hinge P: I2 + m2 (c2 - a2)**2."""
        return self.I2 + self.m2 * (self.c2 - self.a2) ** 2

    def reduced(self) -> ReducedParams:
        """The paper's reduced parameters of (2.6), with k_i = kappa_i / h_i**2.

        J1 = I1 + I2 + m1 a1**2 + m2 (a2**2 + c1**2 - c2**2), J2 = I2 + m2 (a2**2 - c2**2),
        M = m1 + m2, delta = c1 a2 m2 - c2 a1 m1, eps = m1 a1 - c1 m2 (I1, I2 central).

        Raises:
            InvalidParameterError: the resulting J1 is not positive, or a reduced value
                leaves floating point (the message names it and quotes the most extreme
                physical value).
        """
        m1, m2, a1, a2, c1, c2 = self.m1, self.m2, self.a1, self.a2, self.c1, self.c2
        formulas = {
            "J1": lambda: self.I1 + self.I2 + m1 * a1**2 + m2 * (a2**2 + c1**2 - c2**2),
            "J2": lambda: self.I2 + m2 * (a2**2 - c2**2),
            "M": lambda: m1 + m2,
            "delta": lambda: c1 * a2 * m2 - c2 * a1 * m1,
            "eps": lambda: m1 * a1 - c1 * m2,
            "k1": lambda: self.kappa1 / self.h1**2 if self.h1 is not None and self.kappa1 else 0.0,
            "k2": lambda: self.kappa2 / self.h2**2 if self.h2 is not None and self.kappa2 else 0.0,
        }
        values = {}
        for name, formula in formulas.items():
            try:
                values[name] = formula()  # Python floats: ** overflows with an error
            except (OverflowError, ZeroDivisionError):
                values[name] = math.nan
            if not math.isfinite(values[name]):
                raise InvalidParameterError(
                    f"the physical parameters give a reduced {name} beyond floating point "
                    f"(overflow or division by an underflowed h**2): {self._extreme()}")
        return ReducedParams(c1=c1, c2=c2, b1=self.b1, b2=self.b2, **values)

    def _extreme(self) -> str:
        """The field farthest from 1 in magnitude, as ``name = value`` (for messages)."""
        fields = {k: v for k, v in self.as_dict().items() if isinstance(v, float) and v != 0}
        name = max(fields, key=lambda k: abs(math.log10(abs(fields[k]))))
        return f"{name} = {fields[name]!r}"

    def as_dict(self) -> dict[str, float | None]:
        """The fields as a plain dict, in declaration order (``formal`` only when True)."""
        values = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        if not self.formal:
            del values["formal"]
        return values

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any]) -> PhysicalParams:
        """Build from a mapping; unknown or missing keys raise ConfigError."""
        return _from_mapping(cls, mapping, "physical parameter")
