"""
The explorer without a browser
==============================

:class:`rollerracer.explorer.Explorer` is the interactive page of ``rollerracer explore``; in
Jupyter, the object as the last expression of a cell renders the page inline. A script can also
drive it without serving it: set a widget's value, wait for the background run, and read the
scenario, the trajectory and the ``analyze`` summary it computed. Here the friction of the
Fig. 9 racer is raised from the page's own slider.
"""

import matplotlib.pyplot as plt

from rollerracer.explorer import Explorer

app = Explorer(preset="fig9")
app.wait()
before = app.trajectory
app.param_widgets["k1"].value = 0.5
app.wait()
after = app.trajectory
print(app.scenario.label, "| error:", app.error)

fig, (ax_path, ax_v1) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
for run, label in ((before, "preset fig9"), (after, app.scenario.label)):
    ax_path.plot(run.x, run.y, lw=0.7, label=label)
    ax_v1.plot(run.t, run.v1, lw=0.7)
ax_path.set(xlabel="x", ylabel="y", aspect="equal", title="path of P")
ax_path.legend(fontsize="small")
ax_v1.set(xlabel="t", ylabel="v1")
plt.show()

# %%
# The page's ``analyze`` summary is the library's :class:`rollerracer.analysis.AnalysisResult`:
summary = app.summary
print(f"Floquet multiplier {summary.floquet_multiplier:.4f}, mean v1 {summary.v1_mean:.4f}")
