"""Dry (Coulomb) friction of the ground: the law that lets the wheel pairs skid sideways.

The paper's knife edges hold whatever lateral force they need.  With :class:`Coulomb`, wheel
pair i holds only while the lateral reaction stays within the friction cone |F_i| <= mu N_i,
and skids against the force -mu N_i sign(s_i) otherwise (s_i its lateral velocity); the
skidding engine (:mod:`rollerracer.engines.skidding`) integrates that stick/slip motion.

The normal loads N_i are given directly (``normal_loads=(N1, N2)``) or follow from the masses
and the gravity g (``gravity=9.81``) by the static split of
:func:`rollerracer.symbolic.skidding.static_normal_loads` (the racer at rest with phi = 0 on a
level floor, the hinge stiff in pitch, no load transfer during the motion); the latter needs
:class:`~rollerracer.params.PhysicalParams` and is evaluated by
:func:`rollerracer.engines.skidding.normal_loads`.  This module only holds and checks the data.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ._validate import finite_float as _finite
from .errors import InvalidParameterError

__all__ = ["Coulomb"]


@dataclass(frozen=True)
class Coulomb:
    """Coulomb friction coefficient mu and the normal loads of the two wheel pairs.

    Attributes:
        mu: friction coefficient (>= 0; 0 is ice: the wheel pairs skid freely).
        normal_loads: (N1, N2), each > 0, in force units; or None to use ``gravity``.
        gravity: g > 0 for the static split of the weight (needs the physical parameters);
            exactly one of ``normal_loads`` and ``gravity`` must be given.
    """

    mu: float
    normal_loads: tuple[float, float] | None = None
    gravity: float | None = None

    def __post_init__(self) -> None:
        mu = _finite("mu", self.mu)
        if mu < 0:
            raise InvalidParameterError(f"mu must be >= 0, got {self.mu!r}")
        object.__setattr__(self, "mu", mu)
        if (self.normal_loads is None) == (self.gravity is None):
            raise InvalidParameterError(
                "give the normal loads (N1, N2) or the gravity g, exactly one of them; got "
                f"normal_loads={self.normal_loads!r}, gravity={self.gravity!r}"
            )
        if self.normal_loads is not None:
            object.__setattr__(self, "normal_loads", _loads(self.normal_loads))
        else:
            g = _finite("gravity", self.gravity)
            if not g > 0:
                raise InvalidParameterError(f"gravity must be > 0, got {self.gravity!r}")
            object.__setattr__(self, "gravity", g)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready fields."""
        return {
            "mu": self.mu,
            "normal_loads": None if self.normal_loads is None else list(self.normal_loads),
            "gravity": self.gravity,
        }


def _loads(value: Any) -> tuple[float, float]:
    if isinstance(value, str | bytes) or not isinstance(value, Sequence | tuple):
        try:
            value = tuple(value)
        except TypeError:
            raise InvalidParameterError(
                f"normal_loads must be two numbers (N1, N2), got {value!r}"
            ) from None
    if len(value) != 2:
        raise InvalidParameterError(f"normal_loads must be two numbers (N1, N2), got {value!r}")
    loads = tuple(_finite(f"N{i}", v) for i, v in enumerate(value, start=1))
    for i, n in enumerate(loads, start=1):
        if not n > 0:
            raise InvalidParameterError(f"N{i} must be > 0, got {value[i - 1]!r}")
    return loads[0], loads[1]
