"""
Planar motion: the turning law
==============================

Without friction and with beta = 0 the racer of Figs 5-6 does not go straight: its per-period
displacement turns back and forth, ever more slowly as it speeds up. The turns come when the
heading swing between the two instants where the platforms are aligned grows by 2 pi
(``docs/analysis.md``, "The turning law"). :func:`rollerracer.analysis.turning_law` gives this
law in closed form from one period; it is compared here with the turns of a direct run.
"""

import matplotlib.pyplot as plt
import numpy as np

import rollerracer as rr
from rollerracer.analysis import turn_times_from_positions, turning_law

scenario = rr.preset("fig5").scenario.with_overrides({"t_end": 2500})
pm = rr.period_map(rr.Model(scenario.params), scenario.control)
law = turning_law(pm)
predicted = law.turn_times(scenario.t_end, scenario.state.v1, order=2)

T = scenario.control.period
run = rr.simulate(scenario, t_eval=np.arange(0.0, scenario.t_end, T))  # the period starts
observed = turn_times_from_positions(run.x + 1j * run.y, T)

fig, ax = plt.subplots(figsize=(9, 4), layout="constrained")
ax.plot(run.x, run.y, ".", ms=1.5, label="P at the period starts")
for t in observed:
    i = int(round(t / T))
    ax.plot(run.x[i], run.y[i], "rv")
ax.set(xlabel="x", ylabel="y", title="fig5: turns of the direct run (red)")
ax.legend()
plt.show()

# %%
print(f"turn-speed spacing {law.speed_spacing:.3f}, turn-time spacing {law.time_spacing:.2f}")
for t_run, t_law in zip(observed, predicted, strict=False):
    print(f"turn at t = {t_run:9.3f} (run)  {t_law:9.3f} (turning law, order 2)")
