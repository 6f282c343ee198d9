"""
A regime map from a small study
===============================

A study is a TOML text: a base preset, axes to vary and quantities from the catalogue
(:func:`rollerracer.studies.quantity_names`). :func:`rollerracer.studies.run_study` computes it
into a Zarr store (here serially, in this process: no cluster), and
:func:`rollerracer.plotting.maps.plot_map` draws a regime map of it: the speed gained per
period by the frictionless Fig. 5 racer over the amplitude and the offset of its gait, with the
boundary where the mean growth rate of omega vanishes.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from rollerracer.plotting.maps import plot_map
from rollerracer.studies import loads_study, open_study, run_study

study = loads_study("""
base = "fig5"
quantities = ["speed_gain_per_period", "mean_G1"]
[axes]
alpha = { linspace = [0.1, 1.2, 23] }
beta = { linspace = [-0.6, 0.6, 25] }
""")
with tempfile.TemporaryDirectory() as folder:
    store = Path(folder) / "study.zarr"
    report = run_study(study, store, serial=True, progress=False)
    ds = open_study(store).load()

print(report)
fig, ax = plt.subplots(figsize=(6, 4.5), layout="constrained")
plot_map(ds, "alpha", "beta", "speed_gain_per_period", ax=ax)
plt.show()
