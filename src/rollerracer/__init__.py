"""rollerracer: dynamics of the nonholonomic Roller Racer with a prescribed hinge angle.

Reference: I. A. Bizyaev, A. V. Borisov, I. S. Mamaev, "Exotic Dynamics of Nonholonomic Roller
Racer with Periodic Control", Regular and Chaotic Dynamics 23 (2018) 983-994.

Typical use::

    import rollerracer as rr
    p = rr.preset("fig5")
    traj = rr.simulate(p.params, p.control, p.t_end, **p.initial)

Parameters, controls and errors are imported eagerly (they are light); the presets, the
trajectory, the model, the simulator and the analysis subpackage are imported on first use, so
``import rollerracer`` stays fast and works even while a part is being developed.
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import Any

from . import errors
from .control import Control, Fourier, Harmonic
from .errors import (
    ConfigError,
    IntegrationError,
    InvalidParameterError,
    OutputError,
    RollerRacerError,
    SingularControlError,
)
from .params import PhysicalParams, ReducedParams

__version__ = "0.1.0"

# name -> (module, attribute or None for the module itself), imported on first access.
_LAZY: dict[str, tuple[str, str | None]] = {
    "preset": ("rollerracer.presets", "preset"),
    "preset_names": ("rollerracer.presets", "preset_names"),
    "Preset": ("rollerracer.presets", "Preset"),
    "Trajectory": ("rollerracer.trajectory", "Trajectory"),
    "simulate": ("rollerracer.simulate", "simulate"),
    "Model": ("rollerracer.model", "Model"),
    "analysis": ("rollerracer.analysis", None),
}

__all__ = [
    "__version__",
    "errors",
    "RollerRacerError",
    "InvalidParameterError",
    "SingularControlError",
    "ConfigError",
    "OutputError",
    "IntegrationError",
    "ReducedParams",
    "PhysicalParams",
    "Control",
    "Harmonic",
    "Fourier",
    *_LAZY,
]


def __getattr__(name: str) -> Any:
    """Import the lazily exported names (see ``_LAZY``) on first access."""
    try:
        module_name, attr = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module 'rollerracer' has no attribute {name!r}") from None
    module = importlib.import_module(module_name)
    value = module if attr is None else getattr(module, attr)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


class _Package(types.ModuleType):
    """Keep ``rollerracer.simulate`` the function, not the submodule of the same name.

    When any code imports the submodule ``rollerracer.simulate``, the import system binds it as
    an attribute of this package, which would shadow the function ``rr.simulate`` of the public
    API. This hook binds the function instead (the module stays in ``sys.modules``; use
    ``from rollerracer.simulate import ...`` to reach its other names).
    """

    def __setattr__(self, name: str, value: Any) -> None:
        if name == "simulate" and isinstance(value, types.ModuleType):
            value = getattr(value, "simulate", value)
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
