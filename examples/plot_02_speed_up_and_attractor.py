"""
Speed-up without friction, the attractor with it (Figs 3 and 9)
===============================================================

Without friction the speed grows by the same amount every period (Proposition 1, Fig. 3); with
viscous friction every run converges to one periodic solution, the attractor (Proposition 2,
Fig. 9). :func:`rollerracer.analyze` computes both from one period of the control.
"""

import matplotlib.pyplot as plt
import numpy as np

import rollerracer as rr

fig3 = rr.preset("fig3").scenario
fig9 = rr.preset("fig9").scenario
run3, run9 = rr.simulate(fig3), rr.simulate(fig9)
a3, a9 = rr.analyze(fig3), rr.analyze(fig9)

fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
left.plot(run3.t, run3.v1, label="v1(t)")
left.plot(run3.t, a3.mean_acceleration * run3.t, "--", label="mean acceleration x t")
left.set(xlabel="t", ylabel="v1", title="Fig. 3: no friction")
left.legend()

right.plot(run9.t, run9.v1, label="v1(t) from rest")
right.axhline(a9.v1_mean, color="k", ls="--", label=f"mean on the attractor {a9.v1_mean:.3f}")
right.fill_between(run9.t, a9.v1_min, a9.v1_max, color="C1", alpha=0.15,
                   label="range on the attractor")
right.set(xlabel="t", ylabel="v1", title="Fig. 9: viscous friction")
right.legend(loc="lower right")
plt.show()

# %%
print(f"speed gain per period (fig3): {a3.speed_gain_per_period:.5f}")
print(f"Floquet multiplier (fig9): {a9.floquet_multiplier:.3e}")
gain = np.diff(np.interp(np.arange(0, 50, a3.period), run3.t, run3.v1))
print("gain of each period from the run:", np.round(gain[:4], 5))
