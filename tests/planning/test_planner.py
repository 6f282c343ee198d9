"""The planner: replays on the full model end at the target, inside the hinge's limits."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.cli import main
from rollerracer.errors import PlanError
from rollerracer.friction import Coulomb
from rollerracer.planning.planner import Limits, Target, plan

BODY = 0.6  # c1 + c2 of toy and toy_rolling (m)


@pytest.fixture(scope="module")
def rolling():
    return rr.preset("toy_rolling").scenario


def _random_target(seed: int, reach: float) -> Target:
    rng = np.random.default_rng(seed)
    r, a = BODY * rng.uniform(1.0, reach), rng.uniform(-math.pi, math.pi)
    return Target(r * math.cos(a), r * math.sin(a))


def _check_limits(result, limits: Limits) -> None:
    """The hinge inside its limits, on the replay's samples and on an independent fine grid
    of the schedule itself (10 000 points a period)."""
    run = result.run
    assert np.max(np.abs(run["phi"])) <= limits.phi_max + 1e-12
    assert np.max(np.abs(run["dphi"])) <= limits.dphi_max
    schedule = result.schedule
    t = np.linspace(0.0, result.scenario.t_end, int(1e4 * result.scenario.t_end) + 1)
    assert np.max(np.abs(schedule.phi(t))) <= limits.phi_max + 1e-12
    assert np.max(np.abs(schedule.dphi(t))) <= limits.dphi_max


def _end_error(result, target: Target) -> float:
    """Distance of the replay's last sample from the target, in body lengths (read off the
    trajectory, not the plan's own number)."""
    run = result.run
    return math.hypot(run["x"][-1] - target.x, run["y"][-1] - target.y) / BODY


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_random_targets_at_rest_are_reached(rolling, seed):
    target = _random_target(seed, 4.0)
    result = plan(rolling, target, rest=True)
    assert _end_error(result, target) <= 0.1
    assert abs(result.run["v1"][-1]) / BODY < 0.05
    _check_limits(result, Limits())


def test_a_target_pose_with_a_heading_is_reached(rolling):
    target = Target(0.6, 1.2, math.radians(90.0))
    result = plan(rolling, target)
    assert _end_error(result, target) <= 0.1
    wrapped = (result.run["psi"][-1] - target.psi + math.pi) % (2 * math.pi) - math.pi
    assert abs(wrapped) <= math.radians(5.0)
    _check_limits(result, Limits())


def test_the_plan_replayed_from_its_file_ends_where_the_planner_ended(rolling, tmp_path):
    target = Target(1.5, -0.9)
    result = plan(rolling, target, rest=True)
    path = result.scenario.save(tmp_path / "plan.toml")
    again = rr.simulate(rr.Scenario.load(path), samples=len(result.run["t"]))
    for name in ("x", "y", "psi", "v1"):
        assert again[name][-1] == pytest.approx(result.run[name][-1], abs=1e-12)


@pytest.mark.slow
def test_tighter_limits_are_kept(rolling):
    limits = Limits(phi_max=0.5, dphi_max=2.0)
    target = Target(1.8, 0.6)
    result = plan(rolling, target, rest=True, limits=limits)
    assert _end_error(result, target) <= 0.1
    _check_limits(result, limits)


@pytest.mark.slow
def test_a_torque_limit_is_kept_or_refused_with_the_torque_that_would_do(rolling):
    """toy_rolling's gait needs about 1.8 N m at the hinge for this target; the planner lowers
    the amplitude for a 1.2 N m servo, and refuses 0.2 N m naming a limit it could meet."""
    target = Target(1.5, -0.9)
    result = plan(rolling, target, rest=True, limits=Limits(max_torque=1.2))
    assert np.max(np.abs(result.run["torque"])) <= 1.2
    assert _end_error(result, target) <= 0.1
    with pytest.raises(PlanError, match="--max-torque of") as info:
        plan(rolling, target, rest=True, limits=Limits(max_torque=0.2))
    needed = float(str(info.value).split("--max-torque of ")[1].split()[0])
    assert 0.2 < needed <= 1.2


def test_rest_without_friction_is_refused():
    with pytest.raises(PlanError, match="friction"):
        plan(rr.preset("toy").scenario, Target(1.0, 0.0), rest=True)


def test_a_floor_and_a_torque_hinge_are_refused(rolling):
    with pytest.raises(PlanError, match="floor"):
        plan(rolling.replace(floor=Coulomb(0.3, gravity=9.81)), Target(1.0, 0.0))
    servo = rr.preset("toy").scenario.replace(
        control=rr.controls.HarmonicTorque(amplitude=1.0, Omega=6.0))
    with pytest.raises(PlanError, match="prescribed"):
        plan(servo, Target(1.0, 0.0))
    with pytest.raises(PlanError, match="physical"):
        plan(rr.preset("fig3").scenario, Target(1.0, 0.0), limits=Limits(max_torque=1.0))


def test_cli_plan_writes_a_config_that_simulate_replays(tmp_path, capsys):
    out, csv = tmp_path / "plan.toml", tmp_path / "motor.csv"
    code = main(["plan", "--preset", "toy_rolling", "--to", "1.5,-0.9", "--rest", "--quiet",
                 "--out", str(out), "--csv", str(csv), "--rate", "20"])
    printed = capsys.readouterr().out
    assert code == 0 and "body lengths from the target" in printed
    scenario = rr.Scenario.load(out)
    assert scenario.control.kind == "schedule"
    run = rr.simulate(scenario, samples=3)
    assert math.hypot(run["x"][-1] - 1.5, run["y"][-1] + 0.9) / BODY <= 0.1
    rows = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert csv.read_text().splitlines()[0] == "t,phi,dphi,torque"
    np.testing.assert_allclose(rows[:, 1], scenario.control.phi(rows[:, 0]), atol=1e-12)
    assert rows[1, 0] == pytest.approx(0.05)


def test_cli_refusals_are_one_line_and_exit_2(tmp_path, capsys):
    code = main(["plan", "--preset", "toy", "--to", "1,0", "--rest",
                 "--out", str(tmp_path / "p.toml")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "toy_rolling" in err
    code = main(["plan", "--preset", "toy_rolling", "--to", "1,0,2,3",
                 "--out", str(tmp_path / "p.toml")])
    assert code == 2 and "2 or 3 finite numbers" in capsys.readouterr().err


@pytest.mark.slow
def test_nineteen_of_twenty_random_targets_within_ten_body_lengths_at_rest(rolling):
    """The issue's reach target: 20 seeded targets within 10 body lengths, at rest."""
    reached = 0
    for seed in range(100, 120):
        target = _random_target(seed, 10.0)
        try:
            result = plan(rolling, target, rest=True)
        except PlanError:
            continue
        _check_limits(result, Limits())
        if _end_error(result, target) <= 0.1 and abs(result.run["v1"][-1]) / BODY < 0.05:
            reached += 1
    assert reached >= 19
