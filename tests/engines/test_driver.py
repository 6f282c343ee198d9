"""One step loop, one budget policy: the estimates against the work done, the refusals."""

from __future__ import annotations

import math

import pytest

import rollerracer as rr
from rollerracer.engines import ODE, Skidding, Torque
from rollerracer.engines.driver import PROJECT_AFTER, SAMPLES_PER_UNIT, StepBudget
from rollerracer.errors import BudgetError
from rollerracer.friction import Coulomb
from rollerracer.presets import hinge_preset_names, preset, preset_names

FLOOR = Coulomb(0.3, gravity=9.81)


def _ratio(traj: rr.Trajectory) -> float:
    """The budget's estimate over the work actually done, both as the engine reports them."""
    stats = traj.stats
    done = stats["work"] if stats["estimate_of"] == "work" else stats["steps"]
    return stats["estimate"] / done


@pytest.mark.parametrize("name", [*preset_names(), *hinge_preset_names()])
def test_the_budget_estimate_is_within_a_factor_10_of_the_work(name):
    """Every preset with the engine ``auto`` picks (ode, periodic or torque) over its span."""
    p = preset(name)
    traj = rr.simulate(p.simulation_params, p.control, p.t_end, p.state, samples=201)
    assert 0.1 <= _ratio(traj) <= 10, dict(traj.stats)
    assert traj.stats["budget"]  # the budget that applied is recorded


def test_the_skidding_estimate_is_within_a_factor_10_of_the_work():
    """toy on a Coulomb floor mu = 0.3, past its slip onset (t = 20.8 s): steps and switches."""
    p = preset("toy")
    traj = rr.simulate(p.physical, p.control, 25.0, p.state, friction=FLOOR, samples=201)
    assert traj.engine == "skidding" and traj.stats["switches"] > 0
    assert 0.1 <= _ratio(traj) <= 10, dict(traj.stats)


def test_a_run_estimated_over_its_budget_is_refused_before_it_starts():
    with pytest.raises(BudgetError, match=r"needs about .* max_steps=10") as info:
        StepBudget(10, 5.0, estimate=11.0)
    assert info.value.option == "max_steps"
    # the output samples count too: SAMPLES_PER_UNIT samples weigh as one step
    StepBudget(10, 5.0, estimate=5.0, samples=5 * SAMPLES_PER_UNIT)
    with pytest.raises(BudgetError, match="output samples"):
        StepBudget(10, 5.0, estimate=5.0, samples=5 * SAMPLES_PER_UNIT + 1)


def test_switches_and_steps_share_one_budget():
    budget = StepBudget(5, 1.0, estimate=1.0)
    budget.steps = 3
    budget.switch(0.5)
    with pytest.raises(BudgetError, match=r"3 steps and 2 mode switches.*max_steps=5") as info:
        budget.switch(0.6)
    assert info.value.option == "max_steps"


def test_a_run_projecting_beyond_its_budget_stops():
    budget = StepBudget(10 * PROJECT_AFTER, 100.0, estimate=1.0)
    budget.steps = PROJECT_AFTER
    budget.check(50.0)  # 2 x PROJECT_AFTER projected: within the budget
    with pytest.raises(BudgetError, match="projects"):
        budget.check(1.0)  # 100 x PROJECT_AFTER projected, more than twice the budget


def test_a_long_torque_run_is_refused_up_front():
    """torque_fig9 to t = 1e6: 1.6e5 periods of tau = 0.5 sin t, millions of steps."""
    p = preset("torque_fig9")
    with pytest.raises(BudgetError, match=r"159155 periods|1\.59e\+05 periods") as info:
        rr.simulate(p.simulation_params, p.control, 1e6, p.state)
    assert info.value.option == "max_steps" and "max_steps=50000" in str(info.value)


def test_many_samples_count_in_the_ode_budget():
    """2e6 output samples on fig3 weigh as 2e6 / SAMPLES_PER_UNIT steps: refused."""
    p = preset("fig3")
    with pytest.raises(BudgetError, match="2000000 output samples") as info:
        rr.simulate(p.params, p.control, p.t_end, p.state, engine="ode", samples=2_000_000)
    assert info.value.option == "max_steps"


def test_the_periodic_engine_admits_a_long_fig5_run_by_default():
    """fig5 to t = 1e6 (1.6e5 periods): steepest descent does nearly every period at a cost
    independent of the speed, so the default max_work admits it."""
    p = preset("fig5")
    traj = rr.simulate(p.params, p.control, 1e6, p.state, engine="periodic", samples=11)
    assert traj.stats["periods"] == math.ceil(1e6 / p.control.period)
    assert traj.info["steepest_descent_periods"] > 0.9 * traj.stats["periods"]
    assert 0.1 <= _ratio(traj) <= 10


def test_engines_with_a_step_budget_take_max_steps():
    for engine in (ODE, Torque, Skidding):
        assert "max_steps" in engine.option_names()
        with pytest.raises(rr.InvalidParameterError, match="max_steps must be an integer"):
            engine(max_steps=0)
