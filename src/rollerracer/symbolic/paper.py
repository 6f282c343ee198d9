"""The formulas as printed in the paper, typed in only to be compared with the derivation.

Nothing numeric in the package uses these expressions: tests compare them with what
:mod:`rollerracer.symbolic.quasi_velocity` derives, and ``docs/paper-notes.md`` lists every
place where the two differ.
"""

from __future__ import annotations

import sympy as sp

from .symbols import J1, J2, M, b1, b2, c1, c2, ddphi, delta, dphi, eps, k1, k2, phi, v1

S1 = c1 * sp.cos(phi) + c2
S2 = c1 + c2 * sp.cos(phi)
_DEN = J1 * sp.sin(phi) ** 2 + M * S1**2

#: (2.6) as printed
A = -dphi * sp.sin(phi) * (J1 * S2 + delta * S1) / (S1 * _DEN)
B = (
    ddphi * sp.sin(phi) * S1 * (J1 * c2 - J2 * S1)
    + dphi**2 * (J1 * c1 * c2 * sp.sin(phi) ** 2 - S1 * (c1 * delta * sp.cos(phi) + eps * c2 * S1))
) / (S1 * _DEN)
C = 2 * ((b1**2 * k1 + k2 * b2**2) * sp.sin(phi) ** 2 + k1 * S1**2 + k2 * S2**2) / _DEN
D = (
    2
    * dphi
    * sp.sin(phi)
    * (c1 * k2 * (b2**2 - c2**2) * sp.cos(phi) - c2 * (b1**2 * k1 + k2 * c1**2))
    / _DEN
)

#: right-hand side of (2.6) as printed
DV1 = (A - C) * v1 - B + D

#: (2.7) as printed: psi' (the heading rate)
OMEGA = -(v1 * sp.sin(phi) + c2 * dphi) / S1


def printed_P_arctan() -> sp.Expr:
    """P(phi) of section 3 as printed (real only when J1 M (c1^2 - c2^2) - J1^2 > 0)."""
    root = sp.sqrt(J1 * M * (c1**2 - c2**2) - J1**2)
    Delta = -sp.atan((2 * (M * c1**2 - J1) * sp.cos(phi) + 2 * M * c1 * c2) / (2 * root)) / root
    return sp.sqrt(_DEN) / S1 * sp.exp(delta * Delta)
