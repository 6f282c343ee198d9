"""
The hinge as a motor: torque, power and cost of transport
=========================================================

Every run carries the torque the hinge must exert to follow the gait, its power and the
energies (``torque``, ``power``, ``work``, ``dissipated``, ``kinetic_energy``).
:func:`rollerracer.analyze` gives the energy of one period at the operating point: on the
periodic attractor of the Fig. 9 racer (viscous friction) the work of the hinge equals the
energy dissipated, and the cost of transport is that work per distance travelled.
"""

import matplotlib.pyplot as plt

import rollerracer as rr

scenario = rr.preset("fig9").scenario
energy = rr.analyze(scenario).energy
# start on the attractor (v1 = Q(0) at phase 0) and draw two periods
two_periods = 2 * scenario.control.period
on_attractor = scenario.with_overrides({"v1_0": energy["v1_start"], "t_end": two_periods})
traj = rr.simulate(on_attractor, samples=801)

fig, (ax_tau, ax_p) = plt.subplots(2, 1, figsize=(8, 5), sharex=True, layout="constrained")
ax_tau.plot(traj.t, traj["torque"])
ax_tau.set(ylabel="torque tau", title="Fig. 9 gait on its attractor, two periods")
ax_p.plot(traj.t, traj["power"], color="C1")
ax_p.axhline(energy["mean_power"], color="k", ls="--", label="mean power")
ax_p.set(xlabel="t", ylabel="power tau dphi/dt")
ax_p.legend()
plt.show()

# %%
for key in ("work", "dissipated", "positive_work", "peak_torque", "rms_torque", "distance",
            "cost_of_transport"):
    print(f"{key:>18}: {energy[key]:.4f}")
