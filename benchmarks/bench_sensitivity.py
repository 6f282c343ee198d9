"""Forward sensitivities (issue 21): the cost of a run with 10 sensitivities against without.

Run from the repository root:

    python benchmarks/bench_sensitivity.py              # fig9 and toy, 3 repeats each
    python benchmarks/bench_sensitivity.py --repeats 1

For each problem, in the same process: ``simulate(scenario, engine="ode", rtol=1e-10)``
without sensitivities (the baseline) and with 10 of them (body, control and initial-state
parameters), the best of ``--repeats`` CPU times (time.process_time, one thread) of each, the
ratio, and the solver's steps and right-hand-side evaluations of both (the error control of
the joint system covers the sensitivities, so it may take more steps).  The issue's target
is a ratio of at most 4.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import scipy  # noqa: E402

import rollerracer as rr  # noqa: E402

PROBLEMS = {
    "fig9": (rr.preset("fig9").scenario,
             ["J1", "J2", "M", "c1", "c2", "delta", "eps", "k1", "alpha", "v1_0"]),
    "toy (kappa1 = 0.02, kappa2 = 0.01)": (
        rr.preset("toy").scenario.with_overrides({"kappa1": 0.02, "kappa2": 0.01}),
        ["m1", "m2", "a1", "c1", "I1", "I2", "kappa1", "kappa2", "alpha", "v1_0"]),
}


def best_cpu(func, repeats):
    best, out = float("inf"), None
    for _ in range(repeats):
        cpu = time.process_time()
        out = func()
        best = min(best, time.process_time() - cpu)
    return best, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print(f"Python {platform.python_version()}, numpy {np.__version__}, "
          f"SciPy {scipy.__version__}, load {os.getloadavg()[0]:.1f}")
    print("| problem | t_end | CPU s without | steps, nfev | CPU s with 10 | steps, nfev "
          "| ratio |")
    print("|---|---|---|---|---|---|---|")
    for label, (scenario, names) in PROBLEMS.items():
        def plain(scenario=scenario):
            return rr.simulate(scenario, engine="ode", rtol=1e-10)

        def sens(scenario=scenario, names=names):
            return rr.simulate(scenario, engine="ode", rtol=1e-10, sensitivities=names)

        t0, r0 = best_cpu(plain, args.repeats)
        t1, r1 = best_cpu(sens, args.repeats)
        print(f"| {label} | {scenario.t_end:g} | {t0:.3f} | {r0.stats['steps']}, "
              f"{r0.nfev} | {t1:.3f} | {r1.stats['steps']}, {r1.nfev} | {t1 / t0:.2f} |")


if __name__ == "__main__":
    main()
