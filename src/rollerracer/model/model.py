"""The reduced equations of motion as vectorised numpy functions of (phi, phi', phi'', v1).

Everything here evaluates code generated from the symbolic derivation
(:mod:`rollerracer.model._generated`, written by :mod:`rollerracer.symbolic.codegen`); no formula of
the paper is typed in by hand.  The reduced equation is the paper's (2.6),

    v1' = (A - C) v1 - B + D,   A = phi' Abar(phi),  B = phi'' Bdd(phi) + phi'^2 Bd2(phi),
                                C = C(phi),          D = phi' Dbar(phi),

and the constraints (2.4) give omega = -(v1 sin phi + c2 phi') / S1 and v2 = -c1 omega with
S1 = c1 cos phi + c2.

Multipliers.  lambda1, lambda2 are those of (2.3) with the constraint functions normalised
as in (2.4): f1 = v2 + c1 omega, f2 = v1 sin phi - v2 cos phi + c2 (phi' + omega).  With that
normalisation lambda1 is the lateral force that the ground exerts on wheel pair 1 along
n1 = (-sin psi, cos psi), and the force on wheel pair 2 is -lambda2 n2 (n2 the left normal of
platform 2).  Both are polynomials of degree two in v1, the structure (2.5).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from ..control import Control, Fourier
from ..controls import PeriodicControl
from ..errors import InvalidParameterError, SingularControlError
from ..params import ReducedParams
from ..symbolic.structure import DV1_FACTORS
from . import _generated, kinematics

#: order of the parameters in the generated functions
PARAMETER_ORDER = ("J1", "J2", "M", "c1", "c2", "delta", "eps", "k1", "k2", "b1", "b2")


#: periods of a control that the equations are computed with (T^2 and 1/T^2 stay finite)
PERIOD_RANGE = (1e-100, 1e100)
#: samples of one period used by :meth:`Model.check_control`
CHECK_SAMPLES = 4096
#: the most harmonics of a Fourier control that :meth:`Model.check_control` accepts
MAX_HARMONICS = 10_000
#: refinement rounds of the enclosure of a Fourier control's range (each halves the panels)
_MAX_REFINE = 60
#: panels followed at once during that refinement (beyond: the enclosure decides)
_MAX_PANELS = 1 << 16


def check_period(period: float, source: object) -> None:
    """Refuse a period outside :data:`PERIOD_RANGE` (InvalidParameterError quoting it and the
    control or frequency ``source`` it comes from): T^2 and 1/T^2 must stay finite."""
    if not PERIOD_RANGE[0] <= period <= PERIOD_RANGE[1]:
        raise InvalidParameterError(
            f"the period of the control must lie in [{PERIOD_RANGE[0]:g}, "
            f"{PERIOD_RANGE[1]:g}] (its square and inverse must stay finite), got "
            f"{period!r} from {source!r}"
        )


class PhiCoefficients(NamedTuple):
    """The phi-only factors: A = phi' Abar, B = phi'' Bdd + phi'^2 Bd2, C, D = phi' Dbar."""

    Abar: np.ndarray
    Bdd: np.ndarray
    Bd2: np.ndarray
    C: np.ndarray
    Dbar: np.ndarray


class Coefficients(NamedTuple):
    """A, B, C, D of (2.6) at given (phi, phi', phi'')."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray


def combine_terms(terms, coefficients, v1, dphi, ddphi):
    """sum(coef * v1**i * dphi**j * ddphi**k) over the generated (i, j, k) terms."""
    total = 0.0
    for (i, j, k), coefficient in zip(terms, coefficients, strict=True):
        total = total + coefficient * v1**i * dphi**j * ddphi**k
    return total


@dataclass(frozen=True)
class Model:
    """The numeric model for one set of reduced parameters.

    The parameters may also be numpy arrays (any object with the attributes of
    :class:`ReducedParams`): every method broadcasts, which is what parameter studies use.
    """

    params: ReducedParams
    #: controls (and sample counts) that passed :meth:`check_control` for this model: a run
    #: checks its control once although several of its steps ask
    _accepted: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def _args(self) -> tuple:
        # numpy scalars (not Python floats): an overflow gives inf and a warning, never an
        # OverflowError or ZeroDivisionError from the generated code
        return tuple(np.asarray(getattr(self.params, name), dtype=float)[()]
                     for name in PARAMETER_ORDER)

    # --- kinematics of the constraints ---------------------------------------------------
    def S1(self, phi: ArrayLike) -> np.ndarray:
        """S1 = c1 cos phi + c2; the constraints are singular where it vanishes."""
        return kinematics.S1(phi, self.params.c1, self.params.c2)

    def omega(self, phi: ArrayLike, dphi: ArrayLike, v1: ArrayLike) -> np.ndarray:
        """Angular velocity of platform 1 from the constraints (2.4)."""
        return kinematics.omega(phi, dphi, v1, self.params.c1, self.params.c2)

    def v2(self, phi: ArrayLike, dphi: ArrayLike, v1: ArrayLike) -> np.ndarray:
        """Lateral velocity of the hinge P in the frame of platform 1: v2 = -c1 omega."""
        return kinematics.v2(self.omega(phi, dphi, v1), self.params.c1)

    # --- the reduced equation -------------------------------------------------------------
    def phi_coefficients(self, phi: ArrayLike) -> PhiCoefficients:
        """Abar, Bdd, Bd2, C, Dbar as functions of phi alone."""
        terms = dict(
            zip(_generated.DV1_TERMS, _generated.dv1_coefficients(phi, *self._args), strict=True)
        )
        zero = np.zeros_like(np.asarray(phi, dtype=float))
        return PhiCoefficients(**{
            factor: sign * terms.get(monomial, zero)
            for factor, (monomial, sign) in DV1_FACTORS.items()
        })

    def coefficients(self, phi: ArrayLike, dphi: ArrayLike, ddphi: ArrayLike) -> Coefficients:
        """A, B, C, D of (2.6)."""
        c = self.phi_coefficients(phi)
        dphi = np.asarray(dphi, dtype=float)
        return Coefficients(
            A=dphi * c.Abar, B=ddphi * c.Bdd + dphi**2 * c.Bd2, C=c.C, D=dphi * c.Dbar
        )

    def dv1(self, phi: ArrayLike, dphi: ArrayLike, ddphi: ArrayLike, v1: ArrayLike) -> np.ndarray:
        """Right-hand side of the reduced equation (2.6)."""
        coefficients = _generated.dv1_coefficients(phi, *self._args)
        return combine_terms(_generated.DV1_TERMS, coefficients, v1, dphi, ddphi)

    def multipliers(
        self, phi: ArrayLike, dphi: ArrayLike, ddphi: ArrayLike, v1: ArrayLike
    ) -> tuple[np.ndarray, np.ndarray]:
        """(lambda1, lambda2): see the module docstring for their meaning and sign.

        Raises:
            InvalidParameterError: c1 = 0 (the reactions of the derivation grow like 1/c1).
        """
        self.check_reactions()
        args = self._args
        return (
            combine_terms(
                _generated.LAMBDA1_TERMS,
                _generated.lambda1_coefficients(phi, *args),
                v1,
                dphi,
                ddphi,
            ),
            combine_terms(
                _generated.LAMBDA2_TERMS,
                _generated.lambda2_coefficients(phi, *args),
                v1,
                dphi,
                ddphi,
            ),
        )

    def check_reactions(self, control: Control | None = None,
                        samples: int = CHECK_SAMPLES) -> None:
        """Raise InvalidParameterError if the reactions are undefined: c1 = 0 (or -0.0), or
        (given a control) their coefficients overflow over a period of it."""
        c1 = np.asarray(self.params.c1)
        if np.any(c1 == 0.0):
            raise InvalidParameterError(
                f"c1 must be nonzero for the reactions, got {self.params.c1!r}: lambda1 and "
                "lambda2 of the derivation grow like 1/c1 (C1 on the hinge)"
            )
        if control is None:
            return
        with np.errstate(all="ignore"):
            phi = control.phi(np.linspace(0.0, float(control.period), samples + 1))
            values = [*_generated.lambda1_coefficients(phi, *self._args),
                      *_generated.lambda2_coefficients(phi, *self._args)]
        if not all(np.all(np.isfinite(v)) for v in values):
            raise InvalidParameterError(
                "the coefficients of the reactions overflow over a period of the control for "
                f"these parameters ({_extreme_values(self.params)})"
            )

    # --- admissibility of a control ----------------------------------------------------------
    def check_control(self, control: Control, samples: int = CHECK_SAMPLES) -> None:
        """Raise unless the equations are regular and finite along the whole control.

        The control is periodic, so one period decides every run.  Refused:

        * S1 = c1 cos(phi) + c2 vanishing (or ``|S1|`` below 1e-9 of ``|c1| + |c2|``)
          anywhere: decided on the range of phi over a period (:func:`phi_range`, exact for a
          harmonic control, a rigorous enclosure refined until it decides for a Fourier
          series) against the zeros of S1 (cos(phi) = -c2/c1), not by sampling alone
          (:class:`SingularControlError`);
        * then ``J1 sin^2(phi) + M S1^2 >= M min|S1|^2 > 0`` holds exactly (J1, M > 0); refused
          only if that bound underflows to 0;
        * a period outside :data:`PERIOD_RANGE`, a Fourier series with more than
          :data:`MAX_HARMONICS` terms, and controls or
          parameters whose phi, phi', phi'' or coefficients of (2.6) overflow over the period
          (:class:`InvalidParameterError`, quoting the extreme values).
        """
        try:
            key = (control, int(samples))
            if self._accepted.get(key):
                return
        except TypeError:  # an unhashable control: checked every time
            key = None
        self._check_control(control, samples)
        if key is not None:
            self._accepted[key] = True

    def _check_control(self, control: Control, samples: int) -> None:
        p = self.params
        if isinstance(control, Fourier) and max(len(control.cos), len(control.sin)) > \
                MAX_HARMONICS:
            raise InvalidParameterError(
                f"a Fourier control may have at most {MAX_HARMONICS} harmonics, got "
                f"{max(len(control.cos), len(control.sin))}"
            )
        period = float(control.period)
        check_period(period, control)
        t = np.linspace(0.0, period, samples + 1)
        try:
            with np.errstate(all="ignore"):
                phi, dphi, ddphi = control.phi(t), control.dphi(t), control.ddphi(t)
                bound = _ddphi_bound(control)
            finite = (np.all(np.isfinite(phi)) and np.all(np.isfinite(dphi))
                      and np.all(np.isfinite(ddphi)) and (bound is None or math.isfinite(bound)))
        except (OverflowError, ZeroDivisionError):
            finite = False
        if not finite:
            raise InvalidParameterError(
                f"the control {control!r} overflows: phi, phi' or phi'' is not finite "
                "over a period"
            )
        min_abs = self._check_S1(control, t, phi, bound)
        low = float(np.float64(p.M) * np.float64(min_abs) ** 2) if min_abs < 1e150 else math.inf
        if not low > 0:
            raise SingularControlError(
                f"J1 sin^2(phi) + M S1^2 >= M min|S1|^2 = {low!r} is not positive in floating "
                f"point (M = {p.M!r}, min|S1| = {min_abs!r})"
            )
        with np.errstate(all="ignore"):
            values = self.phi_coefficients(phi)
        if not all(np.all(np.isfinite(v)) for v in values):
            raise InvalidParameterError(
                "the coefficients of the equations overflow over a period of the control for "
                f"these parameters ({_extreme_values(p)})"
            )

    def _check_S1(self, control: Control, t: np.ndarray, phi: np.ndarray, bound) -> float:
        """Raise SingularControlError if |S1| gets below the threshold; return min |S1|."""
        p = self.params
        c1, c2 = p.c1, p.c2
        threshold = 1e-9 * (abs(c1) + abs(c2))
        centre, lo, hi = phi_range(control, c1, c2, threshold, t=t, phi=phi, bound=bound)
        s_min, s_max = S1_range(c1, c2, centre, lo, hi)
        min_abs = 0.0 if s_min <= 0.0 <= s_max else min(abs(s_min), abs(s_max))
        if min_abs > threshold:
            return min_abs
        s1 = kinematics.S1(phi, c1, c2)
        change = np.flatnonzero(np.signbit(s1[:-1]) != np.signbit(s1[1:]))
        if change.size:
            i = int(change[0])
            t0 = t[i] if s1[i] == 0.0 else brentq(
                lambda s: float(self.S1(control.phi(s))), t[i], t[i + 1])
            what = "vanishes"
        else:  # touches zero (or nearly) at an extremum of phi, between the samples
            i = int(np.argmin(np.abs(s1)))
            t0 = t[i]
            # phi attains every value between its sampled extremes: a zero there is exact
            sampled = S1_range(c1, c2, *_attained(control, t, phi))
            exact = min_abs == 0.0 and (sampled[0] <= 0.0 <= sampled[1]
                                        or getattr(control, "exact_range", lambda: None)()
                                        is not None)
            what = "vanishes" if exact else "nearly vanishes"
        phi0 = float(control.phi(t0))
        raise SingularControlError(
            f"S1 = c1 cos(phi) + c2 {what} at t = {t0:.6g} (phi = {phi0:.6g}, "
            f"c1 = {c1:g}, c2 = {c2:g}; phi ranges over [{centre + lo:.6g}, {centre + hi:.6g}], "
            f"min |S1| = {min_abs:.3g}): the two knife edges cannot both hold there"
        )


def _ddphi_bound(control: Control) -> float | None:
    """K with |phi''| <= K everywhere (None: the control does not know one)."""
    bound = getattr(control, "ddphi_bound", None)
    return bound() if bound is not None else None


def _offsets(control: Control, t: np.ndarray, phi: np.ndarray) -> tuple[float, np.ndarray]:
    """(centre, phi - centre): the centre is the control's mean angle (0 if it has none)."""
    centre = float(getattr(control, "centre", 0.0))
    return centre, np.asarray(phi, dtype=float) - centre


def S1_range(c1: float, c2: float, centre: float, lo: float, hi: float) -> tuple[float, float]:
    """Exact (min, max) of S1 = c1 cos(phi) + c2 over phi in [centre + lo, centre + hi].

    cos is monotone between consecutive multiples of pi, so the extremes are at the ends or at
    the multiples of pi inside.  The centre is reduced modulo 2 pi through its cosine and sine
    (exact argument reduction), so a large mean angle keeps its meaning.
    """
    if not hi - lo < 2.0 * math.pi or not math.isfinite(centre):  # (nan: unknown, take all)
        return c2 - abs(c1), c2 + abs(c1)
    gamma = math.atan2(math.sin(centre), math.cos(centre))
    a, b = gamma + lo, gamma + hi
    points = [a, b] + [k * math.pi for k in range(math.ceil(a / math.pi),
                                                  math.floor(b / math.pi) + 1)]
    values = [c1 * math.cos(x) + c2 for x in points]
    return min(values), max(values)


def phi_range(control: Control, c1: float, c2: float, threshold: float, *, t: np.ndarray,
              phi: np.ndarray, bound: float | None) -> tuple[float, float, float]:
    """(centre, lo, hi): phi over a period lies in [centre + lo, centre + hi].

    Harmonic: exactly [beta - |alpha|, beta + |alpha|].  Fourier (with |phi''| <= K): on a panel
    of length h, phi exceeds the larger end value by at most K h^2 / 8, so the samples widened
    by that bound enclose the range rigorously; while the enclosure leaves open whether |S1|
    gets below ``threshold`` (the samples say no, the enclosure maybe), the panels that can
    hold the extremes are halved.  Other controls: the sampled range (not rigorous).
    """
    exact = getattr(control, "exact_range", None)
    if exact is not None and exact() is not None:
        return exact()
    if not isinstance(control, PeriodicControl) and getattr(control, "phi_bounds", None):
        bounds = control.phi_bounds()  # not periodic: one span of samples decides nothing
        if bounds is not None:
            centre = float(getattr(control, "centre", 0.0))
            return centre, bounds[0] - centre, bounds[1] - centre
    centre, off = _offsets(control, t, phi)
    if bound is None:
        return centre, float(off.min()), float(off.max())

    def undecided(lo_in, hi_in, lo_out, hi_out):
        inner = S1_range(c1, c2, centre, lo_in, hi_in)
        outer = S1_range(c1, c2, centre, lo_out, hi_out)
        inner_min = 0.0 if inner[0] <= 0 <= inner[1] else min(map(abs, inner))
        outer_min = 0.0 if outer[0] <= 0 <= outer[1] else min(map(abs, outer))
        return inner_min > threshold >= outer_min

    # panels as (left, right, phi(left) - centre, phi(right) - centre)
    left, right, f_left, f_right = t[:-1], t[1:], off[:-1], off[1:]
    lo_in, hi_in = float(off.min()), float(off.max())
    for _ in range(_MAX_REFINE):
        if left.size > _MAX_PANELS:
            break
        slack = bound * (right - left) ** 2 / 8.0
        upper = np.maximum(f_left, f_right) + slack
        lower = np.minimum(f_left, f_right) - slack
        hi_out, lo_out = float(upper.max()), float(lower.min())
        if not undecided(lo_in, hi_in, lo_out, hi_out):
            break  # decided: the enclosure gives the same verdict as the attained values
        keep = (upper > hi_in) | (lower < lo_in)  # only these panels can hold the extremes
        left, right, f_left, f_right = left[keep], right[keep], f_left[keep], f_right[keep]
        middle = 0.5 * (left + right)
        f_middle = _offsets(control, middle, control.phi(middle))[1]
        hi_in = max(hi_in, float(f_middle.max()))
        lo_in = min(lo_in, float(f_middle.min()))
        left, right = np.concatenate([left, middle]), np.concatenate([middle, right])
        f_left, f_right = np.concatenate([f_left, f_middle]), np.concatenate([f_middle, f_right])
    # decided, or still undecided after the refinement budget: the enclosure is returned either
    # way (undecided means |S1| may get below the threshold: refused, conservatively)
    return centre, lo_out, hi_out


def _attained(control: Control, t: np.ndarray, phi: np.ndarray) -> tuple[float, float, float]:
    """(centre, lo, hi) of the sampled values of phi (attained, so inside the true range)."""
    centre, off = _offsets(control, t, phi)
    return centre, float(off.min()), float(off.max())


def _extreme_values(params) -> str:
    """The parameters of extreme magnitude (outside [1e-100, 1e100]), or all of them."""
    values = params.as_dict()
    extreme = {k: v for k, v in values.items() if v != 0 and not 1e-100 <= abs(v) <= 1e100}
    return ", ".join(f"{k}={v!r}" for k, v in (extreme or values).items())
