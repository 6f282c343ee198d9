"""Positions of the points of the Roller Racer, for drawing and for checks (pure kinematics).

Geometry (Fig. 2 of the paper), with τ1 = (cos ψ, sin ψ), n1 = (-sin ψ, cos ψ) and τ2, n2 the
same for the angle ψ + φ of platform 2:

* P, the hinge, at (x, y);
* C1 = P + c1 τ1, the centre of wheel pair 1 (ahead of the hinge);
* C2 = P - c2 τ2, the centre of wheel pair 2 (behind the hinge); these are the points whose
  lateral velocity the constraints (2.1) set to zero;
* wheel contacts R11 = C1 + b1 n1, R12 = C1 - b1 n1, R21 = C2 + b2 n2, R22 = C2 - b2 n2 (the
  wheels whose angles φ11, φ12, φ21, φ22 appear in (2.2));
* centres of mass A1 = P + (c1 + a1) τ1 and A2 = P - (c2 - a2) τ2, when a1, a2 are given.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["RacerPoints", "points"]


@dataclass(frozen=True, eq=False)
class RacerPoints:
    """Positions of the racer's points along a run; every array has shape (n, 2)."""

    P: np.ndarray
    C1: np.ndarray
    C2: np.ndarray
    R11: np.ndarray
    R12: np.ndarray
    R21: np.ndarray
    R22: np.ndarray
    A1: np.ndarray | None = None
    A2: np.ndarray | None = None


def _frame(angle: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    tau = np.column_stack([np.cos(angle), np.sin(angle)])
    normal = np.column_stack([-np.sin(angle), np.cos(angle)])
    return tau, normal


def points(
    x: ArrayLike,
    y: ArrayLike,
    psi: ArrayLike,
    phi: ArrayLike,
    c1: float,
    c2: float,
    b1: float = 0.0,
    b2: float = 0.0,
    a1: float | None = None,
    a2: float | None = None,
) -> RacerPoints:
    """Positions of P, C1, C2, the four wheel contacts and (if a1, a2 given) A1, A2.

    ``x, y, psi, phi`` are scalars or 1-D arrays of the same length (scalars give n = 1).
    """
    x, y, psi, phi = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, psi, phi))
    x, y, psi, phi = np.broadcast_arrays(x, y, psi, phi)
    P = np.column_stack([x, y])
    tau1, n1 = _frame(psi)
    tau2, n2 = _frame(psi + phi)
    C1 = P + c1 * tau1
    C2 = P - c2 * tau2
    A1 = P + (c1 + a1) * tau1 if a1 is not None else None
    A2 = P - (c2 - a2) * tau2 if a2 is not None else None
    return RacerPoints(
        P=P,
        C1=C1,
        C2=C2,
        R11=C1 + b1 * n1,
        R12=C1 - b1 * n1,
        R21=C2 + b2 * n2,
        R22=C2 - b2 * n2,
        A1=A1,
        A2=A2,
    )
