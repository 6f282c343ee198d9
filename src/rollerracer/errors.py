"""Exceptions raised by :mod:`rollerracer`.

Every error the library raises on purpose is a :class:`RollerRacerError`, so callers (and the
CLI, which turns them into one line on stderr and exit status 2) can catch them all at once.
Each subclass also derives from the matching built-in exception, so ``except ValueError`` keeps
working for code that does not know this package.
"""

from __future__ import annotations

__all__ = [
    "RollerRacerError",
    "InvalidParameterError",
    "SingularControlError",
    "ConfigError",
    "OutputError",
    "PlanError",
    "IntegrationError",
    "BudgetError",
]


class RollerRacerError(Exception):
    """Base class of every error raised deliberately by rollerracer."""


class InvalidParameterError(RollerRacerError, ValueError):
    """A parameter value is out of range or not finite; the message quotes the value."""


class SingularControlError(RollerRacerError, ValueError):
    """A control drives the equations through a singularity.

    Raised when S1 = c1 cos φ + c2 vanishes, or the denominator J1 sin²φ + M S1² of (2.6) is not
    positive, somewhere along the run; the message names the time and the angle.
    """


class ConfigError(RollerRacerError, ValueError):
    """A configuration is malformed: unknown keys, missing keys or bad TOML.

    For unknown keys the message lists the allowed ones.
    """


class OutputError(RollerRacerError, OSError):
    """A result cannot be written (missing folder, no permission, unknown file type)."""


class PlanError(RollerRacerError, ValueError):
    """A manoeuvre cannot be planned (unreachable, infeasible within the limits, or a request
    the planner does not support); the message says what would make it feasible."""


class IntegrationError(RollerRacerError, RuntimeError):
    """The numerical integrator failed to reach the end of the requested time span."""


class BudgetError(IntegrationError):
    """A computation would exceed (or has reached) its work budget.

    ``option`` names the keyword that raises the budget (``max_steps``, ``max_periods``,
    ``max_work``), so that a front end can name its own way of raising it.
    """

    def __init__(self, message: str, option: str):
        super().__init__(message)
        self.option = option
