"""The control plug point: the two kinds of hinge control and the registry of their tables.

A control drives the hinge in one of two ways, each a marker base class (a capability is a
class, not a flag):

* :class:`AngleControl` prescribes the hinge angle φ(t) with φ' and φ'' (the paper's kinematic
  control); an engine integrates the racer for the given motion of the hinge;
* :class:`TorqueControl` gives the torque τ(t, φ, φ') of a motor in the hinge; φ is then a
  coordinate of the state (the ``torque`` engine, the skidding engine).

:class:`PeriodicControl` marks the angle controls that repeat with their ``period`` (the period
map, the asymptotic analysis and the grid engine need one); a :class:`~.schedule.Schedule` is
an angle control that is not periodic.

Adding a control (the contract, in order):

1. subclass :class:`AngleControl` (or :class:`PeriodicControl`, :class:`TorqueControl`) as a
   frozen dataclass whose fields are its flat parameters, validated in ``__post_init__`` with
   :mod:`rollerracer._validate`;
2. give it a unique ``kind`` and decorate it with :func:`register_control`: its TOML table is
   then ``kind = "..."`` plus its fields (:meth:`ControlBase.from_mapping` checks the keys,
   :meth:`ControlBase.as_dict` writes them), ``--set`` may change its scalar fields
   (:func:`flat_control_keys`), and every command, study and the explorer accept it;
3. an angle control implements ``phi, dphi, ddphi`` (vectorised over arrays of t), and gives
   what it knows exactly: :meth:`AngleControl.phi_bounds` (a rigorous range of φ, used to
   decide S1 = 0), :meth:`AngleControl.ddphi_bound` (a bound of |φ''|, for the rigorous
   enclosure of other controls) and :meth:`PeriodicControl.fourier` (its Fourier series, for
   the grid engine and the optimiser);
4. a torque control implements ``torque(t, phi, dphi)``.

``tests/controls/test_new_control.py`` adds a control in the test file alone and runs it
through ``simulate``, ``analyze``, a sweep, the explorer's problem and the TOML round trip.
"""

from __future__ import annotations

import abc
import dataclasses
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from .._validate import check_keys
from ..errors import ConfigError

__all__ = [
    "ControlBase",
    "AngleControl",
    "PeriodicControl",
    "TorqueControl",
    "register_control",
    "control_kinds",
    "control_class",
    "control_from_mapping",
    "check_control_table",
    "flat_control_keys",
    "override_control",
    "is_angle_control",
    "is_torque_control",
    "as_fourier",
]

_REGISTRY: dict[str, type[ControlBase]] = {}


class ControlBase(abc.ABC):
    """What every registered control has: a ``kind``, a period (a time scale), its table."""

    kind: ClassVar[str]
    #: fields written as sub-tables (a servo's reference); the others are flat values
    nested: ClassVar[tuple[str, ...]] = ()

    @property
    @abc.abstractmethod
    def period(self) -> float:
        """The period T (for a control that does not repeat: its natural time scale)."""

    @classmethod
    def table_keys(cls) -> tuple[str, ...]:
        """The keys of its TOML table: ``kind`` and the constructor's fields."""
        return ("kind", *(f.name for f in dataclasses.fields(cls) if f.init))  # type: ignore[arg-type]

    @classmethod
    def required_keys(cls) -> tuple[str, ...]:
        """The keys its table must give (the fields without a default)."""
        return tuple(
            f.name for f in dataclasses.fields(cls)  # type: ignore[arg-type]
            if f.init and f.default is dataclasses.MISSING
            and f.default_factory is dataclasses.MISSING
        )

    @classmethod
    def check_table(cls, data: Mapping[str, Any], where: str = "") -> None:
        """ConfigError for an unknown or missing key of a table of this kind."""
        check_keys(data, cls.table_keys(), f"key(s) for a {cls.kind} control", where)
        missing = [k for k in cls.required_keys() if k not in data]
        if missing:
            prefix = f"{where}: " if where else ""
            raise ConfigError(
                f"{prefix}missing key(s) {', '.join(map(repr, missing))} for a {cls.kind} "
                f"control; required keys: {', '.join(cls.required_keys())}"
            )

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], where: str = "") -> ControlBase:
        """Build from its TOML table (``kind`` optional); keys are checked first."""
        data = dict(data)
        cls.check_table(data, where)
        data.pop("kind", None)
        return cls(**data)

    def as_dict(self) -> dict[str, Any]:
        """Its TOML table: ``kind`` and every field (tuples as lists, sub-controls as tables)."""
        out: dict[str, Any] = {"kind": self.kind}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            if not f.init:
                continue
            value = getattr(self, f.name)
            if isinstance(value, ControlBase):
                value = value.as_dict()
            elif isinstance(value, tuple):
                value = [v.as_dict() if isinstance(v, ControlBase) else v for v in value]
            out[f.name] = value
        return out


class AngleControl(ControlBase):
    """A prescribed hinge angle φ(t): values and derivatives, vectorised over t."""

    @abc.abstractmethod
    def phi(self, t: ArrayLike) -> np.ndarray:
        """φ(t)."""

    @abc.abstractmethod
    def dphi(self, t: ArrayLike) -> np.ndarray:
        """φ'(t)."""

    @abc.abstractmethod
    def ddphi(self, t: ArrayLike) -> np.ndarray:
        """φ''(t)."""

    def phi_bounds(self) -> tuple[float, float] | None:
        """(lo, hi) with lo <= φ(t) <= hi for all t, known exactly; None if not known."""
        return None

    def dphi_bound(self) -> float | None:
        """K with ``|φ'(t)| <= K`` for all t; None if not known."""
        return None

    def ddphi_bound(self) -> float | None:
        """K with ``|φ''(t)| <= K`` for all t; None if not known."""
        return None

    def exact_range(self) -> tuple[float, float, float] | None:
        """(centre, lo, hi): φ attains exactly [centre + lo, centre + hi] (None: not known)."""
        return None

    @property
    def centre(self) -> float:
        """A mean angle (the origin of the rigorous range of φ, reduced modulo 2π there)."""
        return 0.0


class PeriodicControl(AngleControl):
    """An angle control that repeats with its ``period`` (the paper's setting)."""

    def fourier(self) -> PeriodicControl | None:
        """Its exact finite Fourier series, a :class:`~.periodic.Fourier` (None if it has
        none)."""
        return None


class TorqueControl(ControlBase):
    """A hinge torque τ(t, φ, φ') on platform 2 (-τ on platform 1); φ becomes a coordinate."""

    @abc.abstractmethod
    def torque(self, t: ArrayLike, phi: ArrayLike, dphi: ArrayLike) -> np.ndarray:
        """τ at (t, φ, φ'), vectorised over arrays of equal shape."""


def register_control(cls: type[ControlBase]) -> type[ControlBase]:
    """Class decorator: make the control's ``kind`` available in every TOML table and command."""
    known = _REGISTRY.get(cls.kind)
    if known is not None and known.__qualname__ != cls.__qualname__:
        raise ValueError(f"a control of kind {cls.kind!r} is already registered: {known!r}")
    _REGISTRY[cls.kind] = cls
    return cls


def control_kinds() -> tuple[str, ...]:
    """The registered kinds, in registration order."""
    return tuple(_REGISTRY)


def control_class(kind: Any, where: str = "") -> type[ControlBase]:
    """The class registered for ``kind`` (ConfigError listing the kinds otherwise)."""
    try:
        return _REGISTRY[kind]
    except (KeyError, TypeError):
        prefix = f"{where}: " if where else ""
        raise ConfigError(
            f"{prefix}unknown control kind {kind!r}; allowed kinds: {', '.join(_REGISTRY)}"
        ) from None


def _kind_of(data: Mapping[str, Any]) -> Any:
    return data.get("kind", "harmonic")


def check_control_table(data: Any, where: str = "", *, angle_only: bool = False) -> None:
    """Check a ``[control]`` table's structure (kind and keys) without building it."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"{where + ': ' if where else ''}a control must be a table, got {data!r}")
    cls = control_class(_kind_of(data), where)
    if angle_only and not issubclass(cls, AngleControl):
        angle = [k for k, c in _REGISTRY.items() if issubclass(c, AngleControl)]
        raise ConfigError(
            f"{where + ': ' if where else ''}expected an angle control "
            f"({', '.join(angle)}), got kind {cls.kind!r}"
        )
    check_keys(data, cls.table_keys(), f"key(s) in a control of kind {cls.kind!r}", where)


def control_from_mapping(data: Mapping[str, Any], where: str = "") -> ControlBase:
    """Build any registered control from its table (``kind`` defaults to ``"harmonic"``).

    Raises:
        ConfigError: unknown kind, unknown keys (listing the allowed ones) or a missing key.
        InvalidParameterError: a value is invalid (e.g. Omega <= 0).
    """
    if not isinstance(data, Mapping):
        raise ConfigError(f"{where + ': ' if where else ''}a control must be a table, got {data!r}")
    return control_class(_kind_of(data), where).from_mapping(data, where)


def is_angle_control(control: Any) -> bool:
    """True for a control that prescribes φ(t) (a registered angle control or any object with
    ``phi``, ``dphi``, ``ddphi`` and ``period``: the duck-typed controls of older scripts)."""
    if isinstance(control, AngleControl):
        return True
    if isinstance(control, TorqueControl):
        return False
    return all(hasattr(control, name) for name in ("phi", "dphi", "ddphi", "period"))


def is_torque_control(control: Any) -> bool:
    """True for a control that gives a hinge torque (not a prescribed angle)."""
    if isinstance(control, TorqueControl):
        return True
    return hasattr(control, "torque") and not is_angle_control(control)


def as_fourier(control: Any) -> PeriodicControl | None:
    """The exact Fourier series of a periodic angle control (None if it has none)."""
    if isinstance(control, PeriodicControl):
        return control.fourier()
    return None


def flat_control_keys(control: ControlBase) -> tuple[str, ...]:
    """The scalar keys of a control that ``--set`` may change (a sub-control's included)."""
    keys: list[str] = []
    for key, value in control.as_dict().items():
        if key == "kind" or isinstance(value, list | dict):
            continue
        keys.append(key)
    for name in getattr(control, "nested", ()):
        inner = getattr(control, name)
        if isinstance(inner, ControlBase):
            keys += [k for k in flat_control_keys(inner) if k not in keys]
    return tuple(keys)


def override_control(control: ControlBase, changes: Mapping[str, Any]) -> ControlBase:
    """``control`` with some flat scalar keys changed (a key a sub-control has and the control
    itself has not goes to the sub-control), validated again."""
    if not changes:
        return control
    data = control.as_dict()
    own = {k: v for k, v in changes.items() if k in data}
    rest = {k: v for k, v in changes.items() if k not in own}
    for name in getattr(control, "nested", ()):
        inner = getattr(control, name)
        if isinstance(inner, ControlBase):
            mine = {k: v for k, v in rest.items() if k in flat_control_keys(inner)}
            data[name] = override_control(inner, mine).as_dict()
            rest = {k: v for k, v in rest.items() if k not in mine}
    if rest:
        check_keys(rest, flat_control_keys(control), f"key(s) of a {control.kind} control")
    data.update(own)
    return control_from_mapping(data)
