"""The command line with chains (issue 19): ``--vehicle FILE`` and the chain presets for
``simulate``, ``plot`` and ``animate``, and their one-line refusals.

References: the library's own run of the same scenario (the CLI only parses and prints); the
vehicle file as written by the test.
"""

from __future__ import annotations

import numpy as np
import pytest
from cli_helpers import assert_one_line_error, run

import rollerracer as rr
from rollerracer.chain import Chain
from rollerracer.io import dumps_config, loads_config
from rollerracer.trajectory import csv_metadata, load_csv


@pytest.fixture
def vehicle(tmp_path):
    """toy as a chain, written as a vehicle file (its tables alone)."""
    toy = rr.preset("toy").scenario
    chain = Chain.from_physical(toy.vehicle, toy.control)
    path = tmp_path / "racer.toml"
    path.write_text(dumps_config(chain.as_dict()), encoding="utf-8")
    return path, chain


def test_simulate_a_vehicle_file_writes_the_run(capsys, tmp_path, vehicle):
    path, chain = vehicle
    out = tmp_path / "run.csv"
    code, stdout, _ = run(capsys, "simulate", "--vehicle", path, "--t-end", 2, "--samples",
                          21, "--out", out)
    assert code == 0 and f"to {out}" in stdout
    table, meta = load_csv(out), csv_metadata(out)
    assert Chain.from_mapping(loads_config(meta["vehicle"])) == chain
    assert meta["provenance"] == "custom (racer.toml)"
    scenario = rr.Scenario.loads(meta["scenario"])
    assert scenario.t_end == 2.0
    again = rr.simulate(scenario, samples=21)  # the library's run of the same problem
    for name in ("x", "y", "psi", "v1", "lambda2"):
        np.testing.assert_array_equal(table[name], again[name])


def test_simulate_a_chain_preset_prints_a_summary(capsys):
    code, stdout, _ = run(capsys, "simulate", "--preset", "trailer3", "--t-end", 2)
    assert code == 0
    assert "3 platforms, joints prescribed, passive" in stdout
    assert "free velocities: 1" in stdout and "energy_residual" in stdout
    final = rr.simulate(rr.preset("trailer3").scenario.replace(t_end=2.0), samples=2001)
    assert f"x={final['x'][-1]:.10g} m" in stdout


def test_simulate_the_preset_file_as_a_vehicle(capsys):
    # a chain preset's file is a whole scenario: --vehicle reads it too
    from importlib import resources

    path = resources.files("rollerracer").joinpath("presets", "chains", "snake3.toml")
    code, stdout, _ = run(capsys, "simulate", "--vehicle", str(path), "--t-end", 3)
    assert code == 0 and "(kinematic)" in stdout


@pytest.mark.parametrize("text, fragments", [
    ("[[platform]]\nmass = -1.0\ninertia = 0.1\nwheel = 0.0\ncom = 0.0\n",
     ("[[platform]] 1", "mass must be > 0, got -1.0")),
    ("[[platform]]\nmass = 1.0\n", ("missing key(s) 'inertia'",)),
    ("[[platform]\n", ("malformed TOML",)),
    ("[params]\nJ1 = 1.0\n", ("not a vehicle file",)),
    ("[[platform]]\nmass = 1.0\ninertia = 0.1\nwheel = 0.0\ncom = 0.0\nrear = 0.0\n",
     ("has rear = 0.0, but there is no platform behind the last",)),
])
def test_a_bad_vehicle_file_is_one_line(capsys, tmp_path, text, fragments):
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    for command in ("simulate", "plot"):
        code, _, err = run(capsys, command, "--vehicle", path, "--out",
                           tmp_path / ("o.csv" if command == "simulate" else "o.png"))
        assert_one_line_error(code, err, *fragments)


def test_refusals_of_a_chain_run(capsys, tmp_path, vehicle):
    path, _ = vehicle
    cases = [
        (("simulate", "--vehicle", path, "--mu", 0.3), ("no floor",)),
        (("simulate", "--vehicle", path, "--engine", "ode"), ("--engine ode",)),
        (("simulate", "--vehicle", path, "--max-periods", 10), ("--max-steps only",)),
        (("simulate", "--vehicle", path, "--config", path), ("not both",)),
        (("simulate", "--vehicle", path, "--set", "alpha=0.3"), ("unknown key(s) 'alpha'",)),
        (("simulate", "--vehicle", tmp_path / "none.toml"), ("cannot read",)),
        (("simulate", "--vehicle", path, "--out", tmp_path / "r.txt"), ("unknown file type",)),
        (("plot", "--vehicle", path, "--quantity", "v1", "--out", tmp_path / "p.png"),
         ("'v1' for a chain",)),
        (("plot", "--vehicle", path, "--t-start", 1, "--out", tmp_path / "p.png"),
         ("--t-start",)),
    ]
    for argv, fragments in cases:
        code, _, err = run(capsys, *argv)
        assert_one_line_error(code, err, *fragments)


def test_plot_a_chain(capsys, tmp_path):
    out = tmp_path / "chain.png"
    code, stdout, _ = run(capsys, "plot", "--preset", "rotor_racer", "--t-end", 2, "--out",
                          out)
    assert code == 0 and "trajectory, phi of rotor_racer" in stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_animate_a_chain(capsys, tmp_path):
    out = tmp_path / "chain.gif"
    code, stdout, _ = run(capsys, "animate", "--preset", "snake3", "--t-end", 3, "--fps", 4,
                          "--duration", 1, "--size", 96, "--quiet", "--out", out)
    assert code == 0 and "wrote 4 frames" in stdout
    from PIL import Image

    with Image.open(out) as image:
        assert image.n_frames == 4 and image.size == (96, 96)


def test_presets_lists_the_chains(capsys):
    code, stdout, _ = run(capsys, "presets")
    assert code == 0
    for name in ("trailer3", "snake3", "rotor_racer"):
        assert any(line.startswith(name + " ") for line in stdout.splitlines()), name
