"""MJCF (MuJoCo) model of a physical racer, and the gait as MuJoCo's actuator input.

MuJoCo has no knife-edge constraint. The model here is what a MuJoCo user builds instead:

* ``platform1`` -- a free body whose frame is at the hinge P (at the height of its wheel axle),
  x axis along tau1; mass m1 with its **central** moment I1 at A1 = P + (c1 + a1) tau1;
* ``platform2`` -- a child body on the hinge joint ``hinge`` (axis z at P: the angle phi),
  mass m2, central moment I2 at A2 = P - (c2 - a2) tau2; the hinge is rigid in pitch and roll;
* four wheels ``wheel11``, ``wheel12`` (at C1 +- b1 n1) and ``wheel21``, ``wheel22`` (at
  C2 +- b2 n2), each a body on a hinge joint about its axle (the platform's y axis) with a
  sphere of the wheel radius h_i: one contact point per wheel, as the knife edge has; soft
  contact friction (MuJoCo's) holds them sideways, so they creep. The axle damping is kappa_i,
  the package's viscous coefficient (its Rayleigh function is kappa_i phi_ij'^2 / 2 over the
  wheel angles);
* a floor plane, gravity, and the friction coefficient of the scenario's floor (mu), or
  :data:`DEFAULT_FRICTION` without one (the package's knife edges hold any force);
* the hinge driven by a position actuator ``hinge`` (a PD servo): the servo's kp, kd when the
  control is a :class:`~rollerracer.controls.Servo`, else a stiff default (:func:`hinge_gains`),
  or by a motor (the torque itself) for a torque control;
* the keyframe ``initial``: the scenario's initial state with velocities on the constraints;
* velocimeters ``velocity1``, ``velocity2`` at C1, C2 (sites of the same names; the site ``P``
  is the hinge) in the platforms' frames: their y component is the wheel pair's lateral
  velocity, which the knife edge would hold at 0.

MuJoCo's wheels need mass where the package's are massless: each has :data:`WHEEL_MASS` (a thin
disc); :func:`wheel_effect` bounds what they add. The roll and pitch moments of the platforms,
which the planar model never sees, are set equal to their yaw moments.

The gait enters as the actuator's input ``ctrl`` (:func:`reference`): a position actuator
applies kp (ctrl - phi) - kd phi', so ``ctrl = phi_ref + (kd / kp) phi_ref'`` makes it the
servo law kp (phi_ref - phi) + kd (phi_ref' - phi'). :func:`write` puts the tabulated
``ctrl`` beside the XML; :func:`control_callback` is the same for ``mujoco.set_mjcb_control``.
This module writes XML text with the standard library: it does not import MuJoCo.
"""

from __future__ import annotations

import csv
import math
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validate import finite_float, integer_at_least, non_negative, positive
from ..controls.base import is_angle_control, is_torque_control
from ..controls.feedback import Feedback
from ..controls.servo import Servo
from ..controls.shift import shift_control
from ..engines.torque import default_hinge_state
from ..errors import InvalidParameterError
from ..io import atomic_path
from ..model import Model, kinematics
from ..model.hinge import Hinge
from ..params import PhysicalParams
from ..scenario import Scenario

__all__ = [
    "DEFAULT_FRICTION",
    "DEFAULT_GRAVITY",
    "WHEEL_MASS",
    "DEFAULT_HINGE_FREQUENCY",
    "REFERENCE_RATE",
    "Options",
    "hinge_gains",
    "wheel_effect",
    "reference",
    "control_callback",
    "initial_state",
    "mjcf",
    "reference_table",
    "reference_path",
    "write",
]

#: friction coefficient without a floor in the scenario (MuJoCo's own default; rubber on a dry
#: floor); the ideal toy run needs |lambda_i| / N_i up to 1.24 by t = 60 s (docs/mujoco.md)
DEFAULT_FRICTION = 1.0
#: m/s^2, without a floor that gives gravity
DEFAULT_GRAVITY = 9.81
#: kg, each of the four wheels (a thin disc of the wheel radius)
WHEEL_MASS = 0.01
#: rad/s, the natural frequency of the default hinge servo (critically damped): stiff against
#: a gait of about 1 Hz, and within the stability limit omega dt < 2 of MuJoCo's explicit
#: stepping at dt = 1e-2 s
DEFAULT_HINGE_FREQUENCY = 100.0
#: Hz, the default sampling rate of the tabulated reference
REFERENCE_RATE = 1000.0
#: rows of the tabulated reference at most (rate x horizon)
MAX_REFERENCE_ROWS = 10_000_000

INTEGRATORS = ("Euler", "RK4", "implicit", "implicitfast")
CONES = ("pyramidal", "elliptic")
CONDIMS = (1, 3, 4, 6)
#: the half-thickness of the platforms' drawn bars (visual only: they do not collide)
_BAR = 0.01


@dataclass(frozen=True)
class Options:
    """MuJoCo settings of the exported model (MuJoCo's names; defaults in brackets).

    Attributes:
        timestep: s [1e-3]. integrator: one of :data:`INTEGRATORS` [implicitfast].
        cone: friction cone, pyramidal or elliptic [elliptic]. impratio: ratio of friction
            to normal impedance (elliptic cones; > 1 makes friction harder) [1].
        noslip_iterations: MuJoCo's no-slip post-solver iterations [0].
        condim: contact dimension of the wheels: 3 sliding, 4 + torsional, 6 + rolling [3].
        torsional, rolling: their friction coefficients (length units) [0, 0].
        solref, solimp: contact softness; None keeps MuJoCo's defaults (0.02 1; 0.9 0.95
            0.001 0.5 2).
        wheel_mass: kg per wheel [:data:`WHEEL_MASS`].
        hinge_frequency: rad/s of the default servo [:data:`DEFAULT_HINGE_FREQUENCY`].
    """

    timestep: float = 1e-3
    integrator: str = "implicitfast"
    cone: str = "elliptic"
    impratio: float = 1.0
    noslip_iterations: int = 0
    condim: int = 3
    torsional: float = 0.0
    rolling: float = 0.0
    solref: tuple[float, float] | None = None
    solimp: tuple[float, ...] | None = None
    wheel_mass: float = WHEEL_MASS
    hinge_frequency: float = DEFAULT_HINGE_FREQUENCY

    def __post_init__(self) -> None:
        for name in ("timestep", "impratio", "wheel_mass", "hinge_frequency"):
            object.__setattr__(self, name, positive(name, getattr(self, name)))
        for name in ("torsional", "rolling"):
            object.__setattr__(self, name, non_negative(name, getattr(self, name)))
        object.__setattr__(self, "noslip_iterations",
                           integer_at_least("noslip_iterations", self.noslip_iterations, 0))
        _choice("integrator", self.integrator, INTEGRATORS)
        _choice("cone", self.cone, CONES)
        _choice("condim", self.condim, CONDIMS)
        for name, sizes in (("solref", (2,)), ("solimp", (3, 5))):
            value = getattr(self, name)
            if value is None:
                continue
            numbers = tuple(finite_float(f"{name}[{i}]", v) for i, v in enumerate(value))
            if len(numbers) not in sizes:
                raise InvalidParameterError(
                    f"{name} must have {' or '.join(map(str, sizes))} numbers, got {value!r}")
            object.__setattr__(self, name, numbers)

    def replace(self, **changes: Any) -> Options:
        """A copy with some settings changed (validated again)."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        unknown = sorted(set(changes) - set(values))
        if unknown:
            raise InvalidParameterError(f"unknown MJCF option(s) {unknown!r}; options: "
                                        f"{', '.join(values)}")  # fmt: skip
        return Options(**{**values, **changes})


def _choice(name: str, value: Any, allowed: tuple) -> None:
    if value not in allowed:
        raise InvalidParameterError(
            f"{name} must be one of {', '.join(map(str, allowed))}, got {value!r}")


def _physical(scenario: Scenario) -> PhysicalParams:
    """The scenario's physical racer, or a one-line refusal."""
    vehicle = scenario.physical
    if vehicle is None or scenario.units != "SI" or vehicle.formal:
        raise InvalidParameterError(
            f"the MJCF export needs a physical racer in SI units (a [physical] table of "
            f"masses, lengths and central moments, as preset 'toy' has); scenario "
            f"{scenario.label!r} is {scenario.units} with "
            f"{'reduced parameters only' if vehicle is None else 'formal moments'}")
    for i in (1, 2):
        if getattr(vehicle, f"h{i}") is None:
            raise InvalidParameterError(
                f"the MJCF export needs the wheel radii: h{i} is None (give h1, h2 in m)")
    if vehicle.b1 == 0 and vehicle.b2 == 0:
        raise InvalidParameterError(
            "the MJCF export needs a half-track > 0 (b1 or b2): with b1 = b2 = 0 all four "
            "wheels stand on one line and the racer falls over in MuJoCo")
    if isinstance(scenario.control, Feedback):
        raise InvalidParameterError(
            "a feedback control cannot be exported (its policy is Python code of the run); "
            "export the realised schedule (the run's control) instead")
    return vehicle


def _control(scenario: Scenario) -> Any:
    """The control in MuJoCo's time, which starts at the scenario's t0."""
    return shift_control(scenario.control, scenario.t0)


def hinge_gains(scenario: Scenario, options: Options = Options()) -> tuple[float, float] | None:
    """(kp, kd) of the hinge's position actuator, or None for a motor (a torque control).

    A :class:`~rollerracer.controls.Servo` keeps its own gains. Any other angle control gets a
    critically damped servo of natural frequency w = ``options.hinge_frequency`` for the
    hinge's effective inertia m(phi) at the gait's centre (:meth:`Hinge.inertia`, the
    coefficient of phi'' in the hinge torque on the constraints): kp = m w^2, kd = 2 m w.
    """
    control = scenario.control
    if isinstance(control, Servo):
        return control.kp, control.kd
    if is_torque_control(control):
        return None
    centre = getattr(control, "centre", None)  # a duck-typed angle control may not say
    centre = float(control.phi(0.0)) if centre is None else float(centre)
    inertia = float(Hinge(Model(scenario.params)).inertia(centre))
    w = options.hinge_frequency
    return inertia * w**2, 2.0 * inertia * w


def _damping_ratio(control: Any, options: Options) -> float | None:
    """kd / kp of the actuator (it does not depend on the vehicle for the default servo)."""
    if isinstance(control, Servo):
        return control.kd / control.kp
    if is_torque_control(control):
        return None
    return 2.0 / options.hinge_frequency


def reference(control: Any, t: ArrayLike, options: Options = Options()) -> np.ndarray:
    """The hinge actuator's input ``ctrl`` at MuJoCo time t (``data.ctrl[0]``).

    For an angle control phi(t) (and a servo's reference) ``phi + (kd / kp) phi'``, which turns
    MuJoCo's position actuator kp (ctrl - phi) - kd phi' into the servo law; for a torque
    control the torque. MuJoCo holds ``ctrl`` over a step: sampling it at the middle of the
    step (t + dt/2) makes the hold second-order accurate.
    """
    t = np.asarray(t, dtype=float)
    ratio = _damping_ratio(control, options)
    if ratio is None:
        return np.asarray(control.torque(t, np.zeros_like(t), np.zeros_like(t)), dtype=float)
    angle = control.reference if isinstance(control, Servo) else control
    return np.asarray(angle.phi(t), dtype=float) + ratio * np.asarray(angle.dphi(t), dtype=float)


def control_callback(scenario: Scenario, options: Options = Options()) -> Callable:
    """A function ``(model, data)`` that sets ``data.ctrl[0]`` from :func:`reference` at
    ``data.time``: for ``mujoco.set_mjcb_control``."""
    _physical(scenario)
    control = _control(scenario)

    def callback(model: Any, data: Any) -> None:
        data.ctrl[0] = float(reference(control, data.time, options))

    return callback


def wheel_effect(vehicle: PhysicalParams, wheel_mass: float = WHEEL_MASS) -> dict[str, float]:
    """What the four wheels of mass ``wheel_mass`` add, relative to the massless racer.

    Returns:
        ``mass``: 4 m_w / M (the weight); ``inertial_mass``: 6 m_w / M, the mass in the
        kinetic energy of a straight run (each disc's spin adds I/h^2 = m_w / 2);
        ``moment``: the wheels' yaw moment about P at phi = 0 over the platforms'
        (I1 + m1 (c1 + a1)^2 + I2 + m2 (c2 - a2)^2).
    """
    v = vehicle
    mass = v.m1 + v.m2
    wheels = 0.0
    for c, b, h in ((v.c1, v.b1, v.h1), (-v.c2, v.b2, v.h2)):
        wheels += 2 * wheel_mass * (c**2 + b**2) + 2 * _disc(wheel_mass, h)[2]
    platforms = v.moment_about_hinge_1 + v.moment_about_hinge_2
    return {"mass": 4 * wheel_mass / mass, "inertial_mass": 6 * wheel_mass / mass,
            "moment": wheels / platforms}  # fmt: skip


def _disc(mass: float, radius: float) -> tuple[float, float, float]:
    """Central moments (x, y, z) of a thin disc whose axis is y."""
    return mass * radius**2 / 4, mass * radius**2 / 2, mass * radius**2 / 4


def initial_state(scenario: Scenario, options: Options = Options()) -> dict[str, list[float]]:
    """The keyframe ``initial``: ``qpos``, ``qvel`` (velocities on the knife-edge constraints)
    and ``ctrl`` at MuJoCo time 0, in the joint order of :func:`mjcf`."""
    v = _physical(scenario)
    control = _control(scenario)
    state = scenario.state
    if is_angle_control(control):
        phi, dphi = float(control.phi(0.0)), float(control.dphi(0.0))
    else:
        phi, dphi = default_hinge_state(control, state.phi, state.dphi)
    v1, psi = state.v1, state.psi
    w = float(kinematics.omega(phi, dphi, v1, v.c1, v.c2))
    v2 = float(kinematics.v2(w, v.c1))
    u2 = float(kinematics.u2(phi, v1, v2))  # the velocity of P along tau2
    c, s = math.cos(psi), math.sin(psi)
    velocity = (v1 * c - v2 * s, v1 * s + v2 * c, 0.0)
    spins = [(v1 - v.b1 * w) / v.h1, (v1 + v.b1 * w) / v.h1,
             (u2 - v.b2 * (w + dphi)) / v.h2, (u2 + v.b2 * (w + dphi)) / v.h2]  # fmt: skip
    qpos = [state.x, state.y, v.h1, math.cos(psi / 2), 0.0, 0.0, math.sin(psi / 2),
            0.0, 0.0, phi, 0.0, 0.0]  # fmt: skip
    qvel = [*velocity, 0.0, 0.0, w, spins[0], spins[1], dphi, spins[2], spins[3]]
    return {"qpos": qpos, "qvel": qvel,
            "ctrl": [float(reference(control, 0.0, options))]}  # fmt: skip


def _numbers(*values: float) -> str:
    return " ".join(repr(float(x)) for x in values)


def _sub(parent: ET.Element, tag: str, **attributes: Any) -> ET.Element:
    return ET.SubElement(parent, tag, {k: str(a) for k, a in attributes.items()})


def _floor_friction(scenario: Scenario) -> tuple[float, float]:
    """(mu, g): the floor's, else the defaults (a floor of given normal loads has no g: MuJoCo's
    loads come from its own masses under the default g)."""
    floor = scenario.floor
    mu = DEFAULT_FRICTION if floor is None else floor.mu
    gravity = floor.gravity if floor is not None and floor.gravity is not None \
        else DEFAULT_GRAVITY
    return mu, gravity


def mjcf(scenario: Scenario, options: Options = Options()) -> str:
    """The MJCF model of ``scenario`` as XML text (module docstring).

    Raises:
        InvalidParameterError: a reduced (dimensionless) or formal scenario, wheel radii
            missing, both half-tracks 0, or a feedback control.
    """
    v = _physical(scenario)
    mu, gravity = _floor_friction(scenario)
    friction = _numbers(mu, options.torsional, options.rolling)
    root = ET.Element("mujoco", model=f"rollerracer {scenario.label}")
    ET.SubElement(root, "compiler", angle="radian", autolimits="true", inertiafromgeom="false")
    _sub(root, "option", timestep=repr(options.timestep), integrator=options.integrator,
         gravity=_numbers(0, 0, -gravity), cone=options.cone, impratio=repr(options.impratio),
         noslip_iterations=options.noslip_iterations)  # fmt: skip
    default = _sub(root, "default")
    _sub(default, "geom", contype=0, conaffinity=0, rgba="0.6 0.6 0.7 1")
    wheel_class = _sub(default, "default", **{"class": "wheel"})
    wheel_geom = {"contype": 1, "conaffinity": 0, "condim": options.condim, "friction": friction,
                  "rgba": "0.2 0.2 0.2 1"}  # fmt: skip
    if options.solref is not None:
        wheel_geom["solref"] = _numbers(*options.solref)
    if options.solimp is not None:
        wheel_geom["solimp"] = _numbers(*options.solimp)
    _sub(wheel_class, "geom", type="sphere", **wheel_geom)
    _sub(wheel_class, "joint", type="hinge", axis="0 1 0")

    world = _sub(root, "worldbody")
    _sub(world, "light", pos="0 0 5", dir="0 0 -1", directional="true")
    floor = {"contype": 1, "conaffinity": 1, "condim": options.condim, "friction": friction,
             "rgba": "0.8 0.8 0.8 1"}  # fmt: skip
    for name in ("solref", "solimp"):
        if getattr(options, name) is not None:
            floor[name] = _numbers(*getattr(options, name))
    _sub(world, "geom", name="floor", type="plane", size="0 0 1", **floor)

    p1 = _sub(world, "body", name="platform1", pos=_numbers(0, 0, v.h1))
    _sub(p1, "freejoint", name="root")
    _sub(p1, "inertial", pos=_numbers(v.c1 + v.a1, 0, 0), mass=repr(v.m1),
         diaginertia=_numbers(v.I1, v.I1, v.I1))
    _sub(p1, "site", name="P", pos="0 0 0", size=repr(2 * _BAR))
    _sub(p1, "site", name="C1", pos=_numbers(v.c1, 0, 0), size=repr(_BAR))
    _sub(p1, "geom", name="frame1", type="capsule", size=repr(_BAR),
         fromto=_numbers(0, 0, 0, v.c1, 0, 0))
    if v.b1 > 0:
        _sub(p1, "geom", name="axle1", type="capsule", size=repr(_BAR),
             fromto=_numbers(v.c1, -v.b1, 0, v.c1, v.b1, 0))
    _wheels(p1, "1", v.c1, v.b1, 0.0, v.h1, v.kappa1, options.wheel_mass)

    p2 = _sub(p1, "body", name="platform2", pos="0 0 0")
    _sub(p2, "joint", name="hinge", type="hinge", axis="0 0 1")
    _sub(p2, "inertial", pos=_numbers(-(v.c2 - v.a2), 0, 0), mass=repr(v.m2),
         diaginertia=_numbers(v.I2, v.I2, v.I2))
    dz = v.h2 - v.h1
    _sub(p2, "site", name="C2", pos=_numbers(-v.c2, 0, dz), size=repr(_BAR))
    _sub(p2, "geom", name="frame2", type="capsule", size=repr(_BAR),
         fromto=_numbers(0, 0, 0, -v.c2, 0, dz))
    if v.b2 > 0:
        _sub(p2, "geom", name="axle2", type="capsule", size=repr(_BAR),
             fromto=_numbers(-v.c2, -v.b2, dz, -v.c2, v.b2, dz))
    _wheels(p2, "2", -v.c2, v.b2, dz, v.h2, v.kappa2, options.wheel_mass)

    actuator = _sub(root, "actuator")
    gains = hinge_gains(scenario, options)
    control = scenario.control
    if gains is None:
        _sub(actuator, "motor", name="hinge", joint="hinge", gear="1")
    else:
        attributes = {"kp": repr(gains[0]), "kv": repr(gains[1])}
        if isinstance(control, Servo) and math.isfinite(control.torque_limit):
            attributes["forcerange"] = _numbers(-control.torque_limit, control.torque_limit)
        _sub(actuator, "position", name="hinge", joint="hinge", **attributes)

    sensor = _sub(root, "sensor")
    for pair in ("1", "2"):  # in the site's (the platform's) frame: y is the lateral velocity
        _sub(sensor, "velocimeter", name=f"velocity{pair}", site=f"C{pair}")
    state = initial_state(scenario, options)
    keyframe = _sub(root, "keyframe")
    _sub(keyframe, "key", name="initial", time="0", qpos=_numbers(*state["qpos"]),
         qvel=_numbers(*state["qvel"]), ctrl=_numbers(*state["ctrl"]))
    ET.indent(root)
    return ET.tostring(root, encoding="unicode") + "\n"


def _wheels(parent: ET.Element, pair: str, c: float, b: float, dz: float, h: float,
            kappa: float, mass: float) -> None:
    """The two wheels of a pair at (c, +-b, dz) in the platform's frame."""
    for index, side in (("1", 1.0), ("2", -1.0)):
        name = f"wheel{pair}{index}"
        body = _sub(parent, "body", name=name, pos=_numbers(c, side * b, dz))
        _sub(body, "joint", name=name, damping=repr(kappa), **{"class": "wheel"})
        _sub(body, "inertial", pos="0 0 0", mass=repr(mass), diaginertia=_numbers(*_disc(mass, h)))
        _sub(body, "geom", name=name, size=repr(h), **{"class": "wheel"})


def reference_table(scenario: Scenario, rate: float = REFERENCE_RATE,
                    options: Options = Options()) -> dict[str, np.ndarray]:
    """The gait sampled at ``rate`` Hz over MuJoCo's time 0 ... t_end - t0: columns ``t``,
    ``ctrl`` and, for an angle control (or a servo's reference), ``phi``, ``dphi``."""
    _physical(scenario)
    rate = positive("rate", rate)
    span = scenario.t_end - scenario.t0
    rows = span * rate + 1.0  # a float: inf rather than an overflow
    if not rows <= MAX_REFERENCE_ROWS:
        raise InvalidParameterError(
            f"the reference would have {rows:.3g} rows (rate {rate!r} Hz over {span!r} s); at most "
            f"{MAX_REFERENCE_ROWS}: lower the rate")
    t = np.arange(math.floor(rows + 1e-9)) / rate
    control = _control(scenario)
    table = {"t": t}
    if not is_torque_control(control) or isinstance(control, Servo):
        angle = control.reference if isinstance(control, Servo) else control
        table["phi"] = np.asarray(angle.phi(t), dtype=float)
        table["dphi"] = np.asarray(angle.dphi(t), dtype=float)
    table["ctrl"] = reference(control, t, options)
    return table


def reference_path(path: str | Path) -> Path:
    """Where :func:`write` puts the reference of the model ``path``: ``NAME.reference.csv``."""
    path = Path(path)
    return path.with_name(f"{path.stem}.reference.csv")


def write(scenario: Scenario, path: str | Path, options: Options = Options(),
          rate: float = REFERENCE_RATE) -> tuple[Path, Path]:
    """Write the MJCF model to ``path`` and the tabulated reference beside it (atomically).

    Returns:
        (the model's path, the reference's path).
    """
    text = mjcf(scenario, options)
    table = reference_table(scenario, rate, options)
    csv_path = reference_path(path)
    with atomic_path(csv_path) as tmp, open(tmp, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(list(table))
        writer.writerows(zip(*(map(repr, column.tolist()) for column in table.values()),
                             strict=True))  # fmt: skip
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text, encoding="utf-8")
    return Path(path), csv_path
