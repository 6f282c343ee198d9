"""Chains (issue 19): the generated code against the same equations lambdified by SymPy.

Run from the repository root:

    python benchmarks/bench_chains.py                  # 1000 periods of the 5-platform chain
    python benchmarks/bench_chains.py --periods 20     # shorter

What is measured, in one run:

1. A 5-platform chain, one prescribed joint (harmonic, period pi) and three passive joints with
   stiffness and damping, viscous wheel friction, from v1 = 0.5, over ``--periods`` periods
   (1001 samples, DOP853, rtol 1e-10, atol 1e-12): ``simulate_chain`` with the package's
   generated code (monomials times parameter combinations, shared subexpressions), against the
   same run with the derivation's matrices ``sympy.lambdify``-ed (numpy, no cse) in place of
   the generated functions -- the same KKT solve and solver, so the ratio is that of the
   evaluation of the equations. The two runs' end points are compared.
2. The kinematic three-link snake over 10 cycles of its gait (the same two variants; each run
   first checks the gait against the singular shapes, 4096 samples).
3. The derivation of a new shape (N = 5, 8) from nothing: SymPy time (not cached).

Times are CPU seconds of this process (time.process_time, one thread) and wall seconds.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import tempfile
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("ROLLERRACER_CACHE_DIR", tempfile.mkdtemp(prefix="bench-chains-"))

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import sympy as sp  # noqa: E402

from rollerracer.chain import Chain, Joint, Platform  # noqa: E402
from rollerracer.controls import Fourier, Harmonic  # noqa: E402
from rollerracer.engines.chain import simulate_chain  # noqa: E402
from rollerracer.model.chain import ChainModel  # noqa: E402
from rollerracer.symbolic import chain as derivation  # noqa: E402


def timed(func, *args, **kwargs):
    wall, cpu = time.perf_counter(), time.process_time()
    out = func(*args, **kwargs)
    return out, time.process_time() - cpu, time.perf_counter() - wall


def five() -> Chain:
    platforms = []
    n = 5
    for i in range(n):
        platforms.append(Platform(
            mass=2.0 + 0.5 * i, inertia=0.15 + 0.05 * i, wheel=0.3 - 0.05 * i,
            com=0.1 + 0.07 * i, front=None if i == 0 else 0.35 + 0.02 * i,
            rear=None if i == n - 1 else -0.25 - 0.03 * i, half_track=0.1 + 0.01 * i,
            wheel_radius=0.05, kappa=2e-4 * (i + 1)))
    joints = [Joint("prescribed", Harmonic(alpha=0.5, Omega=2.0))] + \
        [Joint("passive", stiffness=1.5, damping=0.2)] * 3
    return Chain(platforms, joints)


def snake() -> Chain:
    links = [Platform(1.0, 0.1, wheel=0.0, com=0.0, rear=-0.5),
             Platform(1.0, 0.1, front=0.5, wheel=0.0, com=0.0, rear=-0.5),
             Platform(1.0, 0.1, front=0.5, wheel=0.0, com=0.0)]
    gait = (Fourier(Omega=1.0, a0=0.8, cos=(0.5,)), Harmonic(alpha=0.5, Omega=1.0, beta=-0.8))
    return Chain(links, [Joint("prescribed", g) for g in gait])


def lambdified(chain: Chain):
    """The derivation's matrices as ``sympy.lambdify`` functions, in the model's calling
    convention (the parameter vector stands for the coefficients)."""
    d = derivation.derive_chain(*chain.shape)
    trig = {c: sp.cos(t) for (c, _), t in zip(d.cos_sin, d.q[2:], strict=False)}
    trig.update({s: sp.sin(t) for (_, s), t in zip(d.cos_sin, d.q[2:], strict=False)})
    q, dq, p = sp.Matrix(d.q), sp.Matrix(d.dq), sp.Matrix(d.parameters)
    A = sp.lambdify((q, p), d.A.xreplace(trig), "numpy")
    dyn = sp.lambdify((q, dq, p), [d.M.xreplace(trig), d.h.xreplace(trig),
                                   d.a_bias.xreplace(trig), d.D.xreplace(trig)], "numpy")

    def constraints(qv, pv):
        return np.asarray(A(qv, pv), dtype=float)

    def dynamics(qv, dqv, pv):
        M, h, a, D = dyn(qv, dqv, pv)
        return (np.asarray(M, dtype=float), np.asarray(h, dtype=float).ravel(),
                np.asarray(a, dtype=float).ravel(), np.asarray(D, dtype=float))

    return constraints, dynamics, lambda pv: pv


def compare(chain: Chain, t_end: float, label: str, **state) -> None:
    generated = ChainModel(chain)
    baseline = ChainModel(chain, evaluate=lambdified(chain))
    options = dict(samples=1001, rtol=1e-10, atol=1e-12, max_steps=10**8, **state)
    ours, cpu_g, wall_g = timed(simulate_chain, chain, t_end, model=generated, **options)
    ref, cpu_l, wall_l = timed(simulate_chain, chain, t_end, model=baseline, **options)
    end = np.array([ours["x"][-1], ours["y"][-1]])
    gap = np.linalg.norm(end - np.array([ref["x"][-1], ref["y"][-1]])) / np.linalg.norm(end)
    print(f"| {label} | {ours.stats['steps']} | {cpu_g:.2f} ({wall_g:.2f}) | "
          f"{cpu_l:.2f} ({wall_l:.2f}) | {cpu_l / cpu_g:.1f}x | {gap:.1e} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=int, default=1000)
    args = parser.parse_args()
    print(f"Machine: {platform.processor() or platform.machine()}, Python "
          f"{platform.python_version()}, numpy {np.__version__}, SciPy {scipy.__version__}, "
          f"SymPy {sp.__version__}; load average {os.getloadavg()[0]:.1f}\n")
    print("| run | steps | generated CPU s (wall) | lambdified CPU s (wall) | CPU ratio | "
          "end-point gap |")
    print("|---|---|---|---|---|---|")
    chain = five()
    compare(chain, args.periods * math.pi, f"N = 5, {args.periods} periods", v1=0.5,
            phi={2: 0.1, 3: -0.1, 4: 0.1})
    compare(snake(), 20 * math.pi, "snake, 10 cycles")
    print("\n| derivation of a new shape | CPU s (wall) |\n|---|---|")
    for n in (5, 8):
        derivation.derive_chain.cache_clear()
        _, cpu, wall = timed(derivation.generate_source, n)
        print(f"| N = {n} | {cpu:.2f} ({wall:.2f}) |")


if __name__ == "__main__":
    main()
