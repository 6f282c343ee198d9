"""
The paper's printed formulas against the derived ones
=====================================================

``rollerracer.symbolic`` derives the equations of motion from the positions of the parts; the
formulas as printed in the paper are kept in ``rollerracer.symbolic.paper`` only to be
compared. The printed right-hand side of (2.6) agrees with the derivation (here at random
points, to round-off); the printed law (3.2) of the frictionless speed-up,
v1 = (k/P) t + f, has the wrong sign of its linear term: the speed grows like -(k/P) t.
"""

import matplotlib.pyplot as plt
import numpy as np
import sympy as sp

import rollerracer as rr
from rollerracer.symbolic import paper
from rollerracer.symbolic.printing import sympy_expressions

derived = sympy_expressions()["dv1"]
symbols = sorted(derived.free_symbols | paper.DV1.free_symbols, key=str)
f_derived = sp.lambdify(symbols, derived, "numpy")
f_printed = sp.lambdify(symbols, paper.DV1, "numpy")
rng = np.random.default_rng(1)
values = [rng.uniform(-0.5, 0.5, 1000) if str(s) == "phi" else rng.uniform(0.5, 2.0, 1000)
          for s in symbols]                                  # |phi| < 0.5 keeps S1 > 0
a, b = f_derived(*values), f_printed(*values)
print(f"(2.6): largest relative difference = {np.max(np.abs(a - b) / np.abs(a)):.1e}")

# %%
# (3.2): the run of Fig. 3 against the printed and the derived linear growth
scenario = rr.preset("fig3").scenario
run = rr.simulate(scenario)
k = rr.analyze(scenario).k
mean_inverse_p = rr.analyze(scenario).mean_acceleration / -k     # <1/P>
fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
ax.plot(run.t, run.v1, label="v1(t), integrated")
ax.plot(run.t, -k * mean_inverse_p * run.t, "--", label="derived: -k <1/P> t")
ax.plot(run.t, k * mean_inverse_p * run.t, ":", label="printed (3.2): +k <1/P> t")
ax.set(xlabel="t", ylabel="v1", title=f"fig3: k = {k:.4f}")
ax.legend()
plt.show()
