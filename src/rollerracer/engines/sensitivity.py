"""Forward sensitivities of a prescribed-angle run: the variational equations beside the state.

For the state X = (v1, psi, x, y) of (2.6)-(2.7), X' = F(X, u(t); r) with the control inputs
u = (phi, phi', phi'') and the reduced parameters r, the sensitivity S_p = dX/dp of a
parameter p obeys

    S_p' = F_X S_p + F_r dr/dp + F_u du/dp,    S_p(0) = dX(0)/dp,

where F_X, F_r, F_u are generated from the derivation (:mod:`rollerracer.model._generated_sens`,
written by :mod:`rollerracer.symbolic.variational`), dr/dp is a unit vector for a reduced
parameter and a column of the generated d(reduced)/d(physical) for a physical one, and du/dp
is the control's exact ``input_derivatives`` for one of its coefficients.  The state and all
sensitivities are one system for the solver (``ODE(sensitivities=...)``): one Jacobian per
step serves every parameter (a matrix product), and the solver's error control covers S.

The parameters a run can be differentiated by (:func:`parameter_names`): the vehicle's fields
(the reduced ones, or for a physical vehicle its fields m1 ... kappa2 together with J1, J2,
M, delta, eps, k1, k2), the control's coefficients (``alpha``, ``Omega``, ``beta``; a Fourier
series' ``Omega``, ``a0``, ``cos[i]``, ``sin[i]``) and the initial state ``v1_0``, ``psi_0``,
``x_0``, ``y_0``.  omega and v2 follow by the chain rule from the same Jacobian.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from .._validate import check_keys
from ..errors import InvalidParameterError
from ..model import _generated_sens as gen
from ..model.model import PARAMETER_ORDER
from .base import Problem

__all__ = ["parameter_names", "check_names", "SensitivitySystem", "SENSITIVITY_COLUMNS",
           "INITIAL_NAMES"]

#: the initial-state parameters, in the order of the state
INITIAL_NAMES = ("v1_0", "psi_0", "x_0", "y_0")
#: the columns whose sensitivities a run carries
SENSITIVITY_COLUMNS = ("v1", "psi", "x", "y", "omega", "v2")
_N = len(gen.STATE_NAMES)
_R = len(gen.REDUCED_NAMES)
_C1 = gen.REDUCED_NAMES.index("c1")


def _physical_names(problem: Problem) -> tuple[str, ...]:
    """A physical vehicle's differentiable fields (h_i only where the radius is known)."""
    p = problem.physical
    return tuple(n for n in gen.PHYSICAL_NAMES
                 if not (n[0] in "hk" and n[-1] in "12" and getattr(p, f"h{n[-1]}") is None))


def parameter_names(problem: Problem) -> tuple[str, ...]:
    """Every parameter a run of ``problem`` can be differentiated by (module docstring)."""
    if problem.physical is not None:
        physical = _physical_names(problem)
        body = (*physical, *(n for n in PARAMETER_ORDER if n not in gen.PHYSICAL_NAMES))
    else:
        body = PARAMETER_ORDER
    control = getattr(problem.control, "coefficient_names", lambda: ())()
    return (*body, *control, *INITIAL_NAMES)


def check_names(names: Sequence[str]) -> tuple[str, ...]:
    """The requested parameter names as a tuple of distinct strings (InvalidParameterError
    quoting the value otherwise); whether the problem has them is checked by the run."""
    if isinstance(names, str) or not all(isinstance(n, str) for n in names):
        raise InvalidParameterError(
            f"sensitivities must be a sequence of parameter names, got {names!r}")
    names = tuple(names)
    if len(set(names)) != len(names):
        raise InvalidParameterError(f"sensitivities name a parameter twice: {names!r}")
    return names


class SensitivitySystem:
    """The state and its sensitivities to ``names`` as one first-order system.

    Parameters
    ----------
    problem
        a prescribed-angle problem (the ``ode`` engine's).
    names
        the parameters (a subset of :func:`parameter_names`).
    rhs
        the engine's right-hand side of the plain state (used for the wheel angles, which
        carry no sensitivities).
    size
        the length of the plain state (4, or 8 with the wheel angles).
    """

    def __init__(self, problem: Problem, names: tuple[str, ...],
                 rhs: Callable, size: int) -> None:
        check_keys(names, parameter_names(problem), "sensitivity parameter(s)")
        self.names, self.size, self._rhs = names, size, rhs
        self._control = problem.control
        self._args = problem.model._args
        physical = set(_physical_names(problem)) if problem.physical is not None else set()
        # dr/dp: the reduced parameters' derivatives, one column per parameter
        self._dr = np.zeros((_R, len(names)))
        if physical:
            p = problem.physical
            values = [getattr(p, n) if getattr(p, n) is not None else 1.0
                      for n in gen.PHYSICAL_NAMES]
            jac = np.array(gen.reduced_jacobian(*values), dtype=float).reshape(_R, -1)
        self.initial = np.zeros((_N, len(names)))
        self._control_columns = []
        for j, name in enumerate(names):
            if name in physical:
                self._dr[:, j] = jac[:, gen.PHYSICAL_NAMES.index(name)]
            elif name in gen.REDUCED_NAMES:
                self._dr[gen.REDUCED_NAMES.index(name), j] = 1.0
            elif name in INITIAL_NAMES:
                self.initial[INITIAL_NAMES.index(name), j] = 1.0
            else:
                self._control_columns.append(j)
        self._control_names = tuple(names[j] for j in self._control_columns)

    def y0(self, state0: Sequence[float]) -> np.ndarray:
        """The initial value of the whole system: the state, then S row by row."""
        return np.concatenate([np.asarray(state0, dtype=float), self.initial.ravel()])

    def _inputs(self, t):
        """du/dp at ``t``: (3, P, *t.shape), zero but for the control's coefficients."""
        t = np.asarray(t, dtype=float)
        du = np.zeros((3, len(self.names), *t.shape))
        if self._control_columns:
            d = self._control.input_derivatives(t, self._control_names)
            du[:, self._control_columns] = np.moveaxis(d, 1, 0)
        return du

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """d/dt of (state, S) at one instant."""
        c = self._control
        n, P = self.size, len(self.names)
        v1, psi, x, yy = y[0], y[1], y[2], y[3]
        values = np.array(gen.rhs_jacobian(v1, psi, x, yy, float(c.phi(t)), float(c.dphi(t)),
                                           float(c.ddphi(t)), *self._args), dtype=float)
        jac = values[_N:].reshape(_N, -1)
        S = y[n:].reshape(_N, P)
        dS = jac[:, :_N] @ S + jac[:, _N:_N + _R] @ self._dr
        if self._control_columns:
            dS += jac[:, _N + _R:] @ self._inputs(t)
        head = values[:_N] if n == _N else np.asarray(self._rhs(t, y[:n]), dtype=float)
        return np.concatenate([head, dS.ravel()])

    def split(self, t: np.ndarray, out: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """(states, sensitivities) from the sampled system ``out`` at times ``t``: the
        sensitivities keyed ``"d(column)/d(parameter)"`` for :data:`SENSITIVITY_COLUMNS`."""
        n, P = self.size, len(self.names)
        states = out[:n]
        S = out[n:].reshape(_N, P, t.size)
        c = self._control
        # the psi row of the Jacobian at the samples: omega = psi' by the chain rule
        with np.errstate(all="ignore"):
            values = gen.rhs_jacobian(*states[:_N], c.phi(t), c.dphi(t), c.ddphi(t),
                                      *self._args)
        values = np.stack(np.broadcast_arrays(*values, t))[:-1]
        omega = values[1]
        row = values[_N:].reshape(_N, -1, t.size)[1]  # dF_psi / d(columns), (18, T)
        domega = (np.einsum("kt,kpt->pt", row[:_N], S)
                  + np.einsum("kt,kp->pt", row[_N:_N + _R], self._dr)
                  + np.einsum("kt,kpt->pt", row[_N + _R:], self._inputs(t)))
        c1 = self._args[_C1]
        dv2 = -c1 * domega - omega * self._dr[_C1][:, None]
        result: dict[str, np.ndarray] = {}
        for j, p in enumerate(self.names):
            for i, column in enumerate(gen.STATE_NAMES):
                result[f"d({column})/d({p})"] = S[i, j]
            result[f"d(omega)/d({p})"] = domega[j]
            result[f"d(v2)/d({p})"] = dv2[j]
        return states, result
