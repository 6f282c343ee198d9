"""
A first simulation: the racer of Fig. 5
=======================================

A preset is one figure panel of the paper; its ``scenario`` is the whole problem (vehicle,
hinge control, initial state, horizon). :func:`rollerracer.simulate` integrates it and returns
a :class:`rollerracer.Trajectory` whose columns are numpy arrays.

Without friction the racer of Fig. 5 speeds up for ever and its path turns back and forth.
"""

import matplotlib.pyplot as plt

import rollerracer as rr

scenario = rr.preset("fig5").scenario
print(scenario.label, "|", scenario.units, "| t_end =", scenario.t_end)
traj = rr.simulate(scenario, samples=30_000)   # 125 samples per period

fig, (ax_path, ax_v1) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
ax_path.plot(traj.x, traj.y, lw=0.6)
ax_path.set(xlabel="x", ylabel="y", title="path of the hinge P")
ax_v1.plot(traj.t, traj.v1)
ax_v1.set(xlabel="t", ylabel="v1", title="speed of platform 1")
plt.show()

# %%
# The trajectory carries the unit of every column and what was run:
print(traj.column_units("v1"), traj.stats["engine"], len(traj.t), "samples")
