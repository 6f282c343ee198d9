"""Periodic engine vs SciPy DOP853 on the fig5 preset; cost vs horizon; stage timing.

Run from the repository root:

    python benchmarks/bench_engines.py            # prints markdown tables
    python benchmarks/bench_engines.py --quick    # t = 1000 only, no DOP853 beyond it

What is measured, in one run:

1. fig5 (frictionless) to t = 1000, 4000, 20000 with 2001 output samples: the periodic engine
   at rtol 1e-10 and DOP853 at rtol 1e-10 (atol 1e-12), where DOP853 is predicted to finish
   in under 3 minutes (its cost grows about like t_end^2: more periods, each oscillating
   faster). Error = |z(t_end) - z_ref| / |z_ref| for z = x + i y.
   Reference: the periodic engine at its tightest tolerance (rtol 1e-14) with three times
   the panels of its default rule (an independent node set), cross-checked against DOP853
   at rtol 1e-13 (atol 1e-13) at t = 1000 and 4000 (where affordable) -- the table reports
   that difference too, so the reference's own accuracy is visible.
2. Cost per period of the periodic engine vs horizon, 1e3 ... 1e5, for fig5 (no friction:
   u_n grows linearly, so the nodes per period do too) and fig9 (friction: bounded).
3. Stage timing at fig5, t = 4000: build the period map, integrate (the per-period sums and
   the samples), assemble the Trajectory (multipliers, v2, omega at the samples).

Times are CPU seconds of this process (time.process_time, one thread) and wall seconds; on
a shared machine the CPU time is the fair measure. Ratios use CPU time.
"""

from __future__ import annotations

import argparse
import importlib
import os
import platform
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import rollerracer as rr  # noqa: E402
from rollerracer.engines import oscillatory  # noqa: E402
from rollerracer.engines import periodic as periodic_engine  # noqa: E402
from rollerracer.engines.columns import kinematic_trajectory  # noqa: E402
from rollerracer.model import Model, period_map  # noqa: E402

# the module (the package exports the function of the same name)
PERIOD_MAP_MODULE = importlib.import_module("rollerracer.model.period_map")
DOP853_BUDGET = 180.0  # seconds: skip DOP853 runs predicted to take longer


def timed(func, *args, **kwargs):
    wall, cpu = time.perf_counter(), time.process_time()
    out = func(*args, **kwargs)
    return out, time.process_time() - cpu, time.perf_counter() - wall


def end_point(traj) -> complex:
    return complex(traj.x[-1], traj.y[-1])


def reference(p, t_end):
    """Periodic engine, rtol 1e-14, composite rule only, with 3x the panels (safety 0.25)."""
    saved = PERIOD_MAP_MODULE._PANEL_SAFETY, oscillatory.SpeedSplit.min_panels
    PERIOD_MAP_MODULE._PANEL_SAFETY = 0.25
    oscillatory.SpeedSplit.min_panels = 10**12  # no steepest descent: an independent rule
    try:
        return rr.simulate(p.params, p.control, t_end, **p.initial, engine="periodic",
                           rtol=1e-14, samples=2001)  # fmt: skip
    finally:
        PERIOD_MAP_MODULE._PANEL_SAFETY, oscillatory.SpeedSplit.min_panels = saved


def engines_table(horizons):
    p = rr.preset("fig5")
    rows = []
    dop_cpu = {}
    for t_end in horizons:
        ref = reference(p, t_end)
        z_ref = end_point(ref)
        per, per_cpu, per_wall = timed(rr.simulate, p.params, p.control, t_end, **p.initial,
                                       engine="periodic", rtol=1e-10, samples=2001)
        per_err = abs(end_point(per) - z_ref) / abs(z_ref)
        # DOP853: predict from the last run (cost ~ t_end^2)
        predicted = None
        if dop_cpu:
            last = max(dop_cpu)
            predicted = dop_cpu[last] * (t_end / last) ** 2
        row = dict(t_end=t_end, periods=int(t_end / p.control.period), per_cpu=per_cpu,
                   per_wall=per_wall, per_nfev=per.nfev, per_err=per_err, ref_vs_tight=None)
        if predicted is None or predicted < DOP853_BUDGET:
            dop, dop_c, dop_w = timed(rr.simulate, p.params, p.control, t_end, **p.initial,
                                      rtol=1e-10, atol=1e-12, samples=2001)
            dop_cpu[t_end] = dop_c
            row.update(dop_cpu=dop_c, dop_wall=dop_w, dop_nfev=dop.nfev,
                       dop_err=abs(end_point(dop) - z_ref) / abs(z_ref))
            predicted_tight = dop_c * 2.5
            if predicted_tight < DOP853_BUDGET:
                tight = rr.simulate(p.params, p.control, t_end, **p.initial, rtol=1e-13,
                                    atol=1e-13, samples=2001)  # fmt: skip
                row["ref_vs_tight"] = abs(end_point(tight) - z_ref) / abs(z_ref)
        else:
            row.update(dop_skipped=predicted)
        rows.append(row)
        print(f"  done t_end={t_end:g}", flush=True)
    lines = [
        "| t_end | periods | periodic CPU s (wall) | nfev | rel. error x,y | DOP853 CPU s (wall) "
        "| nfev | rel. error x,y | CPU ratio | reference vs DOP853 rtol 1e-13 |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        left = (f"| {r['t_end']:g} | {r['periods']} | {r['per_cpu']:.3f} ({r['per_wall']:.3f}) "
                f"| {r['per_nfev']:.3g} | {r['per_err']:.1e} ")
        if "dop_cpu" in r:
            tight = "—" if r["ref_vs_tight"] is None else f"{r['ref_vs_tight']:.1e}"
            right = (f"| {r['dop_cpu']:.2f} ({r['dop_wall']:.2f}) | {r['dop_nfev']:.3g} "
                     f"| {r['dop_err']:.1e} | {r['dop_cpu'] / r['per_cpu']:.0f}x | {tight} |")
        else:
            right = (f"| skipped (predicted {r['dop_skipped']:.0f} s CPU > {DOP853_BUDGET:.0f} s)"
                     " | — | — | — | — |")
        lines.append(left + right)
    return "\n".join(lines)


def cost_table(horizons):
    lines = ["| preset | t_end | periods | CPU s | wall s | nfev | nfev / period "
             "| CPU us / period |", "|---|---|---|---|---|---|---|---|"]
    for name in ("fig5", "fig9"):
        p = rr.preset(name)
        for t_end in horizons:
            traj, cpu, wall = timed(rr.simulate, p.params, p.control, t_end, **p.initial,
                                    engine="periodic", rtol=1e-10, samples=2001)
            periods = int(t_end / p.control.period)
            lines.append(f"| {name} | {t_end:g} | {periods} | {cpu:.3f} | {wall:.3f} "
                         f"| {traj.nfev:.3g} | {traj.nfev / periods:.0f} "
                         f"| {1e6 * cpu / periods:.1f} |")
    return "\n".join(lines)


def stage_table(t_end=4000.0):
    p = rr.preset("fig5")
    model = Model(p.params)
    times = np.linspace(0.0, t_end, 2001)
    pm, build_cpu, build_wall = timed(period_map, model, p.control)
    tol = periodic_engine.quadrature_tolerance(1e-10)
    (states, nfev), int_cpu, int_wall = timed(periodic_engine._states, pm, times, None, tol,
                                              **p.initial)
    stats = {"engine": "periodic", "method": periodic_engine.METHOD, "rtol": 1e-10,
             "atol": 1e-12, "nfev": nfev}
    _, asm_cpu, asm_wall = timed(kinematic_trajectory, model, p.control, times, states,
                                 stats=stats)  # fmt: skip
    return "\n".join([
        "| stage (fig5, t_end = 4000, 2001 samples) | CPU s | wall s |",
        "|---|---|---|",
        f"| build period map (Chebyshev interpolants, antiderivatives) | {build_cpu:.4f} "
        f"| {build_wall:.4f} |",
        f"| integrate (per-period quadratures, sums, samples; nfev = {nfev}) | {int_cpu:.4f} "
        f"| {int_wall:.4f} |",
        f"| assemble Trajectory (v2, omega, multipliers at the samples) | {asm_cpu:.4f} "
        f"| {asm_wall:.4f} |",
    ])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="t = 1000 only")
    args = parser.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, numpy {np.__version__}, "
          f"load average {os.getloadavg()[0]:.1f} at start\n")
    rr.simulate(rr.preset("fig5").params, rr.preset("fig5").control, 50.0,
                engine="periodic", samples=11)  # warm-up (imports, caches)
    horizons = (1000.0,) if args.quick else (1000.0, 4000.0, 20000.0)
    print("## Periodic engine vs DOP853 (fig5)\n")
    print(engines_table(horizons) + "\n")
    print("## Cost vs horizon (periodic engine, rtol 1e-10)\n")
    cost = (1e3, 1e4) if args.quick else (1e3, 3e3, 1e4, 3e4, 1e5)
    print(cost_table(cost) + "\n")
    print("## Stage timing\n")
    print(stage_table() + "\n")
    print(f"load average {os.getloadavg()[0]:.1f} at end")


if __name__ == "__main__":
    main()
