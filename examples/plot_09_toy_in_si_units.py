"""
The physical toy racer in SI units
==================================

The paper's presets are dimensionless. ``toy`` is a real vehicle: a child of about 18 kg on a
ride-on Roller Racer, given by masses, lengths and central moments
(:class:`rollerracer.PhysicalParams`), with a 1 Hz gait of 29 degrees. Its runs, analyses and
files are in SI units, and every column says its unit.
"""

import matplotlib.pyplot as plt

import rollerracer as rr

toy = rr.preset("toy").scenario
print(toy.vehicle)
print("reduced parameters of (2.6):", toy.params)

run = rr.simulate(toy.with_overrides({"t_end": 20}), samples=4001)
fig, axes = plt.subplots(1, 3, figsize=(12, 3.6), layout="constrained")
for ax, column in zip(axes, ("v1", "torque", "power"), strict=True):
    ax.plot(run.t, run[column], lw=0.8)
    ax.set(xlabel="t [s]", ylabel=f"{column} [{run.column_units(column)}]")
fig.suptitle(f"{toy.label}: speed, hinge torque and power of the rider")
plt.show()

# %%
result = rr.analyze(toy)
units = result.units()
print(f"speed gain per period: {result.speed_gain_per_period:.4f} {units['speed_gain_per_period']}")
