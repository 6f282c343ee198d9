"""The columns of a kinematic run (a prescribed hinge angle), built from the integrated states.

The engines that integrate the paper's model (``ode``, ``periodic``) produce the states
(v1, psi, x, y[, the four wheel angles]); :func:`kinematic_trajectory` adds what follows from
them and the control: phi, phi' from the control; v2, omega and the multipliers lambda1,
lambda2 from the model; the energy columns (torque, power, kinetic_energy, work, dissipated)
of :mod:`rollerracer.model.hinge`, deferred to their first access (the cumulative work and
dissipation are a second integration that most uses of a run never read).  It then calls the
plain :class:`~rollerracer.trajectory.Trajectory` constructor, which holds no physics.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..control import Control
from ..errors import IntegrationError
from ..model import Model
from ..model.hinge import ENERGY_COLUMNS, kinematic_energy_columns
from ..trajectory import WHEEL_COLUMNS, DeferredColumns, Event, Trajectory

__all__ = ["kinematic_trajectory", "deferred_energy"]


def kinematic_trajectory(
    model: Model,
    control: Control,
    t: np.ndarray,
    states: np.ndarray,
    *,
    stats: Mapping[str, Any],
    extra: Mapping[str, Any] | None = None,
    info: Mapping[str, Any] | None = None,
    events: Sequence[Event] = (),
) -> Trajectory:
    """The Trajectory of states (v1, psi, x, y[, four wheel angles]) of the kinematic model
    sampled at ``t`` (``stats`` must give engine, method, rtol; see the module docstring).
    ``extra`` adds further optional columns computed by the engine."""
    phi, dphi, ddphi = control.phi(t), control.dphi(t), control.ddphi(t)
    v1 = states[0]
    lambda1, lambda2 = model.multipliers(phi, dphi, ddphi, v1)
    columns = dict(extra or {})
    deferred = []
    if not any(name in columns for name in ENERGY_COLUMNS):
        deferred.append(deferred_energy(model, control, t, v1, float(stats["rtol"])))
    if states.shape[0] == 8:
        columns.update(zip(WHEEL_COLUMNS, states[4:8], strict=True))
    return Trajectory(
        t=t, phi=phi, dphi=dphi, v1=v1, v2=model.v2(phi, dphi, v1),
        omega=model.omega(phi, dphi, v1), psi=states[1], x=states[2], y=states[3],
        lambda1=lambda1, lambda2=lambda2, extra=columns, deferred=deferred,
        params=model.params, control=control, stats=stats, info=info, events=events,
    )  # fmt: skip


def deferred_energy(model: Model, control: Control, t: np.ndarray, v1: np.ndarray,
                    rtol: float) -> DeferredColumns:
    """The energy columns of a kinematic run, deferred: the integrals to the run's own rtol
    (no finer than 1e-12); a run whose integrals exceed their budget keeps its motion and
    its torque, power and kinetic energy, with NaN work and dissipated and a note in
    ``info["energy_columns"]`` saying why."""

    def compute():
        try:
            return kinematic_energy_columns(model, control, t, v1,
                                            rtol=max(float(rtol), 1e-12)), None
        except IntegrationError as error:
            pointwise = kinematic_energy_columns(model, control, t, v1, integrate=False)
            return pointwise, ("energy_columns", f"work and dissipated not computed: {error}")

    return DeferredColumns(ENERGY_COLUMNS, compute)
