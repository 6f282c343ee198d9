"""The catalogue of study quantities: a registry of what a sweep can compute at a point.

A *group* is one computation at a parameter point (``analyze()``, one trajectory, one slip
search); a *quantity* is one number (or a short vector) read off a group's result. Quantities
of the same group with the same options share one computation per point. A group may also
have a vectorised path over a whole chunk of points (``grid``): the analysis group uses
:func:`rollerracer.analysis.grid.grid_quantities` for the quantities that it supports.

Other parts of the package extend the catalogue by calling :func:`register_group` and
:func:`register_quantity` in a module listed in :data:`EXTENSION_MODULES` (imported on first
use of the catalogue), e.g. the hinge-torque or skidding quantities.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from .._validate import integer_at_least
from ..errors import ConfigError
from ..scenario import Scenario, ScenarioView

__all__ = [
    "Point",
    "Option",
    "Group",
    "Quantity",
    "register_group",
    "register_quantity",
    "group",
    "quantity",
    "quantity_names",
    "groups",
    "ERROR_CODES",
    "EXTENSION_MODULES",
]

#: modules that register quantities when imported (built-ins first)
EXTENSION_MODULES: tuple[str, ...] = ("rollerracer.studies.quantities",)

#: error codes stored per point in the ``error`` variable of a study (0: no error)
ERROR_CODES: dict[str, int] = {
    "ok": 0,
    "invalid_value": 1,      # a parameter or option value breaks its rule (M <= 0, ...)
    "singular_control": 2,   # S1 = c1 cos(phi) + c2 vanishes along the control
    "unresolved": 3,         # the grid did not resolve the spectra (near-singular point)
    "integration_error": 4,  # the integrator failed
    "error": 5,              # any other RollerRacerError
    "unexpected": 6,         # an exception that is not a RollerRacerError (a bug)
}


@dataclass(frozen=True)
class Point(ScenarioView):
    """One parameter point of a study: its problem, a :class:`~rollerracer.scenario.Scenario`
    (read through :class:`~rollerracer.scenario.ScenarioView`: ``params``, ``control``,
    ``initial``, ``t_end``, ``physical``). ``t_end`` is the study's default horizon; a group
    reads its own from ``options``."""

    scenario: Scenario


@dataclass(frozen=True)
class Option:
    """An option of a group: default, a parser (value -> value, raising ConfigError), help.

    ``sweepable`` options are numbers that may also be study axes (e.g. the friction
    coefficient mu of the slip search).
    """

    default: Any
    parse: Callable[[str, Any], Any]
    help: str
    sweepable: bool = False


@dataclass(frozen=True)
class Group:
    """A computation at one point shared by the quantities of the group.

    ``compute(point, options)`` returns the result the quantities' ``extract`` read.
    ``grid(points, options, names)``, if given, evaluates the quantities ``names`` of the group
    over a whole chunk at once (see :mod:`rollerracer.studies.quantities`).
    ``torque_options`` is None for a group that needs a prescribed hinge angle; for one that
    also runs with a torque-driven hinge (a base such as ``servo_fig3``), the allowed values
    of the options that then change, the first one the default (``{"engine": ("torque",
    "auto")}``).
    """

    name: str
    compute: Callable[[Point, Mapping[str, Any]], Any]
    options: Mapping[str, Option] = field(default_factory=dict)
    description: str = ""
    grid: Callable[..., Any] | None = None
    torque_options: Mapping[str, tuple[Any, ...]] | None = None


@dataclass(frozen=True)
class Quantity:
    """One quantity of the catalogue.

    Attributes:
        name: the key in a study file and the variable name in the result.
        group: the group that computes it.
        long_name, units: the attributes of the result variable ("1": dimensionless; the
            model is dimensionless, so time, length and speed are in its units).
        extract: the value from the group's result (a float, or a sequence of ``size``).
        dims: an extra dimension (name, size) for vector quantities, or None.
        flags: for coded categories, the meanings of the values 0, 1, ... (CF flag_meanings).
        grid: True when the group's vectorised path computes it.
        description: one sentence for the documentation.
    """

    name: str
    group: str
    long_name: str
    units: str
    extract: Callable[[Any], Any]
    dims: tuple[str, int] | None = None
    flags: tuple[str, ...] | None = None
    grid: bool = False
    description: str = ""


_GROUPS: dict[str, Group] = {}
_QUANTITIES: dict[str, Quantity] = {}
_loaded = False


def register_group(g: Group) -> Group:
    """Add a group to the catalogue (a name can be registered once)."""
    if g.name in _GROUPS:
        raise ValueError(f"group {g.name!r} is already registered")
    _GROUPS[g.name] = g
    return g


def register_quantity(q: Quantity) -> Quantity:
    """Add a quantity to the catalogue; its group must be registered first."""
    if q.name in _QUANTITIES:
        raise ValueError(f"quantity {q.name!r} is already registered")
    if q.group not in _GROUPS:
        raise ValueError(f"quantity {q.name!r}: unknown group {q.group!r}")
    _QUANTITIES[q.name] = q
    return q


def _load() -> None:
    global _loaded
    if not _loaded:
        _loaded = True
        for module in EXTENSION_MODULES:
            importlib.import_module(module)


def quantity_names() -> tuple[str, ...]:
    """Every registered quantity, in registration order."""
    _load()
    return tuple(_QUANTITIES)


def quantity(name: str) -> Quantity:
    """The quantity ``name``.

    Raises:
        ConfigError: an unknown name (the message lists the known ones).
    """
    _load()
    try:
        return _QUANTITIES[name]
    except KeyError:
        raise ConfigError(
            f"unknown quantity {name!r}; known: {', '.join(_QUANTITIES)}"
        ) from None


def group(name: str) -> Group:
    """The group ``name``."""
    _load()
    return _GROUPS[name]


def groups() -> tuple[Group, ...]:
    """Every registered group."""
    _load()
    return tuple(_GROUPS.values())


# --- option parsers shared by the groups -----------------------------------------------------
def positive_float(name: str, value: Any) -> float:
    """A finite float > 0 (ConfigError quoting the value otherwise)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"{name} must be a number, got {value!r}")
    if not (math.isfinite(value) and value > 0):
        raise ConfigError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def optional_positive_float(name: str, value: Any) -> float | None:
    """None or a finite float > 0."""
    return None if value is None else positive_float(name, value)


def choice(*allowed: str) -> Callable[[str, Any], str]:
    """A parser accepting one of ``allowed``."""

    def parse(name: str, value: Any) -> str:
        if value not in allowed:
            raise ConfigError(f"{name} must be one of {', '.join(allowed)}, got {value!r}")
        return value

    return parse


def positive_int(name: str, value: Any) -> int:
    """An integer >= 1."""
    return integer_at_least(name, value, 1, ConfigError)


def boolean(name: str, value: Any) -> bool:
    """true or false."""
    if not isinstance(value, bool):
        raise ConfigError(f"{name} must be true or false, got {value!r}")
    return value
