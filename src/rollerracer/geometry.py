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

__all__ = ["RacerPoints", "points", "ChainPoints", "chain_points"]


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


@dataclass(frozen=True, eq=False)
class ChainPoints:
    """Positions of a chain's points along a run (issue 19): arrays of shape (n, N, 2) by
    platform (``origin``: its s = 0; ``wheel``: C_i; ``com``: A_i; ``left``, ``right``: the
    wheel contacts C_i +- half_track n_i), ``joints`` of shape (n, N - 1, 2), ``heading`` of
    shape (n, N) (theta_i)."""

    origin: np.ndarray
    wheel: np.ndarray
    com: np.ndarray
    left: np.ndarray
    right: np.ndarray
    joints: np.ndarray
    heading: np.ndarray


def chain_points(chain, x: ArrayLike, y: ArrayLike, psi: ArrayLike,
                 phi: ArrayLike) -> ChainPoints:
    """Where every part of ``chain`` is, from the coordinates of a run.

    Parameters
    ----------
    chain
        A :class:`~rollerracer.chain.Chain` of N platforms.
    x, y, psi
        The position of s = 0 of platform 1 and its heading theta_1, shape (n,).
    phi
        The joint angles phi_i = theta_(i+1) - theta_i, shape (n, N - 1).

    Returns
    -------
    ChainPoints
        Each platform's origin O_(i+1) = O_i + rear_i tau_i - front_(i+1) tau_(i+1) (the
        joint's point seen from both platforms), its wheel pair, centre of mass and contacts.
    """
    x, y, psi = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, psi))
    n = chain.n_platforms
    phi = np.asarray(phi, dtype=float).reshape(x.size, n - 1)
    heading = psi[:, None] + np.concatenate([np.zeros((x.size, 1)), np.cumsum(phi, axis=1)],
                                            axis=1)
    tau = np.stack([np.cos(heading), np.sin(heading)], axis=-1)
    normal = np.stack([-np.sin(heading), np.cos(heading)], axis=-1)
    origin = np.empty((x.size, n, 2))
    origin[:, 0] = np.stack([x, y], axis=-1)
    joints = np.empty((x.size, n - 1, 2))
    for i in range(n - 1):
        joints[:, i] = origin[:, i] + chain.platforms[i].rear * tau[:, i]
        origin[:, i + 1] = joints[:, i] - chain.platforms[i + 1].front * tau[:, i + 1]

    def along(name: str) -> np.ndarray:
        s = np.array([getattr(p, name) for p in chain.platforms])
        return origin + s[None, :, None] * tau

    wheel = along("wheel")
    track = np.array([p.track for p in chain.platforms])[None, :, None]
    return ChainPoints(origin, wheel, along("com"), wheel + track * normal,
                       wheel - track * normal, joints, heading)
