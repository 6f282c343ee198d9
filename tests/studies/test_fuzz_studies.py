"""Fuzz of ``rollerracer sweep`` and ``rollerracer map`` (in-process, ``--serial``: no Dask
cluster per case): drawn study files and map arguments, ordinary and edge values, must give
exit 0, or exit 2 with one line ``rollerracer: error: ...``, within a time guard.

Each case is small (at most a few dozen points of cheap quantities, short horizons), or is
refused before it is computed (too many points, bad values of the file).
"""

from __future__ import annotations

import math
import signal
from contextlib import contextmanager

import numpy as np
import pytest
from cli_helpers import assert_one_line_error, run
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

EDGES = [0.0, -0.0, 1e-300, -1e300, 1e300, 1e8, -1.0, math.nan, math.inf, -math.inf]
GUARD_SECONDS = 120


class Hang(BaseException):
    """Raised by the alarm; a BaseException so no ``except Exception`` swallows it."""


@contextmanager
def guard(seconds: float):
    def alarm(signum, frame):
        raise Hang(f"no result and no error after {seconds} s")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def _toml(value) -> str:
    """A TOML value (floats as TOML writes nan and inf)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f'"{k}" = {_toml(v)}' for k, v in value.items()) + " }"
    raise TypeError(value)


number = st.one_of(st.floats(-3.0, 3.0), st.sampled_from(EDGES))
small_num = st.one_of(st.integers(1, 4), st.sampled_from([0, -1, 10**9, 2.5]))
AXIS = st.one_of(
    st.lists(number, min_size=0, max_size=3),
    st.builds(lambda a, b, n: {"linspace": [a, b, n]}, number, number, small_num),
    st.builds(lambda a, b, n: {"logspace": [a, b, n]}, number, number, small_num),
    st.just({"linspace": {"start": 0.1, "stop": 1.0}}),
    st.just("not an axis"),
)
#: the quantities of the fuzz: cheap ones (grid engine, short per-point runs)
QUANTITIES = ["speed_gain_per_period", "mean_G1", "omega_class", "floquet_multiplier",
              "v1_mean", "period", "mean_speed", "v1_final", "turn_times", "attractor_speed",
              "no_such_quantity"]  # fmt: skip
AXIS_KEYS = ["alpha", "beta", "Omega", "k1", "k1,k2", "J1", "c1", "c2,c1", "M", "t_end",
             "v1_0", "a0", "sin2", "amplitude", "kp", "gamma", "k1,k1"]  # fmt: skip
WILD = st.fixed_dictionaries(
    {
        "base": st.sampled_from(["fig3", "fig5", "fig9", "torque_fig9", "servo_fig3",
                                 "no_such_preset"]),
        "quantities": st.lists(st.sampled_from(QUANTITIES), min_size=1, max_size=3,
                               unique=True),
        "t_end": st.one_of(st.sampled_from([0.5, 2.0, 6.0]), st.sampled_from(EDGES)),
        "axes": st.dictionaries(st.sampled_from(AXIS_KEYS), AXIS, min_size=0, max_size=2),
    },
    optional={
        "set": st.dictionaries(st.sampled_from(["k1", "alpha", "M", "c1", "beta"]), number,
                               max_size=2),
        "chunk_size": st.sampled_from([1, 2, 0, -3, 2.5]),
        "quantity": st.just({"mean_speed": {"samples_per_period": 8}}),
    },
)
ordinary = st.floats(0.05, 1.2)
ORDINARY_AXIS = st.one_of(
    st.lists(st.one_of(ordinary, st.sampled_from(EDGES)), min_size=1, max_size=3),
    st.builds(lambda a, b, n: {"linspace": [a, b, n]}, ordinary, ordinary, st.integers(1, 3)),
    st.builds(lambda a, b, n: {"logspace": [a, b, n]}, ordinary, ordinary, st.integers(1, 3)),
)
PRESCRIBED = st.fixed_dictionaries({
    "base": st.sampled_from(["fig5", "fig9"]),
    "quantities": st.lists(st.sampled_from(QUANTITIES[:7]), min_size=1, max_size=3,
                           unique=True),
    "t_end": st.just(2.0),
    "axes": st.dictionaries(st.sampled_from(["alpha", "beta", "Omega", "k1,k2", "J1"]),
                            ORDINARY_AXIS, min_size=1, max_size=2),
})
TORQUE = st.fixed_dictionaries({
    "base": st.just("torque_fig9"),
    "quantities": st.lists(st.sampled_from(["mean_speed", "v1_final", "distance"]),
                           min_size=1, max_size=2, unique=True),
    "t_end": st.just(2.0),
    "axes": st.dictionaries(st.sampled_from(["amplitude", "bias", "k1,k2"]), ORDINARY_AXIS,
                            min_size=1, max_size=2),
})
#: one third wild files (mostly refused), two thirds well-formed ones with edge values
STUDY = st.one_of(WILD, PRESCRIBED, TORQUE)
MAP = st.fixed_dictionaries({
    "x": st.sampled_from(["alpha", "beta", "k1,k2", "Omega", "amplitude", "turn", "nope"]),
    "y": st.sampled_from(["alpha", "beta", "k1,k2", "Omega", "J1", "bias"]),
    "quantity": st.sampled_from(QUANTITIES + ["error", "chunk_done"]),
    "select": st.lists(st.tuples(st.sampled_from(["alpha", "beta", "turn", "k1,k2", "J1",
                                                  "amplitude", "bias", "xy"]),
                                 st.one_of(number, st.integers(-2, 9))), max_size=2),
    "title": st.one_of(st.none(), st.sampled_from([r"$\frac{$", r"$\alpha$", "a $ b",
                                                   r"\$", "$x^$", "plain"])),
    "style": st.sampled_from(["default", "paper"]),
})  # fmt: skip
FUZZ = dict(deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)


def _study_text(study: dict) -> str:
    lines = [f"{k} = {_toml(v)}" for k, v in study.items()
             if k not in ("set", "axes", "quantity")]  # fmt: skip
    for table in ("set", "axes"):
        if table in study:
            lines.append(f"[{table}]")
            lines += [f'"{k}" = {_toml(v)}' for k, v in study[table].items()]
    for name, options in study.get("quantity", {}).items():
        if name in study["quantities"]:
            lines.append(f"[quantity.{name}]")
            lines += [f"{k} = {_toml(v)}" for k, v in options.items()]
    return "\n".join(lines) + "\n"


def _small(study: dict) -> bool:
    """Keep computed cases small: short horizons of the torque-driven bases (the servo is
    stiff) are the slow ones."""
    if study["base"] == "servo_fig3":
        study["t_end"] = 0.5
    return True


def _case(tmp_path, capsys, study, args):
    _small(study)
    path = tmp_path / "study.toml"
    path.write_text(_study_text(study))
    store = tmp_path / "s.zarr"
    for old in (store,):
        if old.exists():
            import shutil

            shutil.rmtree(old)
    try:
        with guard(GUARD_SECONDS), np.errstate(all="ignore"):
            code, out, err = run(capsys, "sweep", path, "--out", store, "--serial",
                                 "--no-progress")  # fmt: skip
            event(f"sweep exit {code}")
            if code != 0:
                assert_one_line_error(code, err)
                assert not store.exists()
                return
            argv = ["map", store, "--x", args["x"], "--y", args["y"], "--quantity",
                    args["quantity"], "--style", args["style"], "--out", tmp_path / "m.png"]
            for key, value in args["select"]:
                argv += ["--select", f"{key}={value!r}"]
            if args["title"] is not None:
                argv += ["--title", args["title"]]
            code, out, err = run(capsys, *argv)
            event(f"map exit {code}")
            if code != 0:
                assert_one_line_error(code, err)
    except Hang as hang:
        raise AssertionError(f"{hang}:\n{_study_text(study)}") from None


@settings(max_examples=15, **FUZZ)
@given(study=STUDY, args=MAP)
def test_sweep_and_map_exit_0_or_2_with_one_line(tmp_path_factory, capsys, study, args):
    _case(tmp_path_factory.mktemp("fuzz"), capsys, study, args)


@pytest.mark.slow
@settings(max_examples=300, **{**FUZZ, "derandomize": False})
@given(study=STUDY, args=MAP)
def test_sweep_and_map_exit_0_or_2_with_one_line_thoroughly(tmp_path_factory, capsys, study,
                                                            args):
    _case(tmp_path_factory.mktemp("fuzz"), capsys, study, args)
