"""rollerracer: dynamics of the nonholonomic Roller Racer with a prescribed hinge angle.

Reference: I. A. Bizyaev, A. V. Borisov, I. S. Mamaev, "Exotic Dynamics of Nonholonomic Roller
Racer with Periodic Control", Regular and Chaotic Dynamics 23 (2018) 983-994.

Typical use::

    import rollerracer as rr
    scenario = rr.preset("fig5").scenario      # one problem value
    traj = rr.simulate(scenario)

The public names are re-exported here; every module of the package has a name distinct from
them (``rr.simulate`` is the function, :mod:`rollerracer.simulation` its module).
"""

from __future__ import annotations

from . import controls, errors, units
from ._version import __version__
from .analysis import analyze
from .chain import Chain
from .control import Control, Fourier, Harmonic
from .engines import ODE, Engine, Periodic, Problem, engine_names, register_engine
from .engines.chain import ChainRun, simulate_chain
from .errors import (
    BudgetError,
    ConfigError,
    IntegrationError,
    InvalidParameterError,
    OutputError,
    RollerRacerError,
    SingularControlError,
)
from .model import Model, PeriodMap, period_map
from .params import PhysicalParams, ReducedParams
from .presets import Preset, preset, preset_names
from .scenario import Provenance, Scenario
from .simulation import simulate
from .state import State
from .trajectory import Trajectory

__all__ = [
    "__version__",
    "errors",
    "controls",
    "units",
    "Scenario",
    "Provenance",
    "RollerRacerError",
    "InvalidParameterError",
    "SingularControlError",
    "ConfigError",
    "OutputError",
    "IntegrationError",
    "BudgetError",
    "ReducedParams",
    "PhysicalParams",
    "State",
    "Control",
    "Harmonic",
    "Fourier",
    "Preset",
    "preset",
    "preset_names",
    "Model",
    "PeriodMap",
    "period_map",
    "Engine",
    "Problem",
    "ODE",
    "Periodic",
    "engine_names",
    "register_engine",
    "simulate",
    "analyze",
    "Trajectory",
    "Chain",
    "ChainRun",
    "simulate_chain",
]
