"""Integration engines behind :func:`rollerracer.simulate`, one module each, one contract.

:mod:`.base` defines the contract (:class:`Engine`, :class:`Problem`) and the registry;
importing this package registers the engines shipped with rollerracer:

* ``"ode"`` -- :class:`ODE`: solve_ivp on the full state;
* ``"periodic"`` -- :class:`Periodic`: the period map of the linear equation (2.6);
* ``"skidding"`` -- :class:`Skidding`: stick/slip wheel pairs under Coulomb friction;
* ``"torque"`` -- :class:`Torque`: the hinge driven by a torque or a servo.

:mod:`.sensitivity` (:class:`SensitivitySystem`) adds the forward sensitivities of a run to
the ``ode`` engine (``ODE(sensitivities=[...])``).

A new engine is a new module that defines a frozen dataclass subclass of :class:`Engine`,
decorates it with :func:`register_engine`, and is imported below.
"""

from .base import (
    Engine,
    Problem,
    choose_engine,
    engine_class,
    engine_names,
    make_engine,
    register_engine,
)
from .ode import ODE
from .periodic import Periodic
from .sensitivity import SensitivitySystem, parameter_names
from .skidding import Skidding
from .torque import Torque

__all__ = [
    "Engine",
    "Problem",
    "register_engine",
    "engine_names",
    "engine_class",
    "make_engine",
    "choose_engine",
    "ODE",
    "Periodic",
    "Skidding",
    "Torque",
    "SensitivitySystem",
    "parameter_names",
]
