"""
Skidding on a Coulomb floor
===========================

The paper's knife edges hold whatever the lateral force. On a real floor a wheel pair skids
once its lateral reaction reaches mu N. The physical preset ``toy`` (a child on a ride-on
Roller Racer, SI units) given a floor with ``mu`` runs on the ``skidding`` engine: the speed
no longer grows without bound but settles at a terminal speed.
"""

import matplotlib.pyplot as plt

import rollerracer as rr

ideal = rr.preset("toy").scenario.with_overrides({"t_end": 40})
floor = ideal.with_overrides({"mu": 0.3})
run_ideal, run_floor = rr.simulate(ideal), rr.simulate(floor)
print(floor.label, "| engine:", run_floor.stats["engine"])

fig, (ax_v, ax_s) = plt.subplots(2, 1, figsize=(8, 5), sharex=True, layout="constrained")
ax_v.plot(run_ideal.t, run_ideal.v1, label="ideal knife edges")
ax_v.plot(run_floor.t, run_floor.v1, label="Coulomb floor, mu = 0.3")
ax_v.set(ylabel=f"v1 [{run_floor.column_units('v1')}]")
ax_v.legend()
ax_s.plot(run_floor.t, run_floor["slip1"], label="rear pair skids")
ax_s.plot(run_floor.t, run_floor["slip2"] + 1.5, label="front pair skids (shifted)")
ax_s.set(xlabel="t [s]", yticks=[], title="stick (low) and slip (high)")
ax_s.legend(loc="center left")
plt.show()

# %%
kinds = sorted({event.kind for event in run_floor.events})
onset = next(e.t for e in run_floor.events if e.kind == "slip_onset")
print(f"first skid at t = {onset:.2f} s; events: {kinds}, {len(run_floor.events)} in all")
