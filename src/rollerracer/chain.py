"""A wheeled chain of N platforms (issue 19) as one frozen, validated value.

The Roller Racer is the two-platform member of a family: N rigid platforms in a row, each on
one pair of knife-edge wheels, joined by N - 1 revolute joints, optionally carrying balanced
rotors.  This module holds the *description* of such a vehicle (the inputs layer, beside
:mod:`rollerracer.params`); the equations are derived in :mod:`rollerracer.symbolic.chain`,
evaluated in :mod:`rollerracer.model.chain` and integrated in :mod:`rollerracer.engines.chain`.

Geometry.  Each platform has its own axis, with unit vector tau_i = (cos theta_i,
sin theta_i) and left normal n_i; a *position* on it is a coordinate s along that axis from
the platform's own origin O_i.  Platform i carries its wheel-pair centre C_i at s = ``wheel``
and its centre of mass A_i at s = ``com``; joint i ties the point s = ``rear`` of platform i
to the point s = ``front`` of platform i + 1, and its angle is phi_i = theta_(i+1) - theta_i.
The origin O_1 of platform 1 is the point (x, y) of a run, theta_1 its heading psi.

The racer is the chain ``Platform(m1, I1, wheel=c1, com=c1 + a1, rear=0)``,
``Platform(m2, I2, front=0, wheel=-c2, com=-(c2 - a2))`` with one prescribed joint
(:meth:`Chain.from_physical`), so s = 0 of platform 1 is the hinge P and phi the racer's.

Degrees of freedom (:attr:`Chain.freedom`): each platform adds three coordinates, each joint
removes two and each wheel pair one velocity, so 2 - p velocities are free, p the number of
prescribed joints, whatever N is; a rotor adds its angle, and its rate is free unless the
rotor is prescribed.  p >= 3 is over-constrained and refused, naming the joints to free.

A chain is physical (SI units, as the ``toy`` preset).  Its TOML layout (``[[platform]]``,
``[[joint]]`` with a ``[joint.control]`` table, ``[[rotor]]`` with ``[rotor.control]``) is
read by :meth:`Chain.from_toml` / :meth:`Chain.from_mapping` and written back by
:meth:`Chain.as_dict`.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._validate import check_keys, finite_float, non_negative, one_of, positive
from .controls import (
    AngleControl,
    ControlBase,
    Servo,
    TorqueControl,
    control_from_mapping,
    is_angle_control,
)
from .errors import ConfigError, InvalidParameterError
from .params import PhysicalParams

__all__ = ["Platform", "Joint", "Rotor", "Chain", "Freedom", "JOINT_KINDS", "MAX_PLATFORMS"]

#: the kinds of joint: an angle prescribed in time, a motor torque, a PD servo, a free joint
JOINT_KINDS: tuple[str, ...] = ("prescribed", "torque", "servo", "passive")
#: the longest chain accepted (the derivation is exercised up to N = 8)
MAX_PLATFORMS = 12

PLATFORM_KEYS = ("mass", "inertia", "wheel", "com", "front", "rear", "half_track",
                 "wheel_radius", "kappa", "formal")
JOINT_KEYS = ("kind", "control", "stiffness", "damping")
ROTOR_KEYS = ("platform", "inertia", "control")
CHAIN_KEYS = ("platform", "joint", "rotor")


def _optional(name: str, value: Any) -> float | None:
    return None if value is None else finite_float(name, value)


@dataclass(frozen=True)
class Platform:
    """One rigid platform on one wheel pair (positions along its own axis, see the module).

    Attributes:
        mass: m_i (> 0), the rotors on it included.
        inertia: central moment of inertia I_i about the centre of mass (> 0 unless
            ``formal``), the rotors' included.
        wheel: position of the wheel-pair centre C_i.
        com: position of the centre of mass A_i.
        front: position of the joint to the platform ahead (None on the first platform).
        rear: position of the joint to the platform behind (None on the last platform).
        half_track: half the distance between the two wheels of the pair (>= 0; None: 0).
        wheel_radius: the wheels' radius (> 0) or None (unknown: then no friction).
        kappa: viscous friction coefficient of each wheel's axle (>= 0), as the racer's
            kappa_i: the Rayleigh function is kappa / wheel_radius**2 ((v_C . tau)^2 +
            half_track^2 theta'^2).
        formal: admit a non-positive ``inertia`` (the paper's formal realisations).
    """

    mass: float
    inertia: float
    wheel: float
    com: float
    front: float | None = None
    rear: float | None = None
    half_track: float | None = None
    wheel_radius: float | None = None
    kappa: float = 0.0
    formal: bool = field(default=False, kw_only=True)

    def __post_init__(self) -> None:
        if not isinstance(self.formal, bool):
            raise InvalidParameterError(f"formal must be True or False, got {self.formal!r}")
        set_ = object.__setattr__
        set_(self, "mass", positive("mass", self.mass))
        set_(self, "inertia", finite_float("inertia", self.inertia) if self.formal
             else positive("inertia", self.inertia))
        for name in ("wheel", "com", "kappa"):
            set_(self, name, finite_float(name, getattr(self, name)))
        for name in ("front", "rear"):
            set_(self, name, _optional(name, getattr(self, name)))
        if self.half_track is not None:
            set_(self, "half_track", non_negative("half_track", self.half_track))
        if self.wheel_radius is not None:
            set_(self, "wheel_radius", positive("wheel_radius", self.wheel_radius))
        non_negative("kappa", self.kappa)
        if self.kappa > 0 and self.wheel_radius is None:
            raise InvalidParameterError(
                f"kappa = {self.kappa!r} > 0 needs the wheel_radius, got None")

    @property
    def friction(self) -> float:
        """k = kappa / wheel_radius**2, the coefficient of the Rayleigh function (0: none)."""
        return self.kappa / self.wheel_radius**2 if self.kappa > 0 else 0.0

    @property
    def track(self) -> float:
        """The half-track as a number (0 when not given)."""
        return self.half_track or 0.0

    def as_dict(self) -> dict[str, Any]:
        """Its ``[[platform]]`` table (unset optional values left out, ``formal`` only when
        True)."""
        out = {name: getattr(self, name) for name in PLATFORM_KEYS}
        return {k: v for k, v in out.items() if v is not None and (k != "formal" or v)}


@dataclass(frozen=True)
class Joint:
    """Joint i between platforms i and i + 1; its angle phi_i = theta_(i+1) - theta_i.

    Attributes:
        kind: ``"prescribed"`` (``control`` an angle control: phi_i(t)), ``"torque"``
            (``control`` a torque control tau(t, phi, phi')), ``"servo"`` (``control`` a
            :class:`~rollerracer.controls.Servo`) or ``"passive"`` (no control).
        control: as the kind says (None for a passive joint).
        stiffness, damping: a torsion spring -stiffness phi - damping phi' in a joint whose
            angle is a coordinate (>= 0; a prescribed joint has none).

    The torque of a joint acts on platform i + 1 (and its opposite on platform i), as the
    racer's hinge torque on platform 2.
    """

    kind: str = "prescribed"
    control: ControlBase | None = None
    stiffness: float = 0.0
    damping: float = 0.0

    def __post_init__(self) -> None:
        one_of("joint kind", self.kind, JOINT_KINDS)
        object.__setattr__(self, "stiffness", non_negative("stiffness", self.stiffness))
        object.__setattr__(self, "damping", non_negative("damping", self.damping))
        control = self.control
        if self.kind == "prescribed":
            if not is_angle_control(control):
                raise InvalidParameterError(
                    f"a prescribed joint needs an angle control (harmonic, fourier, ...), got "
                    f"{control!r}")
            if self.stiffness or self.damping:
                raise InvalidParameterError(
                    "a prescribed joint has no stiffness or damping (its angle is given), got "
                    f"stiffness = {self.stiffness!r}, damping = {self.damping!r}")
        elif self.kind == "servo":
            if not isinstance(control, Servo):
                raise InvalidParameterError(f"a servo joint needs a servo control, got {control!r}")
        elif self.kind == "torque":
            if not isinstance(control, TorqueControl) or isinstance(control, Servo):
                raise InvalidParameterError(
                    f"a torque joint needs a torque control (torque, tabulated, ...), got "
                    f"{control!r}")
        elif control is not None:
            raise InvalidParameterError(f"a passive joint takes no control, got {control!r}")

    @property
    def prescribed(self) -> bool:
        """True when the joint's angle is given in time."""
        return self.kind == "prescribed"

    def as_dict(self) -> dict[str, Any]:
        """Its ``[[joint]]`` table."""
        out: dict[str, Any] = {"kind": self.kind}
        if self.control is not None:
            out["control"] = self.control.as_dict()
        if not self.prescribed:
            out.update(stiffness=self.stiffness, damping=self.damping)
        return out


@dataclass(frozen=True)
class Rotor:
    """A balanced rotor on a platform, its angle chi relative to the platform.

    Attributes:
        platform: the platform's number, 1 (the front) to N.
        inertia: the rotor's moment J_r about its axis (> 0); the platform's mass and inertia
            already include the rotor's, so the kinetic energy gains J_r theta_p' chi' +
            J_r chi'^2 / 2.
        control: an angle control (chi(t) prescribed) or a torque control (the motor's torque
            on the rotor, its opposite on the platform).
    """

    platform: int
    inertia: float
    control: ControlBase

    def __post_init__(self) -> None:
        if isinstance(self.platform, bool) or not isinstance(self.platform, int) \
                or self.platform < 1:
            raise InvalidParameterError(
                f"a rotor's platform must be a platform number >= 1, got {self.platform!r}")
        object.__setattr__(self, "inertia", positive("rotor inertia", self.inertia))
        if not (is_angle_control(self.control) or isinstance(self.control, TorqueControl)):
            raise InvalidParameterError(
                f"a rotor needs an angle or a torque control, got {self.control!r}")

    @property
    def prescribed(self) -> bool:
        """True when the rotor's angle is given in time."""
        return is_angle_control(self.control)

    def as_dict(self) -> dict[str, Any]:
        """Its ``[[rotor]]`` table."""
        return {"platform": self.platform, "inertia": self.inertia,
                "control": self.control.as_dict()}


@dataclass(frozen=True)
class Freedom:
    """The count of :attr:`Chain.freedom`.

    ``coordinates`` = 3 N + rotors - 2 (N - 1) (the configuration: x, y, theta_1, the joint
    angles, the rotor angles); ``constraints`` = N (one per wheel pair);
    ``prescribed`` = the prescribed joints and rotors; ``free_velocities`` = coordinates -
    constraints - prescribed (= 2 - p plus the rotors driven by a torque).
    """

    coordinates: int
    constraints: int
    prescribed: int
    free_velocities: int

    @property
    def kinematic(self) -> bool:
        """True when no velocity is free: the motion follows from the shape change alone."""
        return self.free_velocities == 0


@dataclass(frozen=True)
class Chain:
    """A wheeled chain: platforms front to back, the joints between them, rotors.

    Validated when built (every message quotes the value): N - 1 joints for N platforms
    (1 <= N <= :data:`MAX_PLATFORMS`), a ``rear`` position on every platform but the last and
    a ``front`` on every platform but the first (and not elsewhere), rotors on existing
    platforms with J_r < I_p, no two wheel pairs on one point (the wheels of platforms i and
    i + 1 both at joint i would pin it), at most two prescribed joints.
    """

    platforms: tuple[Platform, ...]
    joints: tuple[Joint, ...]
    rotors: tuple[Rotor, ...] = ()

    def __post_init__(self) -> None:
        for name, kind in (("platforms", Platform), ("joints", Joint), ("rotors", Rotor)):
            values = getattr(self, name)
            if not isinstance(values, Sequence) or isinstance(values, str):
                raise InvalidParameterError(f"{name} must be a sequence of {kind.__name__}, "
                                            f"got {values!r}")
            values = tuple(values)
            for v in values:
                if not isinstance(v, kind):
                    raise InvalidParameterError(f"{name} must hold {kind.__name__} values, "
                                                f"got {v!r}")
            object.__setattr__(self, name, values)
        n = len(self.platforms)
        if not 1 <= n <= MAX_PLATFORMS:
            raise InvalidParameterError(
                f"a chain has 1 to {MAX_PLATFORMS} platforms, got {n}")
        if len(self.joints) != n - 1:
            raise InvalidParameterError(
                f"a chain of {n} platforms has {n - 1} joint(s), got {len(self.joints)}")
        for i, p in enumerate(self.platforms, start=1):
            for name, needed in (("front", i > 1), ("rear", i < n)):
                value = getattr(p, name)
                if needed and value is None:
                    raise InvalidParameterError(
                        f"platform {i} needs its {name} position (the joint to platform "
                        f"{i - 1 if name == 'front' else i + 1}), got None")
                if not needed and value is not None:
                    where = "ahead of the first" if name == "front" else "behind the last"
                    raise InvalidParameterError(
                        f"platform {i} has {name} = {value!r}, but there is no platform "
                        f"{where}")
        for i in range(1, n):
            ahead, behind = self.platforms[i - 1], self.platforms[i]
            if ahead.wheel == ahead.rear and behind.wheel == behind.front:
                raise InvalidParameterError(
                    f"the wheel pairs of platforms {i} and {i + 1} coincide at joint {i} "
                    f"(wheel = rear = {ahead.rear!r}, wheel = front = {behind.front!r}): two "
                    "knife edges on one point pin it")
        for r in self.rotors:
            if r.platform > n:
                raise InvalidParameterError(
                    f"a rotor is on platform {r.platform}, but the chain has {n} platform(s)")
            host = self.platforms[r.platform - 1]
            if not host.formal and not r.inertia < host.inertia:
                raise InvalidParameterError(
                    f"a rotor's inertia {r.inertia!r} must be below that of platform "
                    f"{r.platform} ({host.inertia!r}), which includes it")
        prescribed = self.prescribed_joints
        if len(prescribed) >= 3:
            names = ", ".join(str(j) for j in prescribed)
            raise InvalidParameterError(
                f"the chain is over-constrained: {len(prescribed)} prescribed joints "
                f"({names}) but the wheel pairs leave 2 velocities free; make "
                f"{len(prescribed) - 2} of joints {names} passive, torque or servo")

    # --- structure ----------------------------------------------------------------------
    @property
    def n_platforms(self) -> int:
        """N."""
        return len(self.platforms)

    @property
    def prescribed_joints(self) -> tuple[int, ...]:
        """The numbers (1-based) of the prescribed joints."""
        return tuple(i for i, j in enumerate(self.joints, start=1) if j.prescribed)

    @property
    def freedom(self) -> Freedom:
        """The count of coordinates, constraints and free velocities (see :class:`Freedom`)."""
        n, r = self.n_platforms, len(self.rotors)
        coordinates = 3 * n + r - 2 * (n - 1)
        prescribed = len(self.prescribed_joints) + sum(rot.prescribed for rot in self.rotors)
        return Freedom(coordinates, n, prescribed, coordinates - n - prescribed)

    @property
    def shape(self) -> tuple:
        """What the structure of the equations depends on: N and the rotors' platforms (the
        derivation is cached by it; the joints' kinds enter only the numeric stage)."""
        return (self.n_platforms, tuple(r.platform for r in self.rotors))

    # --- conversions --------------------------------------------------------------------
    @classmethod
    def from_physical(cls, physical: PhysicalParams, control: ControlBase) -> Chain:
        """The racer as the chain N = 2 (exactly the issue's mapping; see the module).

        ``control`` is the hinge's: an angle control (a prescribed joint), a servo or a torque
        control.
        """
        p = physical
        front = Platform(p.m1, p.I1, wheel=p.c1, com=p.c1 + p.a1, rear=0.0, half_track=p.b1,
                         wheel_radius=p.h1, kappa=p.kappa1, formal=p.formal)
        back = Platform(p.m2, p.I2, front=0.0, wheel=-p.c2, com=-(p.c2 - p.a2),
                        half_track=p.b2, wheel_radius=p.h2, kappa=p.kappa2, formal=p.formal)
        if is_angle_control(control):
            kind = "prescribed"
        elif isinstance(control, Servo):
            kind = "servo"
        else:
            kind = "torque"
        return cls((front, back), (Joint(kind, control),))

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], where: str = "vehicle") -> Chain:
        """Build from the TOML layout of issue 19 (``platform``, ``joint``, ``rotor`` arrays of
        tables; a joint's and a rotor's ``control`` table as the racer's ``[control]``).

        Raises:
            ConfigError: unknown or missing keys, a table where an array is due.
            InvalidParameterError: a value out of range, an inconsistent chain.
        """
        if not isinstance(data, Mapping):
            raise ConfigError(f"{where}: a vehicle must be a table, got {data!r}")
        check_keys(data, CHAIN_KEYS, "vehicle key(s)", where)
        tables = {}
        for key in CHAIN_KEYS:
            items = data.get(key, [])
            if not isinstance(items, list) or not all(isinstance(t, Mapping) for t in items):
                raise ConfigError(f"{where}: {key} must be an array of tables ([[{key}]]), "
                                  f"got {items!r}")
            tables[key] = items
        if not tables["platform"]:
            raise ConfigError(f"{where}: a vehicle needs at least one [[platform]] table")
        platforms = []
        for i, t in enumerate(tables["platform"], start=1):
            here = f"{where} [[platform]] {i}"
            check_keys(t, PLATFORM_KEYS, "platform key(s)", here)
            _require(t, ("mass", "inertia", "wheel", "com"), here)
            platforms.append(_located(here, lambda t=t: Platform(**t)))
        joints = []
        for i, t in enumerate(tables["joint"], start=1):
            here = f"{where} [[joint]] {i}"
            check_keys(t, JOINT_KEYS, "joint key(s)", here)
            values = dict(t)
            if "control" in values:
                values["control"] = control_from_mapping(values["control"], f"{here} control")
            joints.append(_located(here, lambda v=values: Joint(**v)))
        rotors = []
        for i, t in enumerate(tables["rotor"], start=1):
            here = f"{where} [[rotor]] {i}"
            check_keys(t, ROTOR_KEYS, "rotor key(s)", here)
            _require(t, ROTOR_KEYS, here)
            values = dict(t)
            values["control"] = control_from_mapping(values["control"], f"{here} control")
            rotors.append(_located(here, lambda v=values: Rotor(**v)))
        return _located(where, lambda: cls(tuple(platforms), tuple(joints), tuple(rotors)))

    @classmethod
    def from_toml(cls, path: str | Path) -> Chain:
        """Read a vehicle file (see :meth:`from_mapping`); errors name the file."""
        path = Path(path)
        where = f"vehicle file {str(path)!r}"
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except OSError as exc:
            raise ConfigError(f"cannot read {where}: {exc.strerror or exc}") from None
        except UnicodeDecodeError as exc:
            raise ConfigError(f"{where} is not UTF-8 text: {exc}") from None
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"{where}: malformed TOML: {exc}") from None
        return cls.from_mapping(data, where)

    def as_dict(self) -> dict[str, Any]:
        """The TOML layout :meth:`from_mapping` reads (``from_mapping(as_dict())`` is equal)."""
        out: dict[str, Any] = {"platform": [p.as_dict() for p in self.platforms],
                               "joint": [j.as_dict() for j in self.joints]}
        if self.rotors:
            out["rotor"] = [r.as_dict() for r in self.rotors]
        return out

    def controls(self) -> tuple[AngleControl | ControlBase, ...]:
        """Every control of the chain (joints, then rotors)."""
        return tuple(j.control for j in self.joints if j.control is not None) + \
            tuple(r.control for r in self.rotors)

    @property
    def period(self) -> float:
        """The longest period of the chain's controls (math.inf without a control)."""
        periods = [float(c.period) for c in self.controls()]
        return max(periods) if periods else math.inf


def _require(table: Mapping[str, Any], keys: Sequence[str], where: str) -> None:
    missing = [k for k in keys if k not in table]
    if missing:
        raise ConfigError(f"{where}: missing key(s) {', '.join(map(repr, missing))}; required "
                          f"keys: {', '.join(keys)}")


def _located(where: str, build):
    """``build()``, with the place of the table prefixed to an InvalidParameterError."""
    try:
        return build()
    except InvalidParameterError as exc:
        message = str(exc)
        if message.startswith(where):
            raise
        raise InvalidParameterError(f"{where}: {message}") from None
    except TypeError as exc:  # a Platform/Joint/Rotor built with a bad argument list
        raise ConfigError(f"{where}: {exc}") from None
