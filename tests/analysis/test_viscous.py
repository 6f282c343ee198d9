"""Section 4: Phi, Psi, the Floquet multiplier, the periodic solution Q and Proposition 2.

Reference values come from independent routes computed here: adaptive quadrature
(scipy.integrate.quad) of Phi and Psi P for the multiplier and (4.1), and direct
integrations with simulate() at rtol 1e-12.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

import rollerracer as rr
from rollerracer.analysis.viscous import Phi, Psi, viscous
from rollerracer.errors import InvalidParameterError
from rollerracer.model import Model


@pytest.fixture(scope="module", params=["fig9", "fig10a", "fig10c"])
def case(request):
    p = rr.preset(request.param)
    model = Model(p.params)
    return p, model, viscous(model, p.control)


def _int_phi(model, control, t):
    return quad(lambda s: float(Phi(model, control, s)), 0.0, t, epsabs=1e-14, epsrel=1e-13,
                limit=200)[0]


def test_multiplier_is_exp_of_minus_int_Phi(case):
    p, model, va = case
    integral = _int_phi(model, p.control, va.period)
    assert integral > 0
    assert va.integral_Phi == pytest.approx(integral, rel=1e-11)
    assert va.floquet_multiplier == pytest.approx(math.exp(-integral), rel=1e-11)
    assert va.floquet_multiplier < 1 < va.P_T  # the paper's P(T) > 1 is 1/multiplier


def test_int_Phi_equals_int_C(case):
    """int_0^T A = 0, so int Phi = int C (the paper's argument for P(T) > 1)."""
    p, model, va = case
    c = p.control
    int_C = quad(lambda s: float(model.coefficients(c.phi(s), c.dphi(s), c.ddphi(s)).C),
                 0.0, va.period, epsabs=1e-14, epsrel=1e-13)[0]
    assert va.integral_Phi == pytest.approx(int_C, rel=1e-11)


def test_Q_is_the_derived_formula_and_the_printed_one_is_not_periodic(case):
    """Q = (1/P)[(1/(P(T)-1)) int_0^T Psi P + int_0^t Psi P], P = exp(int Phi), by quadrature."""
    p, model, va = case
    c, T = p.control, va.period

    def P(t):
        return math.exp(_int_phi(model, c, t))

    def int_psi_P(t):
        return quad(lambda s: float(Psi(model, c, s)) * P(s), 0.0, t, epsabs=1e-13,
                    epsrel=1e-11, limit=200)[0]

    IT, PT = int_psi_P(T), P(T)
    for t in (0.0, 0.3 * T, 0.77 * T):
        derived = (IT / (PT - 1) + int_psi_P(t)) / P(t)
        assert va.Q(t) == pytest.approx(derived, rel=1e-9, abs=1e-12)
    printed_Q0 = IT / (PT - 1)
    printed_QT = (IT / (PT - 1) - IT) / PT
    assert abs(printed_QT - printed_Q0) > 1e-3 * abs(printed_Q0)


def test_Q_solves_the_equation_and_is_periodic(case):
    p, model, va = case
    T = va.period
    assert va.Q(T) == pytest.approx(va.Q(0.0), rel=1e-12)
    s = np.linspace(0.0, T, 11)
    dQ = va.Q_series.deriv()(s)
    rhs = -Phi(model, p.control, s) * va.Q(s) + Psi(model, p.control, s)
    np.testing.assert_allclose(dQ, rhs, atol=1e-10 * max(1.0, np.max(np.abs(rhs))))


@pytest.mark.parametrize("name, periods", [("fig10a", 45), ("fig10c", 55)])
def test_proposition_2_two_starts_end_on_Q(name, periods):
    """Runs from v1_0 = 0 and v1_0 = 3 both end on Q to 1e-8 (multiplier^periods << 1e-8)."""
    p = rr.preset(name)
    va = viscous(Model(p.params), p.control)
    T = va.period
    assert va.floquet_multiplier**periods * 5 < 1e-12
    s = np.linspace(0.0, T, 9)
    t = (periods - 1) * T + s
    for v1_0 in (0.0, 3.0):
        run = rr.simulate(p.params, p.control, t[-1], t_eval=t, v1_0=v1_0, rtol=1e-12,
                          atol=1e-13)
        np.testing.assert_allclose(run.v1, va.Q(t), rtol=1e-8, atol=1e-10)


def test_convergence_time_against_a_direct_run():
    p = rr.preset("fig10a")
    va = viscous(Model(p.params), p.control)
    tol = 1e-6
    t_conv = va.convergence_time(2.0, tol)
    t = np.linspace(max(0.0, t_conv - 2 * va.period), t_conv + 2 * va.period, 801)
    run = rr.simulate(p.params, p.control, t[-1], t_eval=t, v1_0=2.0, rtol=1e-12, atol=1e-14)
    gap = np.abs(run.v1 - va.Q(t))
    assert np.all(gap[t > t_conv + 1e-3] <= tol * (1 + 1e-4))
    assert np.max(gap[(t < t_conv) & (t > t_conv - 0.5)]) > tol * (1 - 1e-2)
    assert va.convergence_time(va.v1_periodic_at_phase0, tol) == 0.0
    # the deviation formula (v1_0 - Q0) E(t) itself
    np.testing.assert_allclose(run.v1 - va.Q(t), va.deviation(t, 2.0), atol=1e-11)


def test_attractor_statistics_against_a_late_run():
    p = rr.preset("fig9")
    va = viscous(Model(p.params), p.control)
    T = va.period
    n = 120  # 0.75^120 ~ 1e-15
    s = np.linspace(0.0, T, 4000, endpoint=False)
    run = rr.simulate(p.params, p.control, n * T + T, t_eval=n * T + s, rtol=1e-12, atol=1e-13)
    assert va.v1_periodic_at_phase0 == pytest.approx(run.v1[0], rel=1e-8)
    assert va.v1_mean == pytest.approx(np.mean(run.v1), rel=1e-8)
    assert va.v1_min == pytest.approx(np.min(run.v1), rel=1e-6)
    assert va.v1_max == pytest.approx(np.max(run.v1), rel=1e-6)
    assert va.v1_min <= np.min(run.v1) + 1e-12 and va.v1_max >= np.max(run.v1) - 1e-12


def test_no_friction_is_refused():
    p = rr.preset("fig3")
    with pytest.raises(InvalidParameterError, match="k1 > 0 or k2 > 0"):
        viscous(Model(p.params), p.control)


def test_bad_tolerance_is_refused():
    p = rr.preset("fig9")
    with pytest.raises(InvalidParameterError, match="tol"):
        viscous(p.params, p.control).convergence_time(0.0, 0.0)
