"""Every preset loads and carries the numbers printed in the paper (paper-figures.md)."""

from __future__ import annotations

import math
from importlib import resources

import pytest

import rollerracer as rr
from rollerracer import ConfigError, Fourier, Harmonic, InvalidParameterError
from rollerracer.io import load_config
from rollerracer.presets import override_keys

P3 = dict(J1=30, J2=3, M=3, c1=2, c2=1, eps=1, delta=2)
P5 = dict(J1=20, J2=3, M=3, c1=2, c2=2, eps=1, delta=10)
P8 = dict(J1=2, J2=3, M=2, c1=1, c2=3, eps=1, delta=2)
P9 = dict(J1=20, J2=3, M=3, c1=1, c2=2, eps=1, delta=10, k1=0.1, k2=0.1, b1=1, b2=1)
P10 = dict(J1=2, J2=3, M=3, c1=1, c2=3, eps=1, delta=2, k1=0.1, k2=0.1, b1=1, b2=1)

# name: (params, alpha, Omega, beta, t_end), transcribed from paper-figures.md by hand.
EXPECTED = {
    "fig3": (P3, 1 / 3, 1, 0, 50),
    "fig4a": (P3, 1 / 3, 1, 0, 50),
    "fig4b": (P3, 1 / 3, 1, 3 * math.pi / 2, 140),  # the panel's beta; the caption says 0
    "fig5": (P5, 1 / 3, 1, 0, 1500),
    "fig6": (P5, 1 / 3, 1, 0, 4000),
    "fig7": (P5, 3 / 2, 1, 0, 300),
    "fig8": (P8, 1 / 3, 1, math.pi / 2, 300),
    "fig9": (P9, 1 / 3, 1, math.pi / 2, 100),
    "fig10a": (P10, 1 / 3, 1, 0, 600),
    "fig10b": (P10, 3 / 2, 1, 0, 600),
    "fig10c": (P10, 3 / 2, 1, math.pi / 2, 300),
}


def test_preset_names_in_natural_order():
    assert rr.preset_names() == (*EXPECTED, "toy", "toy_rolling")
    assert rr.presets.paper_preset_names() == tuple(EXPECTED)


@pytest.mark.parametrize("name", list(EXPECTED))
def test_preset_matches_the_paper(name):
    params, alpha, omega, beta, t_end = EXPECTED[name]
    p = rr.preset(name)
    assert isinstance(p, rr.Preset) and p.name == name
    full = {"k1": 0.0, "k2": 0.0, "b1": 0.0, "b2": 0.0, **params}
    assert p.params.as_dict() == {k: float(full[k]) for k in p.params.as_dict()}
    assert p.control == Harmonic(alpha=alpha, Omega=omega, beta=beta)  # exact floats
    assert p.initial == {"v1_0": 0.0, "psi_0": 0.0, "x_0": 0.0, "y_0": 0.0}
    assert p.t_end == t_end
    number = name[3:].rstrip("abc")
    assert f"Fig. {number}" in p.source and "2018" in p.source
    assert p.figure.startswith(f"Fig. {number}")
    assert p.description and "\n" not in p.description


def test_unknown_preset_lists_the_names():
    with pytest.raises(ConfigError) as info:
        rr.preset("fig11")
    assert "'fig11'" in str(info.value) and "fig3, fig4a" in str(info.value)


def test_preset_files_are_valid_configs():
    folder = resources.files("rollerracer").joinpath("presets")
    for name in rr.preset_names():
        config = load_config(folder.joinpath(f"{name}.toml"))
        assert config["name"] == name
        p = rr.preset("fig3").with_config(config)
        assert p == rr.preset(name)


def test_initial_is_read_only_and_unpacks():
    p = rr.preset("fig3")
    with pytest.raises(TypeError):
        p.initial["v1_0"] = 1.0  # type: ignore[index]
    assert dict(**p.initial) == {"v1_0": 0.0, "psi_0": 0.0, "x_0": 0.0, "y_0": 0.0}


def test_with_overrides():
    p = rr.preset("fig5").with_overrides(
        {"alpha": 1.5, "k1": 0.1, "x_0": 2.0, "t_end": 10, "Omega": 2}
    )
    assert p.control == Harmonic(alpha=1.5, Omega=2.0, beta=0.0)
    assert p.params.k1 == 0.1 and p.params.J1 == 20.0
    assert p.initial["x_0"] == 2.0 and p.t_end == 10.0
    assert rr.preset("fig5").control.alpha == 1 / 3  # the cached original is unchanged


def test_with_overrides_rejects_unknown_keys_listing_allowed_ones():
    with pytest.raises(ConfigError) as info:
        rr.preset("fig3").with_overrides({"alpah": 1.0})
    message = str(info.value)
    assert "'alpah'" in message
    for key in ("J1", "b2", "alpha", "Omega", "beta", "v1_0", "y_0", "t_end"):
        assert key in message


@pytest.mark.parametrize(
    ("changes", "quoted"),
    [
        ({"M": -1}, "M must be > 0, got -1.0"),
        ({"J1": 0}, "J1 must be > 0, got 0.0"),
        ({"Omega": 0}, "Omega must be > 0, got 0.0"),
        ({"t_end": -5}, "t_end must be > 0, got -5.0"),
        ({"t_end": 0}, "t_end must be > 0, got 0.0"),
        ({"t_end": math.inf}, "t_end must be finite, got inf"),
        ({"v1_0": math.nan}, "v1_0 must be finite, got nan"),
    ],
)
def test_invalid_overrides_quote_the_value(changes, quoted):
    with pytest.raises(InvalidParameterError) as info:
        rr.preset("fig3").with_overrides(changes)
    assert str(info.value) == quoted


def test_with_config_layers_and_switches_control_kind():
    p = rr.preset("fig3")
    q = p.with_config({"control": {"beta": 1.0}, "params": {"k1": 0.5}, "t_end": 7})
    assert q.control == Harmonic(alpha=1 / 3, Omega=1.0, beta=1.0)
    assert q.params == p.params.replace(k1=0.5) and q.t_end == 7.0
    r = p.with_config({"control": {"kind": "fourier", "Omega": 2.0, "sin": [0.1]}})
    assert r.control == Fourier(Omega=2.0, sin=(0.1,))
    # the horizon (t0, t_end) and the floor (mu, N1, N2, gravity) follow the initial state
    assert override_keys(r.control)[-14:] == (
        "Omega", "a0", "v1_0", "psi_0", "x_0", "y_0", "phi_0", "dphi_0", "t0", "t_end",
        "mu", "N1", "N2", "gravity",
    )
    assert r.with_overrides({"a0": 0.2}).control == Fourier(Omega=2.0, a0=0.2, sin=(0.1,))
    with pytest.raises(ConfigError, match="allowed keys: .*Omega, a0, v1_0"):
        r.with_overrides({"alpha": 1.0})
    with pytest.raises(ConfigError, match="unknown key"):
        p.with_config({"params": {"J9": 1.0}})


def test_as_config_round_trip():
    for name in rr.preset_names():
        p = rr.preset(name)
        assert rr.preset("fig9").with_config(p.as_config()) == p
