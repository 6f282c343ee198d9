"""``rollerracer analyze``: JSON with all keys for every preset, a table, one-line errors.

The numbers are checked against the library (the CLI must add no physics) and, for the speed
gain per period, against a direct run of simulate() at rtol 1e-12 (three periods).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from cli_helpers import run

import rollerracer as rr
from rollerracer.analysis import analyze
from rollerracer.analysis.summary import RESULT_KEYS
from rollerracer.cli import COMMANDS


def test_analyze_is_registered():
    assert "analyze" in COMMANDS


@pytest.mark.parametrize("name", rr.preset_names())
def test_json_has_every_key_and_matches_the_library(capsys, name):
    code, out, err = run(capsys, "analyze", "--preset", name, "--json")
    assert code == 0, err
    data = json.loads(out)
    assert set(RESULT_KEYS) | {"preset", "provenance", "units"} == set(data)
    assert data["provenance"] == f"preset {name}"
    assert data["preset"] == name
    p = rr.preset(name)
    expected = analyze(p.scenario).to_dict()
    # the units of the scenario's system: SI for the physical toy, "1" for the paper's
    assert data["unit_system"] == p.scenario.units
    assert data["units"]["v1_mean"] == ("m/s" if p.scenario.units == "SI" else "1")
    for key in RESULT_KEYS:
        if isinstance(expected[key], float):
            assert data[key] == pytest.approx(expected[key], rel=1e-12, abs=1e-15)
        elif key in ("turn_times", "reversal_times") and expected[key] is not None:
            assert data[key] == pytest.approx(expected[key], rel=1e-12)
        else:
            assert data[key] == expected[key]


def test_json_speed_gain_agrees_with_a_direct_run(capsys):
    code, out, _ = run(capsys, "analyze", "--preset", "fig5", "--json")
    data = json.loads(out)
    p = rr.preset("fig5")
    T = data["period"]
    sim = rr.simulate(p.params, p.control, 3 * T, t_eval=np.arange(4) * T, rtol=1e-12,
                      atol=1e-13)
    np.testing.assert_allclose(np.diff(sim.v1), data["speed_gain_per_period"], rtol=1e-8)


def test_set_and_t_end_reach_the_analysis(capsys):
    code, out, _ = run(capsys, "analyze", "--preset", "fig6", "--t-end", "1200", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["t_end"] == 1200.0
    assert len(data["turn_times"]) == 2 and max(data["turn_times"]) < 1200
    code, out, _ = run(capsys, "analyze", "--preset", "fig5", "--set", "k1=0.1",
                       "--set", "b1=1", "--json")
    assert code == 0
    assert json.loads(out)["regime"] == "viscous"


def test_table_output(capsys):
    code, out, _ = run(capsys, "analyze", "--preset", "fig10a")
    assert code == 0
    assert "preset: fig10a" in out
    lines = {line.split()[0]: line for line in out.splitlines()[1:]}
    assert "viscous" in lines["regime"]
    assert "straight drift" in lines["circle_radius"]
    assert "speed_gain_per_period" not in lines
    code, out, _ = run(capsys, "analyze", "--preset", "fig5")
    assert code == 0 and "turn_times" in out and "oscillating" in out


def test_errors_are_one_line(capsys):
    code, _, err = run(capsys, "analyze", "--preset", "fig5", "--set", "c2=-2")
    assert code == 2
    assert len(err.splitlines()) == 1 and err.startswith("rollerracer: error: ")
    assert "S1" in err
    code, _, err = run(capsys, "analyze", "--preset", "nope")
    assert code == 2 and "nope" in err and "Traceback" not in err


def test_json_echoes_a_changed_problem(capsys):
    code, out, _ = run(capsys, "analyze", "--preset", "fig10a", "--set", "alpha=0.5",
                       "--set", "k1=0.2", "--set", "psi_0=0.1", "--json")  # fmt: skip
    assert code == 0
    data = json.loads(out)
    assert data["provenance"] == "custom, from fig10a with k1=0.2, alpha=0.5, psi_0=0.1"
    assert data["params"]["k1"] == 0.2 and data["control"]["alpha"] == 0.5
    assert data["initial"]["psi_0"] == 0.1


def test_table_explains_phase_0_frames_and_loops(capsys):
    code, out, _ = run(capsys, "analyze", "--preset", "fig10a")
    lines = {line.split()[0]: line for line in out.splitlines()[1:]}
    assert "phase 0 (t = nT)" in lines["v1_periodic_at_phase0"]
    assert "body frame" in lines["translation_per_period"]
    assert "fixed frame" in lines["drift_per_period"]
    assert lines["motion"].split()[1] == "directed:"
    code, out, _ = run(capsys, "analyze", "--preset", "fig8")
    lines = {line.split()[0]: line for line in out.splitlines()[1:]}
    assert lines["turn_times"].split()[1] == "none"
    assert "bounded" in lines["motion"] and "loops, not turns" in lines["motion"]
    assert "the speed grows" in lines["k"]
