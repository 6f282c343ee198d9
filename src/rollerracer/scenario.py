"""The one problem value: a :class:`Scenario` is everything a run needs, frozen and validated.

A scenario holds the vehicle (the paper's reduced parameters or a physical racer, viscous
wheel friction included), the control (any registered control of :mod:`rollerracer.controls`,
feedback included), the initial :class:`~rollerracer.state.State`, the horizon [t0, t_end]
(a run may start at t0 > 0: a continued run), the floor (a Coulomb law, or None for the
paper's ideal knife edges), its unit system and its provenance. ``simulate``, ``analyze``,
``slip``, the studies, the explorer and every command take one; a preset is metadata plus a
scenario.

**TOML.** A scenario reads from and writes to the layout of the preset files (see
:mod:`rollerracer.io`) plus a ``[floor]`` table and an optional ``t0``::

    t_end = 60.0
    [physical]            # or [params]; units = "SI" (default for [physical]) | "dimensionless"
    m1 = 25.0
    ...
    [control]
    kind = "harmonic"
    ...
    [initial]
    v1_0 = 0.0
    [floor]               # optional: mu and normal_loads = [N1, N2] or gravity = 9.81
    mu = 0.3
    gravity = 9.81

**Chains** (issue 19).  The vehicle may be a :class:`~rollerracer.chain.Chain`: its joints
and rotors carry their own controls, so the scenario's ``control`` is None (one place for
each control); the TOML then holds the chain's ``[[platform]]``, ``[[joint]]`` and
``[[rotor]]`` tables at its top level instead of ``[params]``/``[physical]`` and
``[control]``.  A chain scenario starts at t0 = 0 on the ideal knife edges (no floor), its
``[initial]`` gives v1_0, psi_0, x_0, y_0 (the joints that are not prescribed start at 0, a
servo's at its reference), and it is SI (dimensionless when a platform is ``formal``).

``Scenario.loads(s.dumps()) == s`` for every scenario with a loadable control (exactly: floats
are written in their shortest exact form).

**Units.** A ``[params]`` scenario is dimensionless unless its table says ``units = "SI"``; a
``[physical]`` one is SI unless it says ``units = "dimensionless"`` (the paper's formal
realisations). Every output of a run carries the units of :mod:`rollerracer.units` in that
system.

**Provenance.** A scenario derived from a preset remembers it and lists every value that
differs from it ("custom, from fig3 with alpha=0.5, k1=0.1", found by comparing values, so a
change back is no change); one whose configuration gives a complete vehicle is "custom",
whatever preset it was layered on.
"""

from __future__ import annotations

import dataclasses
import math
import os
import types
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._validate import check_keys, finite_float
from .chain import Chain
from .controls import (
    ControlBase,
    control_from_mapping,
    flat_control_keys,
    is_angle_control,
    is_torque_control,
    override_control,
)
from .errors import ConfigError, InvalidParameterError
from .friction import Coulomb
from .io import (
    CHAIN_ARRAYS,
    FLOOR_KEYS,
    INITIAL_KEYS,
    PARAM_KEYS,
    PHYSICAL_KEYS,
    UNITS_KEY,
    atomic_write,
    dumps_config,
    load_config,
    loads_config,
    validate_config,
)
from .params import PhysicalParams, ReducedParams
from .state import State
from .units import check_unit_system

__all__ = ["Scenario", "ScenarioView", "Provenance", "FLOOR_OVERRIDE_KEYS"]

#: the flat ``--set`` keys of the floor: mu, the two normal loads and the gravity
FLOOR_OVERRIDE_KEYS: tuple[str, ...] = ("mu", "N1", "N2", "gravity")


def _short(value: Any) -> str:
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_short(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}={_short(v)}" for k, v in value.items()) + "}"
    if isinstance(value, float):
        return f"{value:.10g}"
    return str(value)


@dataclass(frozen=True)
class Provenance:
    """Where a scenario comes from.

    Attributes:
        base: the name of the preset it was derived from (None: custom).
        changes: ``"key=value"`` for every value that differs from that preset, in the order
            vehicle, control, initial state, horizon, floor.
        source: where a custom scenario was read from (a config file), if anywhere.
    """

    base: str | None = None
    changes: tuple[str, ...] = ()
    source: str | None = None
    reference: Scenario | None = field(default=None, compare=False, repr=False)

    def label(self) -> str:
        """One line: "preset fig3", "custom, from fig3 with alpha=0.5", "custom (my.toml)"."""
        if self.base is not None:
            if not self.changes:
                return f"preset {self.base}"
            return f"custom, from {self.base} with {', '.join(self.changes)}"
        return f"custom ({self.source})" if self.source else "custom"

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready fields and the label."""
        return {"label": self.label(), "base": self.base, "changes": list(self.changes),
                "source": self.source}  # fmt: skip


def _default_units(vehicle: Any) -> str:
    if isinstance(vehicle, Chain):
        return "dimensionless" if any(p.formal for p in vehicle.platforms) else "SI"
    return "SI" if isinstance(vehicle, PhysicalParams) and not vehicle.formal else "dimensionless"


@dataclass(frozen=True, eq=False)
class Scenario:
    """One problem: vehicle, control, initial state, horizon, floor, units, provenance.

    Attributes:
        vehicle: :class:`~rollerracer.params.ReducedParams` (the paper's),
            :class:`~rollerracer.params.PhysicalParams` (masses, lengths, central moments) or
            a :class:`~rollerracer.chain.Chain` of N platforms (issue 19).
        control: any control of :mod:`rollerracer.controls` (or a duck-typed angle control);
            None for a chain, whose joints and rotors hold their controls.
        t_end: end of the horizon (> t0).
        state: the initial state at t0 (default: at rest at the origin).
        t0: start of the horizon (default 0).
        floor: a :class:`~rollerracer.friction.Coulomb` law of the ground, or None (the
            paper's knife edges hold whatever lateral force they need).
        units: "SI" or "dimensionless" (default: SI for physical parameters, else
            dimensionless).
        name: a short name (the preset's, or "custom").
        provenance: where it comes from (:class:`Provenance`).
    """

    vehicle: ReducedParams | PhysicalParams | Chain
    control: Any
    t_end: float
    state: State = State()
    t0: float = 0.0
    floor: Coulomb | None = None
    units: str | None = None
    name: str = "custom"
    provenance: Provenance = Provenance()

    def __post_init__(self) -> None:
        if not isinstance(self.vehicle, ReducedParams | PhysicalParams | Chain):
            raise InvalidParameterError(
                f"vehicle must be ReducedParams, PhysicalParams or a Chain, got "
                f"{self.vehicle!r}"
            )
        if isinstance(self.vehicle, Chain):
            self._check_chain()
        elif not (isinstance(self.control, ControlBase) or is_angle_control(self.control)
                or is_torque_control(self.control)):
            raise InvalidParameterError(
                f"control must be an angle or torque control, got {self.control!r}"
            )
        if not isinstance(self.state, State):
            raise InvalidParameterError(f"state must be a State, got {self.state!r}")
        t0 = finite_float("t0", self.t0)
        t_end = finite_float("t_end", self.t_end)
        if t0 < 0:
            raise InvalidParameterError(f"t0 must be >= 0, got {t0!r}")
        if not t_end > t0:
            raise InvalidParameterError(
                f"t_end must be > t0 = {t0!r}, got {t_end!r}" if t0 else
                f"t_end must be > 0, got {t_end!r}"
            )
        object.__setattr__(self, "t0", t0)
        object.__setattr__(self, "t_end", t_end)
        if self.floor is not None and not isinstance(self.floor, Coulomb):
            raise InvalidParameterError(f"floor must be a Coulomb law or None, got {self.floor!r}")
        units = _default_units(self.vehicle) if self.units is None else self.units
        object.__setattr__(self, "units", check_unit_system(units))
        if not isinstance(self.name, str):
            raise InvalidParameterError(f"name must be a string, got {self.name!r}")
        if not isinstance(self.provenance, Provenance):
            raise InvalidParameterError(f"provenance must be a Provenance, got "
                                        f"{self.provenance!r}")  # fmt: skip

    def _check_chain(self) -> None:
        """The rules of a chain scenario (see the module): no scenario control, t0 = 0, no
        floor, no initial hinge angle, its own unit system."""
        if self.control is not None:
            raise InvalidParameterError(
                "a chain's controls are those of its joints and rotors: give control=None, "
                f"got {self.control!r}")
        if self.t0 != 0:
            raise InvalidParameterError(f"a chain scenario starts at t0 = 0, got {self.t0!r}")
        if self.floor is not None:
            raise InvalidParameterError(
                f"a chain runs on ideal knife edges (no floor yet), got {self.floor!r}")
        if self.state.phi is not None or self.state.dphi is not None:
            raise InvalidParameterError(
                "phi_0, dphi_0 are the racer's hinge; a chain's joints that are not "
                f"prescribed start at 0 (a servo's at its reference), got {self.state!r}")
        expected = _default_units(self.vehicle)
        if self.units is not None and self.units != expected:
            raise InvalidParameterError(
                f"a chain scenario is in {expected!r} units (its platforms say so), got "
                f"{self.units!r}")

    # -- what it is ------------------------------------------------------------------------
    @property
    def chain(self) -> Chain | None:
        """The vehicle when it is a :class:`~rollerracer.chain.Chain`, else None."""
        return self.vehicle if isinstance(self.vehicle, Chain) else None

    @property
    def params(self) -> ReducedParams:
        """The reduced parameters of (2.6) (from the physical ones when those are given).

        Raises
        ------
        InvalidParameterError
            The vehicle is a chain (it has no reduced parameters of the racer).
        """
        if isinstance(self.vehicle, Chain):
            raise InvalidParameterError(
                f"a chain of {self.vehicle.n_platforms} platforms has no reduced parameters "
                "of the racer (the paper's J1 ... eps)")
        return self.vehicle.reduced() if isinstance(self.vehicle, PhysicalParams) \
            else self.vehicle

    @property
    def physical(self) -> PhysicalParams | None:
        """The physical parameters, or None for a reduced scenario."""
        return self.vehicle if isinstance(self.vehicle, PhysicalParams) else None

    @property
    def initial(self) -> dict[str, float]:
        """The initial state as an ``[initial]`` table (``v1_0``, ...)."""
        return self.state.as_initial()

    @property
    def label(self) -> str:
        """The provenance in one line (file metadata, titles)."""
        return self.provenance.label()

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scenario):
            return NotImplemented
        return self._flat() == other._flat() and self.units == other.units and \
            type(self.vehicle) is type(other.vehicle)

    def __hash__(self) -> int:
        return hash(tuple(sorted((k, repr(v)) for k, v in self._flat().items())))

    def replace(self, **changes: Any) -> Scenario:
        """A copy with some fields changed (validated again); the provenance is recomputed
        against the preset it came from unless ``provenance`` is given."""
        new = dataclasses.replace(self, **changes)
        if "provenance" in changes:
            return new
        return new._relabelled(self.provenance, self)

    # -- flat keys (--set) -----------------------------------------------------------------
    def override_keys(self) -> tuple[str, ...]:
        """The keys :meth:`with_overrides` accepts: the vehicle's fields, the control's scalar
        fields, the initial state, t0, t_end and the floor (mu, N1, N2, gravity)."""
        if self.chain is not None:
            return ("v1_0", "psi_0", "x_0", "y_0", "t_end")
        vehicle = PHYSICAL_KEYS if self.physical is not None else PARAM_KEYS
        control = flat_control_keys(self.control) if isinstance(self.control, ControlBase) \
            else ()
        return (*vehicle, *control, *INITIAL_KEYS, "t0", "t_end", *FLOOR_OVERRIDE_KEYS)

    def with_overrides(self, mapping: Mapping[str, Any]) -> Scenario:
        """Apply flat ``--set``-style changes such as ``{"alpha": 1.5, "mu": 0.3}``.

        Raises:
            ConfigError: an unknown key (the message lists the allowed ones).
            InvalidParameterError: a new value is invalid.
        """
        if not mapping:
            return self
        check_keys(mapping, self.override_keys(), "key(s)")
        changes: dict[str, Any] = {}
        vehicle_keys = () if self.chain is not None else \
            PHYSICAL_KEYS if self.physical is not None else PARAM_KEYS
        vehicle = {k: v for k, v in mapping.items() if k in vehicle_keys}
        if vehicle:
            data = {**self.vehicle.as_dict(), **vehicle}
            changes["vehicle"] = type(self.vehicle).from_mapping(
                {k: v for k, v in data.items() if k != "formal"}
            ) if not getattr(self.vehicle, "formal", False) else \
                dataclasses.replace(self.vehicle, **vehicle)
        control_keys = flat_control_keys(self.control) if isinstance(self.control, ControlBase) \
            else ()
        control = {k: v for k, v in mapping.items() if k in control_keys}
        if control:
            changes["control"] = override_control(self.control, control)
        initial = {k: v for k, v in mapping.items() if k in INITIAL_KEYS}
        if initial:
            changes["state"] = State.from_initial({**self.initial, **initial})
        for key in ("t0", "t_end"):
            if key in mapping:
                changes[key] = mapping[key]
        floor = {k: v for k, v in mapping.items() if k in FLOOR_OVERRIDE_KEYS}
        if floor:
            changes["floor"] = _floor_with(self.floor, floor)
        return self.replace(**changes)

    # -- TOML --------------------------------------------------------------------------------
    def as_config(self) -> dict[str, Any]:
        """The scenario as a configuration dict (what :meth:`dumps` writes)."""
        if self.chain is not None:
            config: dict[str, Any] = {"name": self.name, "t_end": self.t_end,
                                      "initial": self.initial}
            return {**config, **self.chain.as_dict()}
        if not isinstance(self.control, ControlBase) or self.control.kind == "feedback":
            raise ConfigError(
                f"the control {self.control!r} has no configuration table (a feedback "
                "policy is code: write the realised schedule of its run instead)"
            )
        vehicle = {k: v for k, v in self.vehicle.as_dict().items()
                   if v is not None and k != "formal"}  # fmt: skip
        if self.units != _default_units(self.vehicle):
            vehicle[UNITS_KEY] = self.units
        config = {"name": self.name}
        if self.t0:
            config["t0"] = self.t0
        config["t_end"] = self.t_end
        config["physical" if self.physical is not None else "params"] = vehicle
        config["control"] = self.control.as_dict()
        config["initial"] = self.initial
        if self.floor is not None:
            config["floor"] = {k: v for k, v in self.floor.as_dict().items() if v is not None}
        return config

    def dumps(self) -> str:
        """The scenario as TOML text."""
        return dumps_config(self.as_config())

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the scenario as a TOML file (atomically)."""
        text = self.dumps()
        return atomic_write(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))

    @classmethod
    def from_config(cls, config: Mapping[str, Any], where: str = "config") -> Scenario:
        """A scenario from a complete configuration (a vehicle table, [control], t_end)."""
        config = validate_config(config, where)
        if any(k in config for k in CHAIN_ARRAYS):
            return cls._chain_from_config(config, where)
        for key in ("t_end", "control"):
            if key not in config:
                raise ConfigError(f"{where}: missing key {key!r}")
        if "params" not in config and "physical" not in config:
            raise ConfigError(f"{where}: missing key 'params' (or 'physical')")
        vehicle, units = _vehicle_from(config, None, where)
        return cls(
            vehicle=vehicle,
            control=control_from_mapping(config["control"], f"{where} [control]"),
            t_end=config["t_end"],
            state=State.from_initial(config.get("initial", {})),
            t0=config.get("t0", 0.0),
            floor=_floor_from(config.get("floor"), where),
            units=units,
            name=config.get("name", "custom"),
            provenance=Provenance(source=where if where != "config" else None),
        )

    @classmethod
    def _chain_from_config(cls, config: Mapping[str, Any], where: str) -> Scenario:
        """A chain scenario from a configuration with ``[[platform]]`` ... tables."""
        if "t_end" not in config:
            raise ConfigError(f"{where}: missing key 't_end'")
        if "floor" in config:
            raise ConfigError(f"{where}: a chain runs on ideal knife edges: no [floor] table")
        if "t0" in config and config["t0"] != 0:
            raise ConfigError(f"{where}: a chain scenario starts at t0 = 0, got "
                              f"{config['t0']!r}")
        chain = Chain.from_mapping({k: config[k] for k in CHAIN_ARRAYS if k in config}, where)
        initial = config.get("initial", {})
        hinge = [k for k in ("phi_0", "dphi_0") if k in initial]
        if hinge:
            raise ConfigError(f"{where}: [initial] {', '.join(hinge)} are the racer's hinge; a "
                              "chain's free joints start at 0")
        return cls(vehicle=chain, control=None, t_end=config["t_end"],
                   state=State.from_initial(initial), name=config.get("name", "custom"),
                   provenance=Provenance(source=where if where != "config" else None))

    @classmethod
    def of_vehicle(cls, chain: Chain, t_end: float | None = None, *,
                   source: str | None = None) -> Scenario:
        """The scenario of a vehicle file alone: the chain from rest at the origin.

        Parameters
        ----------
        chain
            The vehicle.
        t_end
            The horizon; default :data:`DEFAULT_CHAIN_PERIODS` periods of the chain's
            slowest control (:attr:`~rollerracer.chain.Chain.period`), or
            :data:`DEFAULT_CHAIN_T_END` when none repeats.
        source
            Where the vehicle was read from (the provenance: "custom (FILE)").

        Returns
        -------
        Scenario
            With ``control=None`` and the default state.
        """
        if t_end is None:
            period = chain.period
            t_end = DEFAULT_CHAIN_PERIODS * period if math.isfinite(period) else \
                DEFAULT_CHAIN_T_END
        return cls(vehicle=chain, control=None, t_end=t_end,
                   name=Path(source).stem if source else "custom",
                   provenance=Provenance(source=source))

    @classmethod
    def load_vehicle(cls, path: str | os.PathLike[str], t_end: float | None = None) -> Scenario:
        """The scenario of a vehicle file: a chain's tables alone (run from rest, see
        :meth:`of_vehicle`) or a whole chain scenario (a chain preset's file: ``t_end``,
        ``[initial]`` and the tables).

        Parameters
        ----------
        path
            The TOML file.
        t_end
            The horizon of a file of the tables alone (default: :meth:`of_vehicle`'s).

        Returns
        -------
        Scenario
            Its vehicle a :class:`~rollerracer.chain.Chain`.

        Raises
        ------
        ConfigError
            The file cannot be read, is not TOML, has unknown keys or no ``[[platform]]``.
        InvalidParameterError
            A value of the chain out of range (quoted, with its table).
        """
        path = Path(path)
        config = load_config(path)
        if set(config) <= set(CHAIN_ARRAYS):
            return cls.of_vehicle(Chain.from_toml(path), t_end, source=path.name)
        if "platform" not in config:
            raise ConfigError(f"{path.name}: not a vehicle file: no [[platform]] table (a "
                              "racer's scenario goes to --config)")
        scenario = cls.from_config(config, path.name)
        return scenario if t_end is None else scenario.replace(t_end=t_end)

    @classmethod
    def loads(cls, text: str, where: str = "<string>") -> Scenario:
        """A scenario from TOML text."""
        return cls.from_config(loads_config(text, where), where)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Scenario:
        """A scenario from a TOML file."""
        return cls.from_config(load_config(path), Path(path).name)

    def with_config(self, config: Mapping[str, Any], where: str = "config") -> Scenario:
        """Layer a configuration on top: the keys it gives replace these.

        A ``[control]`` table without ``kind``, or of the same kind, changes only the keys it
        gives; one of another kind replaces the control. A vehicle table that gives every
        required parameter makes the result custom (it is no longer derived from a preset);
        one that gives some changes only those.
        """
        config = validate_config(config, where)
        changes: dict[str, Any] = {}
        complete = False
        if any(k in config for k in CHAIN_ARRAYS):  # a whole new vehicle
            chain = Chain.from_mapping({k: config[k] for k in CHAIN_ARRAYS if k in config},
                                       where)
            changes.update(vehicle=chain, control=None, units=None, floor=None, t0=0.0,
                           state=State(self.state.v1, self.state.psi, self.state.x,
                                       self.state.y))
            complete = True
        elif "params" in config or "physical" in config:
            vehicle, units = _vehicle_from(config, self, where)
            table = config.get("physical", config.get("params"))
            required = _required(type(vehicle))
            complete = all(k in table for k in required)
            changes["vehicle"], changes["units"] = vehicle, units
        if "control" in config:
            new = dict(config["control"])
            old = self.control.as_dict() if isinstance(self.control, ControlBase) else {}
            kind = new.setdefault("kind", old.get("kind", "harmonic"))
            merged = {**old, **new} if kind == old.get("kind") else new
            changes["control"] = control_from_mapping(merged, f"{where} [control]")
        if "initial" in config:
            changes["state"] = State.from_initial({**self.initial, **config["initial"]})
        for key in ("t0", "t_end"):
            if key in config:
                changes[key] = config[key]
        if "floor" in config:
            changes["floor"] = _floor_from(config["floor"], where)
        if "name" in config:
            changes["name"] = config["name"]
        if complete:
            source = where if where != "config" else None
            return dataclasses.replace(self, **changes, provenance=Provenance(source=source))
        return self.replace(**changes)

    # -- runs --------------------------------------------------------------------------------
    def continued_from(self, trajectory: Any, t_end: float | None = None) -> Scenario:
        """This scenario started from the last row of ``trajectory``: t0 is its last time and
        the state its last state; the horizon keeps its length unless ``t_end`` is given."""
        t_last = float(trajectory.t[-1])
        end = t_last + (self.t_end - self.t0) if t_end is None else t_end
        state = State(
            v1=float(trajectory.v1[-1]), psi=float(trajectory.psi[-1]),
            x=float(trajectory.x[-1]), y=float(trajectory.y[-1]),
            phi=None if is_angle_control(self.control) else float(trajectory.phi[-1]),
            dphi=None if is_angle_control(self.control) else float(trajectory.dphi[-1]),
        )  # fmt: skip
        return dataclasses.replace(self, state=state, t0=t_last, t_end=end)

    # -- internals ---------------------------------------------------------------------------
    def _flat(self) -> dict[str, Any]:
        """Every value by a flat key, for comparison and the list of changes."""
        flat: dict[str, Any] = _flatten(self.vehicle.as_dict())
        flat["units"] = self.units
        control = self.control.as_dict() if hasattr(self.control, "as_dict") else \
            {"kind": repr(self.control)}
        flat.update({f"control.{k}": v for k, v in control.items()})
        flat.update(self.initial)
        flat["t0"], flat["t_end"] = self.t0, self.t_end
        floor = self.floor.as_dict() if self.floor is not None else {}
        flat.update({f"floor.{k}": v for k, v in floor.items()})
        return flat

    def _relabelled(self, old: Provenance, before: Scenario) -> Scenario:
        """This scenario with its provenance recomputed against ``old``'s preset (``before``
        is the scenario it was made from: the preset's own when ``old`` has no reference)."""
        if old.base is None:
            return dataclasses.replace(self, provenance=old)
        reference = old.reference if old.reference is not None else before
        mine, theirs = self._flat(), reference._flat()
        kind_changed = mine.get("control.kind") != theirs.get("control.kind")
        changes = []
        for key, value in mine.items():
            if key.startswith("control.") and kind_changed:
                changes.append(f"{key[len('control.'):]}={_short(value)}")
            elif theirs.get(key, _MISSING) != value and value is not None:
                name = key.split(".", 1)[1] if key.startswith(("control.", "floor.")) else key
                changes.append(f"{name}={_short(value)}")
        changes += [f"{k.split('.', 1)[-1]}=None" for k in theirs if k not in mine
                    and theirs[k] is not None and not k.startswith("control.")]  # fmt: skip
        provenance = Provenance(base=old.base, changes=tuple(changes), reference=reference)
        return dataclasses.replace(self, provenance=provenance)


_MISSING = object()

#: periods of a chain's slowest control in the default horizon of a vehicle file
DEFAULT_CHAIN_PERIODS = 10
#: the default horizon of a vehicle file without a periodic control (s)
DEFAULT_CHAIN_T_END = 10.0


def _flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """A nested table (a chain's arrays of tables) by flat keys ``platform2.mass``,
    ``joint1.control.alpha``; a flat table (the racer's parameters) unchanged."""
    flat: dict[str, Any] = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(_flatten(value, f"{name}."))
        elif isinstance(value, list) and value and all(isinstance(v, Mapping) for v in value):
            for i, item in enumerate(value, start=1):
                flat.update(_flatten(item, f"{name}{i}."))
        else:
            flat[name] = value
    return flat


def _required(cls: type) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(cls)
                 if f.default is dataclasses.MISSING and f.init and f.kw_only is False)


def _vehicle_from(config: Mapping[str, Any], base: Scenario | None,
                  where: str) -> tuple[ReducedParams | PhysicalParams, str]:
    """The vehicle and unit system of a configuration's [params] or [physical] table, layered
    on ``base``'s vehicle when it is of the same kind."""
    physical = "physical" in config
    table = dict(config["physical" if physical else "params"])
    units = table.pop(UNITS_KEY, None)
    cls = PhysicalParams if physical else ReducedParams
    if base is None:
        old = {}
    elif isinstance(base.vehicle, cls):
        old = base.vehicle.as_dict()
    else:  # reduced values over a physical racer: they start from its reduced parameters
        old = base.params.as_dict() if cls is ReducedParams else {}
    old = {k: v for k, v in old.items() if k != "formal"}
    vehicle = cls.from_mapping({**old, **table})
    if units is None:
        same_kind = base is not None and isinstance(base.vehicle, cls)
        units = base.units if same_kind else _default_units(vehicle)
    try:
        return vehicle, check_unit_system(units)
    except InvalidParameterError as error:
        raise ConfigError(f"{where}: {error}") from None


def _floor_from(table: Mapping[str, Any] | None, where: str) -> Coulomb | None:
    if table is None:
        return None
    if not isinstance(table, Mapping):
        raise ConfigError(f"{where}: [floor] must be a table, got {table!r}")
    check_keys(table, FLOOR_KEYS, "key(s) in [floor]", where)
    if "mu" not in table:
        raise ConfigError(f"{where}: [floor] needs mu (the Coulomb friction coefficient)")
    loads = table.get("normal_loads")
    if loads is not None and (isinstance(loads, str) or not hasattr(loads, "__len__")):
        raise ConfigError(f"{where}: normal_loads must be [N1, N2], got {loads!r}")
    gravity = table.get("gravity")
    if loads is None and gravity is None:
        gravity = 9.81
    return Coulomb(table["mu"], normal_loads=None if loads is None else tuple(loads),
                   gravity=gravity)  # fmt: skip


def _floor_with(floor: Coulomb | None, changes: Mapping[str, Any]) -> Coulomb:
    """``floor`` with the flat keys mu, N1, N2, gravity changed (a new floor from them)."""
    mu = changes.get("mu", floor.mu if floor is not None else None)
    if mu is None:
        raise InvalidParameterError(
            f"a floor needs mu: set mu as well as {', '.join(sorted(changes))}"
        )
    loads = list(floor.normal_loads) if floor is not None and floor.normal_loads else None
    if "N1" in changes or "N2" in changes:
        loads = loads or [math.nan, math.nan]
        loads = [changes.get("N1", loads[0]), changes.get("N2", loads[1])]
        return Coulomb(mu, normal_loads=tuple(loads))
    gravity = changes.get("gravity", floor.gravity if floor is not None else None)
    if loads is not None and "gravity" not in changes:
        return Coulomb(mu, normal_loads=tuple(loads))
    return Coulomb(mu, gravity=9.81 if gravity is None else gravity)


class ScenarioView:
    """The problem's fields read through an object that holds a ``scenario`` (a
    :class:`~rollerracer.presets.Preset`, a study's point): written once, so each holder is
    metadata around one :class:`Scenario` and never a second shape of the problem."""

    scenario: Scenario

    @property
    def params(self) -> ReducedParams:
        """The reduced parameters."""
        return self.scenario.params

    @property
    def physical(self) -> PhysicalParams | None:
        """The physical parameters when given, else None."""
        return self.scenario.physical

    @property
    def control(self) -> Any:
        """The hinge control."""
        return self.scenario.control

    @property
    def initial(self) -> Mapping[str, float]:
        """Read-only ``[initial]`` table (v1_0, psi_0, x_0, y_0, and phi_0, dphi_0 if given)."""
        return types.MappingProxyType(self.scenario.initial)

    @property
    def state(self) -> State:
        """The initial state."""
        return self.scenario.state

    @property
    def t_end(self) -> float:
        """End of the time span."""
        return self.scenario.t_end

    @property
    def floor(self) -> Coulomb | None:
        """The Coulomb law of the floor, or None."""
        return self.scenario.floor

    @property
    def units(self) -> str:
        """"SI" or "dimensionless"."""
        return self.scenario.units
