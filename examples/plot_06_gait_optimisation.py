"""
Gait optimisation
=================

:func:`rollerracer.studies.optimize.optimize_gait` looks for the periodic gait
phi(t) = a0 + sum (C_n cos n Omega t + S_n sin n Omega t) that gains the most speed per period
without friction, under a bound on ``|phi|`` and on the stroke speed ``|phi'|``, and compares it
with the best harmonic gait alpha sin(Omega t) + beta of the same bounds. Two harmonics and a
few starts keep this example quick.
"""

import matplotlib.pyplot as plt
import numpy as np

import rollerracer as rr
from rollerracer.studies.optimize import optimize_gait

base = rr.preset("fig5")
result = optimize_gait(base.scenario.params, 1.0, "speed_gain", harmonics=2, phi_max=1.0,
                       dphi_max=1.0, starts=3, seed=0)
print(result.table())

t = np.linspace(0.0, 2 * np.pi, 400)
fig, (ax_phi, ax_v) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
ax_phi.plot(t, result.control.phi(t), label=f"best Fourier, gain {result.value:.4f}")
ax_phi.plot(t, result.harmonic.phi(t), "--",
            label=f"best harmonic, gain {result.harmonic_value:.4f}")
ax_phi.set(xlabel="t (one period)", ylabel="phi", title="the gaits")
ax_phi.legend()
for control, style in ((result.control, "-"), (result.harmonic, "--")):
    run = rr.simulate(base.scenario.replace(control=control).with_overrides({"t_end": 60}))
    ax_v.plot(run.t, run.v1, style)
ax_v.set(xlabel="t", ylabel="v1", title="speed from rest, fig5 racer")
plt.show()
