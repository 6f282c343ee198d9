"""Reliability: every input runs or raises a RollerRacerError, within a work budget.

Two kinds of test: the admissibility check of a control decided exactly (the range of phi
against the zeros of S1, not sampling), and a property test (hypothesis) that draws
parameters, controls and initial states with edge values (0, -0.0, 1e-300, 1e300, negative,
huge frequencies and amplitudes) and asserts that the library and the CLI either run or fail
cleanly, each call under a wall-clock guard so that a hang fails the test instead of blocking.
"""

from __future__ import annotations

import contextlib
import math
import os
import signal
from contextlib import contextmanager

import numpy as np
import pytest
from cli_helpers import assert_one_line_error, run
from hypothesis import HealthCheck, event, example, given, settings
from hypothesis import strategies as st

import rollerracer as rr
from rollerracer.control import Fourier, Harmonic
from rollerracer.errors import RollerRacerError, SingularControlError
from rollerracer.model import Model
from rollerracer.presets import preset, preset_names

FIG5 = preset("fig5").params  # c1 = c2 = 2: S1 = 2 cos(phi) + 2 vanishes only at phi = pi


# --- the admissibility check, decided exactly ----------------------------------------------
@pytest.mark.parametrize("alpha", [3.2, math.pi, -3.2, 2 * math.pi + 0.1])
def test_harmonic_reaching_pi_is_refused_on_fig5(alpha):
    """phi = alpha sin(t) reaches pi when |alpha| >= pi: S1 = 0 there (at alpha = pi only at
    the extremum, a touching zero that sampling sees as 2.7e-13 or not at all)."""
    with pytest.raises(SingularControlError) as info:
        Model(FIG5).check_control(Harmonic(alpha=alpha, Omega=1.0))
    assert "vanishes" in str(info.value) and "c1 = 2, c2 = 2" in str(info.value)


def test_simulate_refuses_the_audited_singular_control():
    """The audit's case: Harmonic(alpha=3.2) on fig5 returned |omega| up to 3.3 at t = 1.3."""
    with pytest.raises(SingularControlError):
        rr.simulate(FIG5, Harmonic(alpha=3.2, Omega=1.0), 1.3)


def test_harmonic_short_of_pi_is_accepted():
    """alpha = 3.14: min S1 = 2 (1 + cos 3.14) = 2.5e-6 > 1e-9 (|c1| + |c2|)."""
    Model(FIG5).check_control(Harmonic(alpha=3.14, Omega=1.0))


def test_fourier_maximum_between_the_samples_is_found():
    """Amplitude 3.2 at phase pi/16: on 8 samples the largest phi is 3.2 cos(pi/16) = 3.139 < pi,
    so sampling alone accepts; the enclosure |phi''| h^2 / 8 is refined and refuses."""
    a, b = 3.2 * math.sin(math.pi / 16), 3.2 * math.cos(math.pi / 16)
    control = Fourier(Omega=1.0, cos=[a], sin=[b])
    phi = control.phi(np.linspace(0.0, control.period, 9))
    assert phi.max() < math.pi  # the samples miss the zero
    with pytest.raises(SingularControlError):
        Model(FIG5).check_control(control, samples=8)


def test_fourier_short_of_pi_is_accepted_with_few_samples():
    """Amplitude 3.14 (min |S1| = 2.5e-6): the enclosure refines until it can accept."""
    a, b = 3.14 * math.sin(math.pi / 16), 3.14 * math.cos(math.pi / 16)
    Model(FIG5).check_control(Fourier(Omega=1.0, cos=[a], sin=[b]), samples=8)


@settings(max_examples=60, deadline=None)
@given(
    a0=st.floats(-4.0, 4.0),
    coefficients=st.lists(st.floats(-1.5, 1.5), min_size=1, max_size=6),
    c1=st.floats(0.5, 3.0),
    c2=st.floats(-3.0, 3.0),
)
def test_fourier_verdict_agrees_with_a_dense_independent_scan(a0, coefficients, c1, c2):
    """Independent route: S1 on 2^16 points per period (its minimum within
    |S1'| h / 2 of the true one).  Where that scan is decisive, the check must agree."""
    half = len(coefficients) // 2
    control = Fourier(Omega=1.0, a0=a0, cos=coefficients[:half], sin=coefficients[half:])
    params = FIG5.replace(c1=c1, c2=c2)
    t = np.linspace(0.0, control.period, 2**16 + 1)
    s1 = c1 * np.cos(control.phi(t)) + c2
    slope = abs(c1) * float(np.max(np.abs(control.dphi(t))))
    error = slope * (t[1] - t[0]) / 2
    threshold = 1e-9 * (abs(c1) + abs(c2))
    crosses = bool(np.any(np.signbit(s1[:-1]) != np.signbit(s1[1:])))
    clear = float(np.min(np.abs(s1))) - error > threshold
    try:
        Model(params).check_control(control, samples=64)
        accepted = True
    except SingularControlError:
        accepted = False
    if crosses:
        assert not accepted
    elif clear:
        assert accepted


# --- every input runs or fails cleanly, within a wall-clock guard -----------------------------
class Hang(BaseException):
    """Raised by the guard's alarm; a BaseException so no ``except Exception`` swallows it."""


@contextmanager
def wall_clock(seconds: float, cpu_seconds: float | None = None):
    """Raise Hang in the main thread if the block takes longer than ``seconds`` (wall clock)
    or ``cpu_seconds`` of processor time (robust on a loaded machine)."""

    def alarm(signum, frame):
        raise Hang(f"no result and no error after {seconds} s (or {cpu_seconds} s of CPU)")

    previous = signal.signal(signal.SIGALRM, alarm), signal.signal(signal.SIGPROF, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    if cpu_seconds is not None:
        signal.setitimer(signal.ITIMER_PROF, cpu_seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.setitimer(signal.ITIMER_PROF, 0.0)
        signal.signal(signal.SIGALRM, previous[0])
        signal.signal(signal.SIGPROF, previous[1])


#: processor seconds one drawn case may take (the budgets refuse absurd work long before),
#: and a wall-clock backstop for a loaded machine
GUARD_CPU_SECONDS = 60.0
GUARD_SECONDS = 180.0
EDGES = [0.0, -0.0, 1e-300, -1e-300, 1e300, -1e300, 1e8, -1e8, 1e-8, math.nan, math.inf,
         -math.inf]


def _cases(ordinary: dict, fixed: dict | None = None):
    """Mappings of three kinds, in equal shares: every value ordinary; ordinary but one value
    an edge value; each value ordinary or edge (hypothesis leans to edges within a strategy,
    so the shares are set here, per case)."""
    fixed = fixed or {}
    keys = list(ordinary)
    plain = st.fixed_dictionaries({**fixed, **ordinary})
    mixed = st.fixed_dictionaries(
        {**fixed, **{k: st.one_of(v, st.sampled_from(EDGES)) for k, v in ordinary.items()}})

    def one_edge(draw_args):
        values, key, edge = draw_args
        return {**values, key: edge}

    single = st.tuples(plain, st.sampled_from(keys), st.sampled_from(EDGES)).map(one_edge)
    return st.one_of(plain, single, mixed)


number, positive, angle = st.floats(-10.0, 10.0), st.floats(0.05, 20.0), st.floats(-3.5, 3.5)
friction = st.one_of(st.just(0.0), st.floats(0.0, 2.0))
PARAMS = _cases({
    "J1": positive, "J2": number, "M": positive, "c1": number, "c2": number,
    "delta": number, "eps": number, "k1": friction, "k2": friction, "b1": friction,
    "b2": friction,
})  # fmt: skip
HARMONIC = _cases({"alpha": angle, "Omega": st.floats(0.2, 5.0), "beta": angle},
                  {"kind": st.just("harmonic")})
FOURIER = _cases({"Omega": st.floats(0.2, 5.0), "a0": angle,
                  "cos": st.lists(st.floats(-1.5, 1.5), max_size=4),
                  "sin": st.lists(st.floats(-1.5, 1.5), max_size=4)},
                 {"kind": st.just("fourier")})
HORIZONS = st.one_of(st.floats(0.1, 8.0), st.floats(0.1, 8.0),
                     st.sampled_from([0.0, -1.0, 1e-300, 1e300, 1e6, math.nan]))
STARTS = st.one_of(st.just(0.0), number, st.sampled_from(EDGES))
#: budgets of the drawn runs (small, so a refused case is refused quickly)
ODE_ENGINE = rr.ODE(rtol=1e-6, atol=1e-9, max_steps=5_000)
PERIODIC_ENGINE = rr.Periodic(rtol=1e-6, max_work=20_000_000)


def _control(spec):
    spec = dict(spec)
    kind = spec.pop("kind")
    return Harmonic(**spec) if kind == "harmonic" else Fourier(**spec)


def _library_call(kind, params, control, t_end, v1_0):
    from rollerracer.analysis.slip import slip_onset
    from rollerracer.analysis.summary import analyze

    p = rr.ReducedParams(**params)
    c = _control(control)
    if kind in ("ode", "periodic"):
        engine = ODE_ENGINE if kind == "ode" else PERIODIC_ENGINE
        run = rr.simulate(p, c, t_end, engine=engine, v1_0=v1_0, samples=51)
        run["work"]  # the deferred energy columns are part of the run
    elif kind == "analyze":
        analyze(p, c, t_end, v1_0=v1_0, max_work=20_000_000)
    else:
        # slip_onset runs simulate with its default budgets (ODE: 50,000 steps); a quarter of
        # the horizon keeps a run that uses them all from dominating the default test run
        slip_onset(p, c, t_end / 4, 0.5, (1.0, 1.0), v1_0=v1_0, rtol=1e-6, atol=1e-9)


def _assert_runs_or_fails_cleanly(call):
    try:
        with wall_clock(GUARD_SECONDS, GUARD_CPU_SECONDS):
            try:
                call()
                event("runs")
            except RollerRacerError as error:
                assert str(error).strip()  # a message (quoting the value: see the tests above)
                event(f"refused: {type(error).__name__}")
    except Hang as hang:  # an AssertionError, so hypothesis reports the case
        raise AssertionError(str(hang)) from None


LIBRARY_CASE = dict(kind=st.sampled_from(["ode", "periodic", "analyze", "slip"]),
                    params=PARAMS, control=st.one_of(HARMONIC, FOURIER), t_end=HORIZONS,
                    v1_0=STARTS)  # fmt: skip
FUZZ = dict(deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)


#: found by the thorough run: J2**2 of the hinge torque raised OverflowError (Python floats)
_HUGE_J2 = dict(J1=1.0, J2=1e300, M=1.0, c1=1.0, c2=0.0, delta=0.0, eps=0.0, k1=0.0, k2=0.0,
                b1=0.0, b2=0.0)
#: found by the thorough run: J1**2 of the discriminant of P raised OverflowError
_HUGE_J1 = {**_HUGE_J2, "J1": 1e300, "J2": 1.0}


@settings(max_examples=200, **FUZZ)
@given(**LIBRARY_CASE)
@example(kind="analyze", params=_HUGE_J2, control={"kind": "harmonic", "alpha": 0.0,
                                                     "Omega": 1.0, "beta": 0.0},
         t_end=1.0, v1_0=0.0)
@example(kind="analyze", params=_HUGE_J1, control={"kind": "harmonic", "alpha": 0.0,
                                                     "Omega": 1.0, "beta": 1.0},
         t_end=1.0, v1_0=0.0)
def test_library_runs_or_raises_a_library_error(kind, params, control, t_end, v1_0):
    """simulate (both engines), analyze and slip_onset: a result or a RollerRacerError."""
    with np.errstate(all="ignore"):
        _assert_runs_or_fails_cleanly(
            lambda: _library_call(kind, params, control, t_end, v1_0))


@pytest.mark.slow
@settings(max_examples=3000, **{**FUZZ, "derandomize": False})
@given(**LIBRARY_CASE)
def test_library_runs_or_raises_a_library_error_thoroughly(kind, params, control, t_end,
                                                           v1_0):
    with np.errstate(all="ignore"):
        _assert_runs_or_fails_cleanly(
            lambda: _library_call(kind, params, control, t_end, v1_0))


def _cli_argv(command, params, control, t_end, v1_0):
    items = {**params, **{k: v for k, v in control.items() if k != "kind"}, "v1_0": v1_0}
    argv = [command, "--preset", "fig3", "--t-end", repr(t_end)]
    for key, value in items.items():
        argv += ["--set", f"{key}={value!r}"]
    if command.startswith("simulate"):
        engine = command.split(":")[1]
        argv[0] = "simulate"
        argv += ["--engine", engine, "--samples", "51", "--rtol", "1e-6", "--atol", "1e-9"]
    elif command == "slip":
        argv += ["--mu", "0.5", "--normal-loads", "1", "1"]
    return argv


CLI_CASE = dict(command=st.sampled_from(["simulate:ode", "simulate:periodic", "analyze",
                                         "slip"]),
                params=PARAMS, control=HARMONIC, t_end=HORIZONS, v1_0=STARTS)  # fmt: skip


def _assert_cli_exits_cleanly(capsys, argv):
    try:
        with wall_clock(GUARD_SECONDS, GUARD_CPU_SECONDS), np.errstate(all="ignore"):
            code, out, err = run(capsys, *argv)
    except Hang as hang:
        raise AssertionError(f"{hang}: rollerracer {' '.join(argv)}") from None
    event(f"exit {code}")
    if code != 0:
        assert_one_line_error(code, err)
    return code, err


@settings(max_examples=100, **FUZZ)
@given(**CLI_CASE)
def test_cli_exits_0_or_2_with_one_line(capsys, command, params, control, t_end, v1_0):
    """Through the CLI (in-process): exit 0, or exit 2 with one line ``rollerracer: error:``."""
    _assert_cli_exits_cleanly(capsys, _cli_argv(command, params, control, t_end, v1_0))


@pytest.mark.slow
@settings(max_examples=1000, **{**FUZZ, "derandomize": False})
@given(**CLI_CASE)
def test_cli_exits_0_or_2_with_one_line_thoroughly(capsys, command, params, control, t_end,
                                                   v1_0):
    _assert_cli_exits_cleanly(capsys, _cli_argv(command, params, control, t_end, v1_0))


# --- the audit's cases and the budgets ----------------------------------------------------------
FIG3 = preset("fig3")


@pytest.mark.parametrize("changes", [{"J2": 1e300}, {"eps": 1e8}, {"J2": 1e300, "eps": 1e8}])
@pytest.mark.parametrize("engine", ["ode", "periodic"])
def test_audit_extreme_values_are_refused_not_hung(changes, engine):
    """J2 = 1e300 or eps = 1e8 hung the ODE engine: now the projected step count (ODE) or the
    work estimate (periodic) refuses them."""
    with wall_clock(GUARD_SECONDS, GUARD_CPU_SECONDS), pytest.raises(RollerRacerError) as info:
        rr.simulate(FIG3.params.replace(**changes), FIG3.control, 50.0, engine=engine)
    assert "max_steps" in str(info.value) or "max_work" in str(info.value)


@pytest.mark.parametrize("engine", ["ode", "periodic"])
@pytest.mark.parametrize("v1_0", [-1e300, 1e300])
def test_huge_initial_speed_is_a_library_error(engine, v1_0):
    """v1_0 = -1e300 made the ODE engine's failure message raise IndexError."""
    with pytest.raises(RollerRacerError):
        rr.simulate(FIG3.params, FIG3.control, 5.0, engine=engine, v1_0=v1_0)


@pytest.mark.parametrize("c1", [0.0, -0.0])
def test_c1_zero_names_c1(c1):
    """c1 = 0 raised ZeroDivisionError in the reactions (they grow like 1/c1)."""
    with pytest.raises(RollerRacerError) as info:
        rr.simulate(FIG3.params.replace(c1=c1), FIG3.control, 5.0)
    assert "c1" in str(info.value)


def test_overflowing_parameter_is_named():
    """c2 = -1e300 raised OverflowError; the refusal quotes the extreme value."""
    with pytest.raises(RollerRacerError) as info:
        rr.simulate(FIG3.params.replace(c2=-1e300), FIG3.control, 5.0)
    assert "1e+300" in str(info.value)


@pytest.mark.parametrize("Omega", [1e8, 1e300])
def test_huge_frequency_is_refused_before_allocating(Omega):
    """Huge Omega allocated 64-380 GiB or raised 'Maximum allowed size exceeded'."""
    control = Harmonic(alpha=0.3, Omega=Omega)
    for engine in ("ode", "periodic"):
        with pytest.raises(RollerRacerError):
            rr.simulate(FIG3.params, control, 50.0, engine=engine)


def test_audit_analyze_case_resolves_its_series_below_the_degree_budget():
    """The audit's hanging analyze call: g and h of its period map sit on a round-off plateau
    near 4e-14 of their scale, so the fixed 2e-14 test doubled the degree to 4096 and the
    extrema of Q took companion matrices of that size."""
    from rollerracer.analysis.summary import analyze
    from rollerracer.model import period_map

    params = rr.ReducedParams(J1=17.757, J2=2.7047, M=5.4072, c1=2.5554, c2=3.7402,
                              delta=-8.8177, eps=3.3724, k1=0.68686, k2=0.32743, b1=1.4621,
                              b2=0.70763)  # fmt: skip
    control = Fourier(Omega=0.64867, a0=-2.8888, cos=[0.30478],
                      sin=[-0.12377, 0.044113, -0.23894])
    pm = period_map(Model(params), control)
    assert max(pm.g.degree(), pm.h.degree()) <= 512
    with wall_clock(GUARD_SECONDS, GUARD_CPU_SECONDS):
        result = analyze(params, control, 100.0)
    q = np.linspace(0.0, pm.period, 20001)  # Q's extrema against a dense scan of Q itself
    from rollerracer.analysis.viscous import viscous

    values = viscous(Model(params), control, pm=pm).Q(q)
    assert result.v1_min <= values.min() + 1e-12 and result.v1_max >= values.max() - 1e-12
    assert result.v1_min >= values.min() - 1e-6 and result.v1_max <= values.max() + 1e-6


def test_step_budget_is_an_engine_option_that_can_be_raised():
    with pytest.raises(RollerRacerError) as info:
        rr.simulate(FIG3.params, FIG3.control, 50.0, engine=rr.ODE(max_steps=20))
    assert "max_steps=20" in str(info.value)
    rr.simulate(FIG3.params, FIG3.control, 5.0, engine="ode", max_steps=10_000)


@pytest.mark.parametrize("value", [0, -5, 1.5, True, "10"])
def test_budgets_are_validated(value):
    for make in (lambda: rr.ODE(max_steps=value), lambda: rr.Periodic(max_periods=value),
                 lambda: rr.Periodic(max_work=value)):
        with pytest.raises(RollerRacerError) as info:
            make()
        assert repr(value) in str(info.value)


def test_period_budget_of_the_periodic_engine_and_of_analyze():
    from rollerracer.analysis.summary import analyze

    with pytest.raises(RollerRacerError) as info:
        rr.simulate(FIG3.params, FIG3.control, 50.0, engine=rr.Periodic(max_periods=5))
    assert "max_periods=5" in str(info.value)
    with pytest.raises(RollerRacerError) as info:
        analyze(FIG3.params, FIG3.control, 50.0, max_periods=5)
    assert "max_periods=5" in str(info.value)
    with pytest.raises(RollerRacerError) as info:
        analyze(FIG3.params, FIG3.control, 50.0, max_work=1000)
    assert "max_work=1000" in str(info.value)


# --- the hostile fuzz of the CLI (issue 18): each case runs or refuses in one line ------------
LONG_NAME = "n" * 300  # longer than any file system's 255 bytes of a name


@pytest.mark.parametrize(("argv", "fragments"), [
    # slip on a torque preset: its phi_0/dphi_0 reached slip_report (TypeError); the library
    # refuses a torque control
    (["slip", "--preset", "torque_fig9", "--mu", "0.5", "--normal-loads", "15", "15"],
     ["prescribed hinge angle", "HarmonicTorque"]),
    # optimize: a0 beyond --phi-max or not finite (IndexError on an empty harmonic scan)
    (["optimize", "--a0", "2"], ["a0 = 2.0", "phi_max = 1.0"]),
    (["optimize", "--a0", "nan"], ["a0", "nan"]),
    # optimize: unbounded jobs, refused up front with the budget named
    (["optimize", "--harmonics", "1000000"], ["MAX_HARMONICS", "1000000"]),
    (["optimize", "--starts", "1000000"], ["MAX_STARTS", "1000000"]),
    # matplotlib overflowed computing the ticks of an axis of infinite span
    (["plot", "--ylim=-1e308,1e308", "--out", "{tmp}/p.png"], ["span", "-1e308,1e308"]),
    (["plot", "--xlim=-1e308,1e308", "--out", "{tmp}/p.png"], ["span", "-1e308,1e308"]),
    # MemoryError in the renderer of a 100000 x 100000 frame
    (["animate", "--size", "100000", "--out", "{tmp}/a.gif"], ["100000", "MAX_SIZE_PX"]),
    (["animate", "--duration", "1e308", "--out", "{tmp}/a.gif"], ["inf", "MAX_FRAMES"]),
    # OverflowError in PhysicalParams.reduced(): a1**2
    (["simulate", "--preset", "toy", "--set", "a1=-1e300"], ["J1", "a1 = -1e+300"]),
    # OSError 'File name too long' from the first stat of the output
    (["plot", "--out", f"{{tmp}}/{LONG_NAME}.png"], ["too long", "304 characters"]),
    (["animate", "--out", f"{{tmp}}/{LONG_NAME}.gif"], ["too long", "304 characters"]),
    (["simulate", "--out", f"{{tmp}}/{LONG_NAME}.csv"], ["too long", "304 characters"]),
    # float() read these as numbers
    (["simulate", "--set", "alpha=1_000e-3"], ["'1_000e-3'", "plain decimal"]),
    (["simulate", "--set", "alpha=\u0660.\u0665"], ["'\u0660.\u0665'", "plain decimal"]),
    (["simulate", "--set", "alpha=\uff11"], ["'\uff11'", "plain decimal"]),
])  # fmt: skip
def test_fuzz_findings_are_refused_in_one_line(capsys, tmp_path, argv, fragments):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    with wall_clock(GUARD_SECONDS, GUARD_CPU_SECONDS):
        code, _, err = run(capsys, *argv)
    assert_one_line_error(code, err, *fragments)
    assert len(err) < 400  # a long file name is quoted shortened
    assert list(tmp_path.iterdir()) == []  # nothing written, no temporary left


@pytest.mark.parametrize("initial", [["--set", "phi_0=0.1"], ["--set", "dphi_0=-2"],
                                     ["--set", "phi_0=0.1", "--set", "dphi_0=3"]])
def test_slip_takes_the_initial_state_keys_of_the_angle_presets(capsys, initial):
    """phi_0/dphi_0 were passed on to slip_report (TypeError); with a prescribed angle they
    are fixed by the control, as in simulate: the report equals the one without them."""
    base = ["slip", "--mu", "0.5", "--normal-loads", "15", "15", "--t-end", "3", "--json"]
    code, out, err = run(capsys, *base)
    assert code == 0, err
    code, out_set, err = run(capsys, *base, *initial)
    assert code == 0, err
    import json

    strip = ("initial", "provenance")  # the echo of the problem names the --set items
    without = {k: v for k, v in json.loads(out).items() if k not in strip}
    assert {k: v for k, v in json.loads(out_set).items() if k not in strip} == without


def test_servo_run_writes_netcdf_with_its_reference_as_json(capsys, tmp_path):
    """The servo's reference (a table) went to NetCDF as a dict attribute (TypeError)."""
    import json

    import xarray as xr

    out = tmp_path / "s.nc"
    code, _, err = run(capsys, "simulate", "--preset", "servo_fig3", "--t-end", "1",
                       "--samples", "11", "--out", out)  # fmt: skip
    assert code == 0, err
    with xr.open_dataset(out, engine="scipy") as ds:
        reference = json.loads(ds.attrs["control_reference"])
    # independent route: the preset's own reference control
    assert reference == preset("servo_fig3").control.reference.as_dict()


def test_config_nested_too_deeply_is_a_config_error(capsys, tmp_path):
    """A 1000-deep nested array raised RecursionError in the TOML parser."""
    path = tmp_path / "deep.toml"
    path.write_text("t_end = " + "[" * 1000 + "]" * 1000 + "\n", encoding="utf-8")
    code, _, err = run(capsys, "simulate", "--config", path)
    assert_one_line_error(code, err, "nested too deeply", "deep.toml")


def test_physical_overflow_is_named_and_a_zero_kappa_needs_no_division():
    from rollerracer.errors import InvalidParameterError

    toy = preset("toy").physical
    with pytest.raises(InvalidParameterError) as info:
        rr.PhysicalParams(**{**toy.as_dict(), "a1": -1e300}).reduced()
    assert "a1 = -1e+300" in str(info.value)
    # h1**2 underflows to 0: with kappa1 = 0 the rolling friction k1 = kappa1/h1**2 is 0
    # exactly, with kappa1 > 0 it is beyond floating point
    tiny = {**toy.as_dict(), "h1": 1e-300}
    assert rr.PhysicalParams(**{**tiny, "kappa1": 0.0}).reduced().k1 == 0.0
    with pytest.raises(InvalidParameterError) as info:
        rr.PhysicalParams(**{**tiny, "kappa1": 0.5}).reduced()
    assert "k1" in str(info.value) and "h1 = 1e-300" in str(info.value)


def test_optimize_refuses_a_mean_angle_where_s1_is_infeasible():
    """A gait of mean a0 takes the angle a0 (it is continuous): on fig5 (S1 = 2 cos + 2)
    S1(3.1) = 2 (1 + cos 3.1) = 0.0017 < s1_min = 0.1, so no gait is feasible."""
    from rollerracer.errors import InvalidParameterError
    from rollerracer.studies.optimize import optimize_gait

    with pytest.raises(InvalidParameterError) as info:
        optimize_gait(FIG5, 1.0, harmonics=1, starts=1, phi_max=3.14, a0=3.1)
    assert "a0 = 3.1" in str(info.value) and "s1_min = 0.1" in str(info.value)


@pytest.mark.parametrize(("fps", "duration", "size", "fragment"), [
    (15, 1e308, 480, "MAX_FRAMES"), (10**6, 1.0, 480, "MAX_FRAMES"),
    (15, 10.0, 0, "MAX_SIZE_PX"), (15, 10.0, 4097, "MAX_SIZE_PX"), (15, 10.0, True, "True"),
    (15, 10.0, 4096, "MAX_GIF_PIXELS"),  # 150 frames of 4096**2 = 2.5e9 pixels
])  # fmt: skip
def test_animation_budgets_refuse_before_drawing(tmp_path, fps, duration, size, fragment):
    from rollerracer.errors import InvalidParameterError
    from rollerracer.plotting.animate import check_request

    with pytest.raises(InvalidParameterError) as info:
        check_request(tmp_path / "a.gif", fps, duration, size)
    assert fragment in str(info.value)


# --- every command, drawn options with edge values (the thorough fuzz) ---------------------------
#: option values that are not ordinary: numbers at the edges, non-numbers, other scripts' digits
TEXT_EDGES = ["0", "-0.0", "1e-300", "-1", "1e300", "-1e300", "1e8", "nan", "inf", "-inf", "abc",
              "", "1_0", "\u0660.\u0665", "n" * 300]
HINGE_PRESETS = ("servo_fig3", "torque_fig9")


#: True one time in eight (sampled_from draws evenly; integers() would favour its bounds)
_ONE_IN_EIGHT = st.sampled_from([False] * 7 + [True])


def _value(ordinary):
    """An ordinary value as text, or one time in eight an edge: a case draws several options,
    and with even shares nearly every case would be refused for one of them."""
    return _ONE_IN_EIGHT.flatmap(
        lambda edge: st.sampled_from(TEXT_EDGES) if edge else ordinary.map(str))


def _rare(valid, invalid):
    """One of ``valid``, or one time in eight one of ``invalid`` (kept rare, as the edges)."""
    return _ONE_IN_EIGHT.flatmap(
        lambda rare: st.sampled_from(invalid) if rare else st.sampled_from(valid))


def _opt(name, ordinary, flag=False):
    """[] (option absent) or [name=value]; a flag is absent or present."""
    if flag:
        return st.sampled_from([[], [name]])
    return st.one_of(st.just([]), _value(ordinary).map(lambda v: [f"{name}={v}"]))


def _given(name, ordinary):
    """[name=value]: an option always given (its default is a long job)."""
    return _value(ordinary).map(lambda v: [f"{name}={v}"])


def _argv(command, *options):
    return st.tuples(*options).map(lambda parts: [command, *(a for p in parts for a in p)])


_small = st.floats(0.05, 3.0).map(lambda v: f"{v:.3g}")
_set_items = st.lists(st.tuples(_rare(["alpha", "Omega", "beta", "k1", "J2", "c2", "v1_0",
                                       "phi_0"], ["a1", "kp", "bias"]),  # preset-specific
                                _value(_small)),
                      max_size=2).map(lambda items: [f"--set={k}={v}" for k, v in items])
_presets = _rare([*preset_names(), *HINGE_PRESETS], ["nope"])
_t_end = _given("--t-end", _small)
_problem = (_opt("--preset", _presets), _set_items, _t_end)
_outs = {  # file names, ordinary and not, per command ({tmp}: a fresh folder per case)
    "simulate": (["x.csv", "x.nc"], ["x.txt", "missing/x.csv", "n" * 300 + ".csv"]),
    "plot": (["p.png", "p.svg"], ["p.txt", "n" * 300 + ".png"]),
    "animate": (["a.gif", "a.mp4"], ["a.avi", "n" * 300 + ".gif"]),
    "optimize": (["best.toml"], ["missing/best.toml"]),
    "export": (["r.xml"], ["r.txt", "missing/r.xml", "n" * 300 + ".xml"]),
}


def _out(command):
    return _rare(*_outs[command]).map(lambda name: [f"--out={{tmp}}/{name}"])


COMMAND_CASES = st.one_of(
    _argv("presets", _opt("--json", None, flag=True)),
    _argv("equations", _opt("--form", st.sampled_from(["text", "latex", "python"]))),
    _argv("simulate", *_problem, _opt("--engine", st.sampled_from(["auto", "ode", "periodic"])),
          _opt("--samples", st.integers(2, 200)), _opt("--rtol", st.sampled_from([1e-6, 1e-8])),
          _opt("--mu", st.floats(0.0, 1.0)), st.one_of(st.just([]), _out("simulate"))),
    _argv("analyze", *_problem, _opt("--json", None, flag=True),
          _opt("--max-periods", st.integers(1, 500))),
    _argv("slip", *_problem, _given("--mu", st.floats(0.05, 1.0)),
          _rare([["--normal-loads", "1", "1"], ["--normal-loads", "15", "15"]],
                [[], ["--normal-loads", "1"], ["--normal-loads", "1e300", "-1"]])),
    _argv("plot", *_problem,
          _opt("--quantity", _rare(["v1", "omega,lambda1", "trajectory", "torque", "energy"],
                                   ["bogus"])),
          _opt("--samples", st.integers(2, 300)), _opt("--t-start", _small),
          _opt("--t-stop", _small), _opt("--xlim", st.sampled_from(["-1,1", "0,1e-320"])),
          _opt("--ylim", _rare(["-1e307,1e307", "-2,2"], ["1,-1", "1,2,3"])),
          _opt("--aspect", st.sampled_from(["equal", "auto"])), _out("plot")),
    _argv("animate", *_problem, _given("--fps", st.integers(1, 4)),
          _given("--duration", st.floats(0.3, 1.0)), _given("--size", st.integers(64, 96)),
          st.just(["--quiet"]), _out("animate")),
    _argv("optimize", _opt("--preset", _rare(["fig3", "fig4a", "toy"], ["nope"])),
          _set_items, _opt("--objective", st.sampled_from(["speed_gain", "attractor_speed"])),
          _given("--harmonics", st.integers(1, 2)), _given("--starts", st.integers(1, 2)),
          _opt("--phi-max", st.floats(0.2, 1.0)), _opt("--s1-min", st.floats(0.05, 0.5)),
          _opt("--dphi-max", st.floats(0.2, 2.0)), _opt("--a0", st.floats(-0.3, 0.3)),
          _opt("--seed", st.integers(0, 10)), st.one_of(st.just([]), _out("optimize"))),
    _argv("export", *_problem, _opt("--rate", _rare(["1", "100"], ["1e9", "0", "nan"])),
          _opt("--mu", st.floats(0.0, 1.0)), _out("export")),
    _argv("explore", _opt("--port", st.integers(0, 70000)), _opt("--preset", _presets),
          _opt("--engine", _rare(["periodic", "ode", "auto"], ["warp"])),
          st.just(["--no-browser"])),
    _argv("reproduce", _opt("--format", _rare(["png", "svg,pdf"], ["bmp", ","])),
          _opt("--jobs", st.integers(0, 3)),
          _opt("--search", _rare(["quick", "full", "none"], ["all"])),
          st.just(["--out={tmp}/figures", "--quiet"])),
)


class _Server:
    """Stands for the Bokeh server of ``explore``: bound to nothing, returns at once."""

    port = 5006
    io_loop = type("Loop", (), {"start": lambda self: None,
                                "add_callback": lambda self, *a: None})()

    def start(self):
        pass

    def stop(self):
        pass


def _reproduce_checks_only(out_dir, *, formats, search, jobs, **options):
    """Stands for ``reproduce`` (hours of work): its own checks of the choices, then a result
    of nothing computed."""
    from types import SimpleNamespace

    from rollerracer.paper.reproduction import _check_choices

    _check_choices(formats, None, search, jobs)
    return SimpleNamespace(comparisons=[], agreed=0, checks=False, files=[], out_dir=out_dir,
                           computed=[], skipped=[], report_md=None)


@pytest.mark.slow
@settings(max_examples=400, **{**FUZZ, "derandomize": False})
@given(argv=COMMAND_CASES)
def test_every_command_exits_0_or_2_with_one_line_thoroughly(capsys, monkeypatch, argv):
    """Every command but sweep and map (their own file) with drawn options, small cases, one
    after another: exit 0, or exit 2 with one line. ``explore`` and ``reproduce`` run up to
    the call that would serve or compute for hours (a stand-in there: see above)."""
    import tempfile

    import rollerracer.paper
    with contextlib.suppress(ImportError):
        import rollerracer.explorer.server as server

        monkeypatch.setattr(server.pn, "serve", lambda *a, **k: _Server())
    monkeypatch.setattr(rollerracer.paper, "reproduce", _reproduce_checks_only)
    with tempfile.TemporaryDirectory() as tmp:
        case = [a.replace("{tmp}", tmp) for a in argv]
        code, err = _assert_cli_exits_cleanly(capsys, case)
        event(f"{argv[0]}: exit {code}")
        if code:
            event(err.split(":")[2].strip()[:40] if err.count(":") > 2 else err[:40])
        leftovers = [f for f in os.listdir(tmp) if f.endswith(".tmp")]
        assert not leftovers, leftovers
