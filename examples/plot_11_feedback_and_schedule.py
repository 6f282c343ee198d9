"""
A schedule of gaits and a feedback governor
===========================================

A :class:`rollerracer.controls.Schedule` strings gaits together (each for some periods or a
duration), joined by C2 blends so that phi, phi' and phi'' stay continuous. A
:class:`rollerracer.controls.Feedback` control calls a Python policy with the measured state
at decision instants; the trajectory's control is then the realised schedule, which replays
the run. Here a governor holds the hinge straight (coasting, slowed down by a little viscous
friction) whenever the Fig. 3 racer is faster than 2, and pumps again below 1.2.
"""

import matplotlib.pyplot as plt

import rollerracer as rr
from rollerracer.controls import Feedback, Harmonic, Hold, Schedule, Segment

s = rr.preset("fig3").scenario.with_overrides({"k1": 0.01, "k2": 0.01, "t_end": 150})
pump = s.control
schedule = Schedule((Segment(pump, periods=3), Segment(Hold(0.0), duration=10.0),
                     Segment(Harmonic(alpha=0.5, Omega=2.0), periods=4)))
planned = rr.simulate(s.replace(control=schedule).with_overrides({"t_end": 60}), samples=3001)


def governor(m):
    """Coast above v1 = 2, pump below v1 = 1.2, otherwise keep the current gait."""
    if m.v1 > 2.0 and not isinstance(m.gait, Hold):
        return Hold(0.0)
    if m.v1 < 1.2 and isinstance(m.gait, Hold):
        return pump
    return None


governed = rr.simulate(s.replace(control=Feedback(governor, initial=pump, every=2.0)),
                       samples=3001)
decisions = [e for e in governed.events if e.kind == "decision"]

fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex="col", layout="constrained")
for column, (run, title) in enumerate(((planned, "a planned schedule"),
                                       (governed, "a feedback governor"))):
    axes[0, column].plot(run.t, run.phi)
    axes[0, column].set(ylabel="phi", title=title)
    axes[1, column].plot(run.t, run.v1, color="C1")
    axes[1, column].set(xlabel="t", ylabel="v1")
axes[1, 1].axhspan(1.2, 2.0, color="grey", alpha=0.15)
plt.show()

# %%
print(len(decisions), "decisions; the realised control has",
      len(governed.control.segments), "segments")
