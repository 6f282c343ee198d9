"""Slip onset: the first time |lambda_i| > mu N_i, against a brute-force scan."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rollerracer import InvalidParameterError
from rollerracer.analysis.slip import (
    attractor_mu_needed,
    contact_forces,
    slip_onset,
    slip_onset_in_trajectory,
    slip_report,
)
from rollerracer.model import Model
from rollerracer.presets import preset
from rollerracer.simulation import simulate


def _fine_first_exceedance(problem, t_end, mu, loads, rolling=False, samples=400_001):
    """Brute force: the first fine sample where a pair exceeds mu N, and the pair."""
    traj = simulate(
        problem.params, problem.control, t_end, **problem.initial, samples=samples,
        rtol=1e-12, atol=1e-14,
    )  # fmt: skip
    model = Model(traj.params)
    forces = contact_forces(
        model, traj.phi, traj.dphi, problem.control.ddphi(traj.t), traj.v1,
        include_rolling_friction=rolling,
    )  # fmt: skip
    firsts = []
    for pair, (force, load) in enumerate(zip(forces, loads, strict=True), start=1):
        above = np.flatnonzero(force > mu * load)
        if above.size:
            firsts.append((int(above[0]), pair))
    k, pair = min(firsts)
    return traj.t, k, pair


@pytest.mark.parametrize(
    ("name", "t_end", "loads", "rolling"),
    [
        ("fig10c", 12.0, (15.0, 15.0), False),
        ("fig10c", 12.0, (15.0, 15.0), True),
        ("fig10c", 12.0, (40.0, 10.0), False),
        ("fig5", 75.0, (15.0, 15.0), False),
    ],
)
def test_onset_matches_a_brute_force_scan(name, t_end, loads, rolling):
    problem = preset(name)
    onset = slip_onset(
        problem.params, problem.control, t_end, 0.5, loads, include_rolling_friction=rolling,
        rtol=1e-12, atol=1e-14, **problem.initial,
    )  # fmt: skip
    assert onset is not None
    t, k, pair = _fine_first_exceedance(problem, t_end, 0.5, loads, rolling)
    assert onset.pair == pair
    assert k > 0
    assert t[k - 1] - 1e-9 <= onset.t <= t[k] + 1e-9
    assert math.isclose(onset.force, onset.limit, rel_tol=1e-7)
    assert onset.limit == 0.5 * loads[pair - 1]


def test_onset_precedes_the_first_coarse_sample_beyond_the_limit():
    problem = preset("fig10c")
    coarse = simulate(problem.params, problem.control, 12.0, **problem.initial, samples=61)
    onset = slip_onset_in_trajectory(coarse, 0.5, (15.0, 15.0))
    assert onset is not None and onset.pair == 1
    j = int(np.flatnonzero(np.abs(coarse.lambda1) > 7.5)[0])
    assert coarse.t[j - 1] < onset.t < coarse.t[j]
    # and the refinement finds the same time as a dense run
    dense = slip_onset(problem.params, problem.control, 12.0, 0.5, (15.0, 15.0))
    assert math.isclose(onset.t, dense.t, rel_tol=0, abs_tol=1e-7)
    # linear interpolation between the samples lies in the same interval but is cruder
    linear = slip_onset_in_trajectory(coarse, 0.5, (15.0, 15.0), refine=False)
    assert coarse.t[j - 1] < linear.t < coarse.t[j]


def test_rolling_friction_slips_no_later():
    problem = preset("fig10c")
    lateral = slip_onset(problem.params, problem.control, 12.0, 0.5, (15.0, 15.0))
    total = slip_onset(
        problem.params, problem.control, 12.0, 0.5, (15.0, 15.0), include_rolling_friction=True
    )
    assert total.t < lateral.t  # k > 0 here, so the viscous part adds to the force
    assert math.hypot(total.lambda1, 2 * problem.params.k1 * total.v1) == pytest.approx(7.5)


def test_rolling_friction_changes_nothing_without_friction():
    problem = preset("fig5")
    a = slip_onset(problem.params, problem.control, 75.0, 0.5, (15.0, 15.0))
    b = slip_onset(
        problem.params, problem.control, 75.0, 0.5, (15.0, 15.0), include_rolling_friction=True
    )
    assert a.t == b.t and a.pair == b.pair


@pytest.mark.parametrize("name", ["fig3", "fig9", "fig10c"])
def test_no_slip_when_mu_n_is_huge(name):
    problem = preset(name)
    assert slip_onset(problem.params, problem.control, 30.0, 1.0, (1e9, 1e9)) is None


def test_a_tiny_load_slips_at_once():
    problem = preset("fig10c")  # lambda1(0) = -0.61, not zero
    onset = slip_onset(problem.params, problem.control, 5.0, 0.5, (1e-6, 1e9))
    assert onset.t == 0.0 and onset.pair == 1 and onset.limit == 0.5e-6


def test_fig3_slips_on_a_long_run_only():
    problem = preset("fig3")
    assert slip_onset(problem.params, problem.control, 50.0, 0.5, (15, 15)) is None
    onset = slip_onset(problem.params, problem.control, 200.0, 0.5, (15, 15))
    assert onset is not None and 50.0 < onset.t < 200.0


@pytest.mark.parametrize(
    ("mu", "loads", "fragment"),
    [
        (0.0, (1.0, 1.0), "mu must be a finite number > 0, got 0.0"),
        (-0.5, (1.0, 1.0), "got -0.5"),
        (float("nan"), (1.0, 1.0), "got nan"),
        (float("inf"), (1.0, 1.0), "got inf"),
        ("x", (1.0, 1.0), "got 'x'"),
        (0.5, (-1.0, 1.0), "N1 must be a finite number > 0"),
        (0.5, (1.0, -2.0), "got -2.0"),
        (0.5, (0.0, 1.0), "N1 must be a finite number > 0"),
        (0.5, (1.0, -0.0), "got -0.0"),
        (0.5, (1.0, float("nan")), "N2"),
        (0.5, (1.0,), "two numbers"),
        (0.5, (1.0, 2.0, 3.0), "got 3"),
        (0.5, 15.0, "two numbers"),
    ],
)
def test_bad_input(mu, loads, fragment):
    problem = preset("fig3")
    with pytest.raises(InvalidParameterError) as info:
        slip_onset(problem.params, problem.control, 1.0, mu, loads)
    assert fragment in str(info.value)
    traj = simulate(problem.params, problem.control, 1.0, samples=11)
    with pytest.raises(InvalidParameterError):
        slip_onset_in_trajectory(traj, mu, loads)


def test_as_dict_is_json_ready():
    import json

    problem = preset("fig10c")
    onset = slip_onset(problem.params, problem.control, 12.0, 0.5, (15.0, 15.0))
    data = json.loads(json.dumps(onset.as_dict()))
    assert data["pair"] == 1 and data["normal_loads"] == [15.0, 15.0]


@pytest.mark.parametrize("name", ["fig3", "fig9", "fig10c"])
def test_mu_needed_is_the_threshold_of_the_onset(name):
    """Just above mu_needed the run does not slip; just below it does (same samples)."""
    problem = preset(name)
    t_end, loads = 40.0, (15.0, 12.0)
    report = slip_report(problem.params, problem.control, t_end, 0.5, loads, **problem.initial)
    assert report.margin == pytest.approx(report.mu_needed / 0.5, rel=1e-15)
    assert (report.onset is None) == (report.margin <= 1.0)
    above = slip_report(problem.params, problem.control, t_end, report.mu_needed * 1.0001,
                        loads, **problem.initial)  # fmt: skip
    below = slip_report(problem.params, problem.control, t_end, report.mu_needed * 0.9999,
                        loads, **problem.initial)  # fmt: skip
    assert above.onset is None and above.margin < 1.0
    assert below.onset is not None and below.margin > 1.0
    assert below.onset.t <= report.margin_time


@pytest.mark.parametrize(("name", "rolling"), [("fig9", False), ("fig10c", False),
                                                ("fig10c", True)])
def test_attractor_mu_against_a_late_period_of_a_direct_run(name, rolling):
    """mu on the attractor from one period of Q equals the largest F_i/N_i over a period
    of a direct run long after the transient (mu^80 < 1e-24), sampled densely."""
    problem = preset(name)
    loads = (15.0, 9.0)
    T = problem.control.period
    t = np.linspace(80 * T, 81 * T, 40_001)
    late = simulate(problem.params, problem.control, t[-1], t_eval=t, rtol=1e-12, atol=1e-13)
    forces = contact_forces(Model(late.params), late.phi, late.dphi,
                            problem.control.ddphi(late.t), late.v1,
                            include_rolling_friction=rolling)  # fmt: skip
    direct = max(forces[0].max() / loads[0], forces[1].max() / loads[1])
    mu = attractor_mu_needed(problem.params, problem.control, loads,
                             include_rolling_friction=rolling)  # fmt: skip
    # the dense samples miss the true maximum by O(h^2): the refined value is not below
    assert direct <= mu * (1 + 1e-9)
    assert mu == pytest.approx(direct, rel=1e-7)


def test_no_mu_suffices_for_ever_without_friction():
    problem = preset("fig5")
    assert attractor_mu_needed(problem.params, problem.control, (15.0, 15.0)) is None
    report = slip_report(problem.params, problem.control, 20.0, 0.5, (15.0, 15.0))
    assert report.mu_needed_attractor is None
    json.dumps(report.as_dict(), allow_nan=False)


def test_a_horizon_beyond_the_sample_budget_is_refused_with_its_t_end():
    """256 samples a period over fig3's T = 2 pi to t_end = 1e6 is 4.07e7 samples, past
    simulate's 2e6: the message quotes t_end and the count, before anything is integrated."""
    problem = preset("fig3")
    with pytest.raises(InvalidParameterError) as info:
        slip_onset(problem.params, problem.control, 1e6, 0.5, (1.0, 1.0))
    message = str(info.value)
    assert "t_end = 1e+06" in message and "4.07e+07 samples" in message
    assert "more than simulate's 2000000" in message


def test_the_scenario_form_reads_its_floor():
    """slip_report(scenario) takes mu and the loads from the scenario's floor: the same report
    as the older call with those numbers (loads from gravity: the static split of the weight,
    computed by the skidding engine's normal_loads)."""
    from rollerracer.engines.skidding import normal_loads
    from rollerracer.friction import Coulomb

    toy = preset("toy")
    floor = Coulomb(0.3, gravity=9.81)
    scenario = toy.scenario.replace(floor=floor, t_end=8.0)
    loads = normal_loads(floor, toy.physical)
    new = slip_report(scenario)
    old = slip_report(toy.physical, toy.control, 8.0, 0.3, loads, **toy.initial)
    assert new.normal_loads == old.normal_loads == loads
    assert new.mu_needed == old.mu_needed and new.margin == old.margin
    assert slip_onset(scenario) == old.onset


def test_the_scenario_form_needs_a_floor_and_nothing_beside_it():
    scenario = preset("fig3").scenario
    with pytest.raises(InvalidParameterError, match="needs a floor"):
        slip_report(scenario)
    with pytest.raises(InvalidParameterError, match="got also mu"):
        slip_report(scenario, mu=0.5)
