"""Vectorised grid of parameter points vs a per-point loop (frictionless quantities).

Run from the repository root:

    python benchmarks/bench_grid.py               # 10^5 points, loop over 300 points
    python benchmarks/bench_grid.py --points 20000 --loop 100

10^5 random points around the fig5 set (J1, J2, M, c1, c2, delta, eps drawn uniformly in
ranges where S1 = c1 cos(phi) + c2 stays away from 0 under phi = sin(t)/3), the frictionless
quantities (multiplier, gain, K1, K2, <G1>, rotation) by ``grid_quantities`` (adaptive nodes,
tolerance 1e-13) in one call, against a Python loop that builds the Chebyshev period map of
each point (``period_map``) on the first ``--loop`` points, extrapolated to all points. The
loop's values also check the grid's: the largest relative difference is reported.

Times are CPU seconds of this process (one thread) and wall seconds.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import rollerracer as rr  # noqa: E402
from rollerracer.analysis import period_map  # noqa: E402
from rollerracer.analysis.grid import FRICTIONLESS, grid_quantities  # noqa: E402
from rollerracer.model import Model  # noqa: E402


def points(n: int, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return dict(J1=rng.uniform(10, 40, n), J2=rng.uniform(0, 6, n), M=rng.uniform(1, 5, n),
                c1=rng.uniform(1, 3, n), c2=rng.uniform(1.5, 3, n),
                delta=rng.uniform(-10, 10, n), eps=rng.uniform(-2, 2, n))  # fmt: skip


def per_point(params, control):
    pm = period_map(Model(params), control)
    T = pm.period
    gain = pm.multiplier * pm.forcing_gain
    K1, K2 = float(pm.K1(T)), float(pm.K2(T))
    return dict(multiplier=pm.multiplier, gain=gain, K1=K1, K2=K2, G1_mean=gain * K1 / T**2,
                rotation=K2)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=100_000)
    parser.add_argument("--loop", type=int, default=300)
    args = parser.parse_args()
    control = rr.preset("fig5").control
    values = points(args.points)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, numpy {np.__version__}, "
          f"load average {os.getloadavg()[0]:.1f} at start\n")
    grid_quantities({k: v[:100] for k, v in values.items()}, control, FRICTIONLESS)  # warm-up

    best = None
    for _ in range(3):
        wall, cpu = time.perf_counter(), time.process_time()
        result = grid_quantities(values, control, FRICTIONLESS)
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
        if best is None or cpu < best[0]:
            best = (cpu, wall)
    grid_cpu, grid_wall = best

    wall, cpu = time.perf_counter(), time.process_time()
    worst = 0.0
    for i in range(args.loop):
        expected = per_point(result.params.point(i), control)
        for name, want in expected.items():
            got = float(getattr(result, name)[i])
            worst = max(worst, abs(got - want) / max(1.0, abs(want)))
    loop_cpu, loop_wall = time.process_time() - cpu, time.perf_counter() - wall
    loop_total = loop_cpu / args.loop * args.points

    nodes, counts = np.unique(result.nodes, return_counts=True)
    print("| method | points | CPU s (wall) | points / s (CPU) |")
    print("|---|---|---|---|")
    print(f"| grid_quantities (one call; best of 3) | {args.points} | {grid_cpu:.3f} "
          f"({grid_wall:.3f}) | {args.points / grid_cpu:.3g} |")
    print(f"| per-point period_map loop | {args.loop} | {loop_cpu:.3f} ({loop_wall:.3f}) "
          f"| {args.loop / loop_cpu:.3g} |")
    print(f"| per-point loop, extrapolated | {args.points} | {loop_total:.0f} | — |")
    print(f"\nspeed-up (CPU): {loop_total / grid_cpu:.0f}x; nodes used: "
          + ", ".join(f"{n}: {c}" for n, c in zip(nodes, counts, strict=True))
          + f"; valid points: {int(result.valid.sum())}; largest relative difference from the "
          f"loop on {args.loop} points: {worst:.1e}")
    print(f"load average {os.getloadavg()[0]:.1f} at end")


if __name__ == "__main__":
    main()
