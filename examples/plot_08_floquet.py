"""
The Floquet multiplier against the friction
===========================================

With viscous friction the reduced equation (2.6) is linear with T-periodic coefficients; the
difference of any two solutions shrinks by the Floquet multiplier each period. Here it is
computed by :func:`rollerracer.analyze` for the Fig. 9 racer over a range of the wheel-pair
friction coefficients k1 = k2 = k, together with the mean speed on the attractor.
"""

import matplotlib.pyplot as plt
import numpy as np

import rollerracer as rr

base = rr.preset("fig9").scenario
ks = np.geomspace(0.02, 2.0, 15)
results = [rr.analyze(base.with_overrides({"k1": k, "k2": k})) for k in ks]
multiplier = [r.floquet_multiplier for r in results]
speed = [r.v1_mean for r in results]

fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
ax.semilogx(ks, multiplier, "o-", label="Floquet multiplier")
ax.set(xlabel="k1 = k2", ylabel="multiplier per period", ylim=(0, 1))
ax2 = ax.twinx()
ax2.semilogx(ks, speed, "s--", color="C1", label="mean v1 on the attractor")
ax2.set_ylabel("mean v1 on the attractor", color="C1")
ax.set_title(f"fig9 racer (k1 = k2 = {base.params.k1:g} in the paper)")
plt.show()
