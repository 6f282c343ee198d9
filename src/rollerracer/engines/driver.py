"""One step loop and one budget policy for the engines that step a scipy solver.

The ``ode``, ``torque`` and ``skidding`` engines all advance a scipy ``OdeSolver`` (DOP853,
Radau, ...) step by step and read its dense output.  :class:`StepBudget` is their common
work budget and :meth:`StepBudget.steps` their common loop:

* **before the run** the engine estimates the steps the run takes (:func:`estimate_steps`:
  the steps that the accuracy asked for needs per period of the control, an empirical
  constant times rtol^(-1/order) of the method, and for the explicit methods the stability
  limit of the stiffness int |A - C| dt; calibrated so that on the shipped presets the
  estimate stays between 0.1 and 10 times the steps taken) and the samples of the dense
  output it will evaluate; a run whose estimate exceeds ``max_steps`` is refused before it
  starts;
* **during the run** every step counts one unit of work, every restart of the solver (a
  mode switch of the skidding engine) one more, and every :data:`SAMPLES_PER_UNIT` output
  samples one more (the cost of the dense output, the columns and the energy integrals
  there); the run stops when the count reaches ``max_steps``, and after
  :data:`PROJECT_AFTER` steps also when the rate so far projects more than
  ``PROJECTION_FACTOR * max_steps`` units over [0, t_end] (steps so small that the run would
  not end).

Both refusals are :class:`~rollerracer.errors.BudgetError` with ``option="max_steps"``, the
keyword that raises the budget.  :meth:`StepBudget.stats` gives what a Trajectory's ``stats``
records: the steps, the switches, the estimate and the budget.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from ..errors import BudgetError, IntegrationError

__all__ = [
    "StepBudget",
    "estimate_steps",
    "stability_steps",
    "sample_dense",
    "DEFAULT_MAX_STEPS",
    "PROJECT_AFTER",
    "PROJECTION_FACTOR",
    "SAMPLES_PER_UNIT",
    "EXPLICIT",
]

#: default step budget (fig5 with the ode engine: about 11,000 steps over t = 1500, 58,000
#: over t = 4000, which is refused)
DEFAULT_MAX_STEPS = 50_000
#: units of work after which the rate of progress is projected over [0, t_end]
PROJECT_AFTER = 500
PROJECTION_FACTOR = 2.0
#: output samples that count as one unit of work: at a sample the dense output, the columns
#: (multipliers, v2, omega) and the energy integrals of the deferred energy columns (one
#: integration per interval between samples, done when a file is written) cost together
#: about a twentieth of a step of DOP853 (measured on fig3 with 1e5 samples: about 0.25 ms a
#: sample against 5 ms a step), so 2e6 samples weigh as 100,000 steps
SAMPLES_PER_UNIT = 20
#: explicit methods: their steps are bounded by stability, h |A - C| <= _STABILITY
EXPLICIT = ("DOP853", "RK45", "RK23")
_STABILITY = 7.0
#: (p, steps per period of the control at rtol = 1e-10) of each method: the local error of a
#: method of order p scales as h^(p+1), so the steps per period scale as rtol^(-1/p) (for
#: Radau, whose error estimate is of lower order than the method, p = 4 fits the
#: measurements).  The constants are a little below the fewest steps per period measured on
#: fig3, fig9 and fig10c at rtol 1e-6 and 1e-9 (DOP853: 20 to 38; RK45: 86 to 143; RK23:
#: 3300 to 4800; Radau: 470 to 610; BDF: 360 to 490; LSODA: 150 to 360), so the estimate is
#: about a lower bound there and within a factor 3 of the steps taken.
_ACCURACY = {"DOP853": (8, 12.0), "RK45": (5, 80.0), "RK23": (3, 3000.0),
             "Radau": (4, 450.0), "BDF": (5, 300.0), "LSODA": (5, 150.0)}


def estimate_steps(periods: float, method: str, rtol: float, *, varying: bool = True,
                   stiffness: float = 0.0, frequency: float = 1.0) -> float:
    """The steps a run over ``periods`` periods of its control is expected to take.

    ``frequency`` is the mean over the run of the fastest rate of the motion in units of the
    control's angular frequency (1: the motion is as fast as the control; the heading of a
    fast racer turns faster); the accuracy needs steps in proportion to it.  ``stiffness`` is
    the integral over one period of the largest decay rate (int |A - C| dt of (2.6)): explicit
    methods are stable only for h |rate| <= 7.  A constant control (``varying=False``) needs
    no resolution of it.
    """
    order, per_period = _ACCURACY[method]
    steps = 1.0
    if varying:
        steps = max(steps, periods * per_period * max(1.0, frequency)
                    * (rtol / 1e-10) ** (-1.0 / order))
    if method in EXPLICIT:
        steps = max(steps, stability_steps(periods, stiffness))
    return steps


def stability_steps(periods: float, stiffness: float) -> float:
    """The steps an explicit method needs to stay stable: h |rate| <= 7 (DOP853's limit;
    RK45 and RK23 need more) over ``periods`` periods of ``stiffness`` each."""
    return stiffness * periods / _STABILITY


def sample_dense(out: np.ndarray, times: np.ndarray, k: int, t: float, dense) -> int:
    """Fill ``out[:, k:j]`` with the dense output at the times up to ``t``; return j."""
    j = int(np.searchsorted(times, t, side="right"))
    if j > k:
        out[:, k:j] = dense(times[k:j])
    return j


class StepBudget:
    """The work budget of one run (see the module docstring).

    Args:
        max_steps: the budget (units of work: steps, solver restarts, output samples / 100).
        t_end: the end of the run (for the projection).
        estimate: the estimated steps of the run (before it starts).
        samples: the output samples it evaluates.
        what: how the message names the work ("steps of DOP853").
        why: what the estimate comes from, for the message of a refusal before the run.
        hint: what else the user may do, for that message ("use an implicit method").
    """

    option = "max_steps"

    def __init__(self, max_steps: int, t_end: float, estimate: float, *, samples: int = 0,
                 what: str = "steps", why: str = "", hint: str = "") -> None:
        self.max_steps = int(max_steps)
        self.t_end = float(t_end)
        self.estimate = float(estimate)
        self.samples = int(samples)
        self.what = what
        self.steps = 0
        self.switches = 0
        self.nfev = 0
        self.njev: int | None = None
        output = self.samples / SAMPLES_PER_UNIT
        needed = self.estimate + output
        if not needed <= self.max_steps:
            detail = f" ({why})" if why else ""
            cost = f" and {self.samples} output samples" if output >= 0.1 * needed else ""
            remedies = ["raise max_steps", "shorten t_end"]
            remedies += ["ask for fewer samples"] if cost else []
            remedies += [hint] if hint else []
            raise BudgetError(
                f"the run needs about {self.estimate:.3g} {what}{cost} over [0, "
                f"{self.t_end:g}]{detail}, more than max_steps={self.max_steps}: "
                f"{', '.join(remedies[:-1])} or {remedies[-1]}",
                self.option,
            )

    @property
    def work(self) -> float:
        """Units of work done so far (steps, restarts and the output samples)."""
        return self.steps + self.switches + self.samples / SAMPLES_PER_UNIT

    def check(self, t: float) -> None:
        """BudgetError if the work reached the budget, or projects beyond it, at time t."""
        work = self.work
        if work >= self.max_steps:
            raise BudgetError(
                f"stopped at t = {t:.6g} of {self.t_end:g} after {self.steps} {self.what}"
                + (f" and {self.switches} mode switches" if self.switches else "")
                + f": the budget max_steps={self.max_steps} is spent; raise max_steps",
                self.option,
            )
        if self.steps >= PROJECT_AFTER and self.steps % 100 == 0:
            stepped = self.steps + self.switches
            output = self.samples / SAMPLES_PER_UNIT
            projected = stepped * self.t_end / t + output if t > 0 else math.inf
            if projected > PROJECTION_FACTOR * self.max_steps:
                raise BudgetError(
                    f"at t = {t:.6g} after {self.steps} {self.what} the run projects "
                    f"{projected:.3g} units of work over [0, {self.t_end:g}], more than "
                    f"{PROJECTION_FACTOR:g} x max_steps={self.max_steps}: the steps are too "
                    "small (raise max_steps or shorten t_end)",
                    self.option,
                )

    def switch(self, t: float) -> None:
        """Count one restart of the solver (a mode switch) at time t."""
        self.switches += 1
        self.check(t)

    def steps_of(self, solver, *, failure: str = "integration failed",
                 finite: Callable[[np.ndarray], bool] | None = None,
                 ignore_overflow: bool = False) -> Iterator[tuple[float, float, Any]]:
        """Step ``solver`` to its end under this budget, yielding (t_old, t, dense output)
        after every step; IntegrationError where the solver fails or the state overflows.

        ``finite`` tells which states count as finite (default: every component);
        ``ignore_overflow`` silences numpy's overflow warnings inside the solver's step."""
        finite = finite or (lambda y: bool(np.all(np.isfinite(y))))
        while solver.status == "running":
            self.check(solver.t)
            with np.errstate(over="ignore" if ignore_overflow else None):
                message = solver.step()
            self.steps += 1
            if solver.status == "failed":
                raise IntegrationError(f"{failure} at t = {solver.t:.6g}: {message}")
            if not finite(solver.y):
                raise IntegrationError(
                    f"integration produced non-finite values (overflow) at t = {solver.t:.6g}"
                )
            yield solver.t_old, solver.t, solver.dense_output()

    def absorb(self, solver) -> None:
        """Add the evaluations of a solver that is done (or abandoned) to :attr:`nfev`,
        :attr:`njev`."""
        self.nfev += int(solver.nfev)
        njev = getattr(solver, "njev", None)
        if njev is not None:
            self.njev = (self.njev or 0) + int(njev)

    def stats(self) -> dict[str, Any]:
        """What the run's ``stats`` records of the budget: steps, switches, njev, estimate,
        the budget."""
        out: dict[str, Any] = {"steps": self.steps, "estimate": self.estimate,
                               "estimate_of": "steps", "budget": {self.option: self.max_steps},
                               "samples": self.samples}
        if self.switches:
            out["switches"] = self.switches
        if self.njev is not None:
            out["njev"] = self.njev
        return out
