"""Feedback: decisions at the chosen instants, recorded; the realised schedule replays the run."""

from __future__ import annotations

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.controls import Feedback, Harmonic, Hold, Schedule
from rollerracer.scenario import Scenario

GAIT = Harmonic(alpha=1 / 3, Omega=1.0, beta=np.pi / 2)


def _scenario(control, t_end=60.0):
    return Scenario(vehicle=rr.preset("fig9").params, control=control, t_end=t_end)


def test_a_policy_that_keeps_the_gait_is_the_plain_run():
    seen = []

    def keep(m):
        seen.append(m.t)
        return None

    fb = _scenario(Feedback(keep, GAIT))
    plain = rr.simulate(_scenario(GAIT), engine="ode", rtol=1e-11, atol=1e-12)
    run = rr.simulate(fb, engine="ode", rtol=1e-11, atol=1e-12)
    assert seen == pytest.approx([2 * np.pi * k for k in range(1, 10)])  # once a period
    assert run.info["decisions"] == 9
    decisions = [e for e in run.events if e.kind == "decision"]
    assert [e.t for e in decisions] == pytest.approx(seen) and decisions[0].detail["kept"]
    assert np.allclose(run.v1, plain.v1, atol=1e-8) and np.allclose(run.x, plain.x, atol=1e-7)


def test_the_realised_schedule_replays_the_feedback_run():
    """A bang-bang speed governor: hold the hinge above a speed, walk below it. The run with
    the policy and one run of its realised schedule (no policy, one integration) agree."""
    walk, rest = GAIT, Hold(np.pi / 2, period=2 * np.pi)

    def governor(m):
        return rest if m.v1 > 0.5 else walk

    run = rr.simulate(_scenario(Feedback(governor, walk, every=2.0), t_end=40.0),
                      engine="ode", rtol=1e-10, atol=1e-12, samples=401)  # fmt: skip
    realised = run.control
    assert isinstance(realised, Schedule) and len(realised.segments) > 2
    replay = rr.simulate(_scenario(realised, t_end=40.0), engine="ode", rtol=1e-10,
                         atol=1e-12, samples=401)  # fmt: skip
    # the replay integrates straight through the blends' C2 joins (the third derivative of phi
    # jumps there), the feedback run restarts at each decision: they agree to the solver's
    # error at such a kink
    assert np.allclose(run.v1, replay.v1, atol=2e-6)
    assert np.allclose(run.x, replay.x, atol=2e-5) and np.allclose(run.y, replay.y, atol=2e-5)
    # each segment after the first is the governor's rule applied to the speed measured at
    # its start (decisions every 2 time units; a decision that keeps the gait adds none)
    for segment, start in zip(realised.segments[1:], realised.starts[1:], strict=True):
        v1 = run.v1[np.argmin(np.abs(run.t - start))]
        assert segment.control == (rest if v1 > 0.5 else walk)
        assert start % 2.0 == pytest.approx(0.0, abs=1e-9)


def test_a_bad_choice_and_the_decision_budget():
    with pytest.raises(rr.InvalidParameterError, match="must return an angle control"):
        rr.simulate(_scenario(Feedback(lambda m: 3.0, GAIT)))
    with pytest.raises(rr.BudgetError, match="max_decisions = 3"):
        rr.simulate(_scenario(Feedback(lambda m: None, GAIT, max_decisions=3)))


def test_a_torque_policy_and_its_realised_torque_schedule():
    """The hinge driven by a torque the policy picks: the realised TorqueSchedule replays it
    (the torque jumps at a change, so the replay's solver steps across a kink in phi'')."""
    from rollerracer.controls import HarmonicTorque, TorqueSchedule

    base = rr.preset("torque_fig9").scenario.with_overrides({"t_end": 30.0})
    strong = base.control
    weak = HarmonicTorque(amplitude=0.5 * strong.amplitude, Omega=strong.Omega, bias=strong.bias)

    def throttle(m):
        return weak if m.v1 > 0.02 else strong  # the plain run reaches 0.026 by t = 30

    options = {"engine": "torque", "rtol": 1e-10, "atol": 1e-12, "samples": 301}
    run = rr.simulate(base.replace(control=Feedback(throttle, strong)), **options)
    realised = run.control
    assert isinstance(realised, TorqueSchedule) and len(realised.segments) >= 2
    replay = rr.simulate(base.replace(control=realised), **options)
    assert np.allclose(run.v1, replay.v1, atol=1e-6)
    assert np.allclose(run.phi, replay.phi, atol=1e-6)
    assert np.allclose(run.x, replay.x, atol=1e-5)
    assert Scenario.loads(base.replace(control=realised).dumps()).control == realised
    with pytest.raises(rr.InvalidParameterError, match="must return a torque control"):
        rr.simulate(base.replace(control=Feedback(lambda m: GAIT, strong)), **options)
