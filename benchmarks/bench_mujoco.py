"""The racer in MuJoCo against the package's exact model (issue 22).

Run from the repository root (needs the ``mujoco`` extra):

    python benchmarks/bench_mujoco.py            # about 5 minutes; writes benchmarks/mujoco/
    python benchmarks/bench_mujoco.py --quick    # shorter horizons, fewer timesteps

The toy preset's gait (phi = 0.5 sin 2 pi t) from rest, in one process:

1. the exact model: the package's ODE engine at rtol 1e-12 (the prescribed angle, knife edges);
2. MuJoCo on the exported model (``rollerracer.export.mjcf``), stepped by ``mujoco.rollout``
   (the C loop; controls precomputed at each step's midpoint): error of speed v1, heading psi
   and path P against (1) over timesteps 1e-2 ... 1e-4 s and the integrators Euler,
   implicitfast and RK4; then a small search at dt = 1e-3 s over the contact softness
   (solref, solimp), the friction cone and impratio, the no-slip solver, the friction
   coefficient, torsional and rolling friction (condim 4, 6) and the hinge servo's stiffness;
   the best setting again over the timesteps;
3. the wheels' lateral creep per period (velocimeters at C1, C2);
4. the long run (60 periods): does the frictionless speed-up (the speed gain per period of
   Proposition 1) appear in MuJoCo, and when does it depart; on a Coulomb floor mu = 0.3 the
   package's skidding engine with the normal loads MuJoCo's contacts carry;
5. the CPU time of each side at matched accuracy: the cheapest package run (ODE engine, or
   the periodic engine, over their tolerances) whose path error is at most MuJoCo's;
6. MuJoCo's position actuator against the package's servo engine at the same kp, kd.

Times are CPU seconds of this process (time.process_time). Everything the docs quote is in
``results.json`` / ``results.md`` (tables and the conclusions, computed here) and two plots.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import rollerracer as rr  # noqa: E402
from rollerracer.controls import Servo  # noqa: E402
from rollerracer.engines.skidding import normal_loads  # noqa: E402
from rollerracer.export import mjcf  # noqa: E402
from rollerracer.friction import Coulomb  # noqa: E402

SAMPLE_DT = 0.01  # s: the comparison grid (100 samples per period)
DEPART = 0.05  # relative difference of the period-end speed that counts as departed
TIMESTEPS = (1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4)
QUICK_TIMESTEPS = (1e-2, 1e-3, 1e-4)
INTEGRATORS = ("Euler", "implicitfast", "RK4")
#: the search at the smallest timestep: name -> changes of mjcf.Options (or "mu")
STIFF = {"solref": (0.001, 1.0), "solimp": (0.99, 0.999, 0.001), "impratio": 10.0,
         "noslip_iterations": 10}
VARIANTS = {
    "default": {},
    "solref 0.001": {"solref": (0.001, 1.0)},
    "solref 0.005": {"solref": (0.005, 1.0)},
    "solref 0.05": {"solref": (0.05, 1.0)},
    "solimp 0.99 0.999": {"solimp": (0.99, 0.999, 0.001)},
    "impratio 10": {"impratio": 10.0},
    "noslip 10": {"noslip_iterations": 10},
    "pyramidal cone": {"cone": "pyramidal"},
    "condim 4, torsional 0.01": {"condim": 4, "torsional": 0.01},
    "condim 6, rolling 1e-3": {"condim": 6, "torsional": 0.01, "rolling": 1e-3},
    "mu 0.5": {"mu": 0.5},
    "mu 2": {"mu": 2.0},
    "servo 300 rad/s": {"hinge_frequency": 300.0},
    "noslip 50": {"noslip_iterations": 50},
    "stiffest (solref 0.001, solimp 0.99 0.999, impratio 10, noslip 10)": STIFF,
}


def cpu(func, *args, **kwargs):
    start = time.process_time()
    out = func(*args, **kwargs)
    return out, time.process_time() - start


# -- the two sides ---------------------------------------------------------------------------
def exact(scenario, horizon, rtol=1e-12, engine="ode"):
    """The package's run on the comparison grid: (dict of arrays, CPU s)."""
    t = np.arange(round(horizon / SAMPLE_DT) + 1) * SAMPLE_DT
    options = {"rtol": rtol} if engine != "ode" else {"rtol": rtol, "atol": rtol * 1e-2}
    run, seconds = cpu(rr.simulate, scenario.replace(t_end=horizon), t_eval=t, engine=engine,
                       **options)  # fmt: skip
    return {"t": t, "v1": run.v1, "psi": run.psi, "x": run.x, "y": run.y, "phi": run.phi}, seconds


def mujoco_run(scenario, horizon, options, mu=None):
    """MuJoCo on the exported model from its keyframe: samples on the grid, the lateral creep
    per period, the mean normal loads of the pairs, CPU s of the stepping."""
    import mujoco
    from mujoco import rollout

    if mu is not None:
        scenario = scenario.replace(floor=Coulomb(mu=mu, gravity=mjcf.DEFAULT_GRAVITY))
    model = mujoco.MjModel.from_xml_string(mjcf.mjcf(scenario, options))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state, spec)
    dt = model.opt.timestep
    steps = round(horizon / dt)
    stride = round(SAMPLE_DT / dt)
    period = scenario.control.reference.period if isinstance(scenario.control, Servo) \
        else scenario.control.period
    control = scenario.control
    ctrl = mjcf.reference(control, (np.arange(steps) + 0.5) * dt, options)
    samples, creep = [state.copy()], np.zeros((2, math.ceil(horizon / period - 1e-9)))
    lateral = (model.sensor("velocity1").adr[0] + 1, model.sensor("velocity2").adr[0] + 1)
    seconds, chunk = 0.0, 20_000 - 20_000 % stride
    for start in range(0, steps, chunk):
        n = min(chunk, steps - start)
        (states, sensors), used = cpu(rollout.rollout, model, data, state,
                                      ctrl[start:start + n].reshape(1, n, 1))  # fmt: skip
        seconds += used
        states, sensors = states[0], sensors[0]
        state = states[-1].copy()
        samples.extend(states[stride - 1::stride])
        index = np.minimum(((start + np.arange(n)) * dt / period + 1e-9).astype(int),
                           creep.shape[1] - 1)  # fmt: skip
        for pair in (0, 1):
            np.add.at(creep[pair], index, np.abs(sensors[:, lateral[pair]]) * dt)
    states = np.array(samples)
    qpos, qvel = states[:, 1:1 + model.nq], states[:, 1 + model.nq:1 + model.nq + model.nv]
    w, z = qpos[:, 3], qpos[:, 6]
    qx, qy = qpos[:, 4], qpos[:, 5]
    psi = np.unwrap(np.arctan2(2 * (w * z + qx * qy), 1 - 2 * (qy**2 + z**2)))
    v1 = qvel[:, 0] * np.cos(psi) + qvel[:, 1] * np.sin(psi)
    finite = bool(np.all(np.isfinite(states)))
    return {"t": states[:, 0], "v1": v1, "psi": psi, "x": qpos[:, 0], "y": qpos[:, 1],
            "phi": qpos[:, model.joint("hinge").qposadr[0]], "creep": creep,
            "loads": loads(mujoco, model, data, states[:: max(1, len(states) // 200)],
                           lambda t: float(mjcf.reference(control, t + dt / 2, options))),
            "cpu": seconds, "steps": steps, "finite": finite}  # fmt: skip


def loads(mujoco, model, data, states, ctrl):
    """Mean normal force on each wheel pair over the given states (MuJoCo's contacts), with the
    actuator input ``ctrl(t)`` of the step that starts there (the accelerations, hence the
    soft contacts' forces, depend on it)."""
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    pair_of = {model.geom(f"wheel{p}{s}").id: p - 1 for p in (1, 2) for s in (1, 2)}
    total, force = np.zeros(2), np.zeros(6)
    for row in states:
        if not np.all(np.isfinite(row)):
            return [math.nan, math.nan]
        mujoco.mj_setState(model, data, row, spec)
        data.ctrl[0] = ctrl(row[0])
        mujoco.mj_forward(model, data)
        for i in range(data.ncon):
            contact = data.contact[i]
            wheel = contact.geom1 if contact.geom1 in pair_of else contact.geom2
            mujoco.mj_contactForce(model, data, i, force)
            total[pair_of[wheel]] += force[0]
    return (total / len(states)).tolist()


def errors(run, ref):
    """Max errors over the run: speed (relative to max |v1|), heading (rad), path (relative to
    the exact path length), and the end point (m)."""
    n = min(len(run["t"]), len(ref["t"]))
    if not run.get("finite", True):
        return {"speed": math.inf, "heading": math.inf, "path": math.inf, "end": math.inf}
    dx, dy = run["x"][:n] - ref["x"][:n], run["y"][:n] - ref["y"][:n]
    length = float(np.sum(np.hypot(np.diff(ref["x"][:n]), np.diff(ref["y"][:n]))))
    return {
        "speed": float(np.max(np.abs(run["v1"][:n] - ref["v1"][:n])) / np.max(np.abs(ref["v1"]))),
        "heading": float(np.max(np.abs(run["psi"][:n] - ref["psi"][:n]))),
        "path": float(np.max(np.hypot(dx, dy)) / length),
        "end": float(math.hypot(dx[-1], dy[-1])),
    }


def period_speeds(run, period):
    """v1 at the period ends 0, T, 2T, ..."""
    every = round(period / SAMPLE_DT)
    return np.asarray(run["v1"][::every])


def departure(speeds, exact_speeds):
    """The first period whose end speed differs from the exact one by more than DEPART
    (relative), or None."""
    n = min(len(speeds), len(exact_speeds))
    for k in range(1, n):
        if not abs(speeds[k] - exact_speeds[k]) <= DEPART * abs(exact_speeds[k]):
            return k
    return None


# -- the study -------------------------------------------------------------------------------
def sweep(scenario, ref, horizon, timesteps, integrators, base):
    rows = []
    for integrator in integrators:
        for dt in timesteps:
            options = base.replace(timestep=dt, integrator=integrator)
            run = mujoco_run(scenario, horizon, options, mu=None)
            rows.append({"integrator": integrator, "dt": dt, **errors(run, ref),
                         "cpu": run["cpu"], "creep": creep_summary(run)})  # fmt: skip
            print(f"  {integrator:12s} dt {dt:.0e}: path {rows[-1]['path']:.2e} "
                  f"cpu {run['cpu']:.2f} s", flush=True)
    return rows


def creep_summary(run):
    """Mean lateral creep per period of each pair, mm (periods 2 ... end)."""
    c = run["creep"][:, 1:] if run["creep"].shape[1] > 1 else run["creep"]
    return [float(1e3 * np.mean(c[0])), float(1e3 * np.mean(c[1]))]


def search(scenario, ref, horizon, integrator, dt):
    rows = []
    for name, changes in VARIANTS.items():
        changes = dict(changes)
        mu = changes.pop("mu", None)
        options = mjcf.Options(timestep=dt, integrator=integrator, **changes)
        run = mujoco_run(scenario, horizon, options, mu=mu)
        rows.append({"variant": name, **errors(run, ref), "cpu": run["cpu"],
                     "creep": creep_summary(run)})  # fmt: skip
        print(f"  {name:26s}: path {rows[-1]['path']:.2e}", flush=True)
    return rows


def package_costs(scenario, ref, horizon):
    rows = []
    for engine, tolerances in (("ode", (1e-3, 1e-4, 1e-6, 1e-8, 1e-10)),
                               ("periodic", (1e-3, 1e-6, 1e-10))):  # fmt: skip
        for rtol in tolerances:
            run, seconds = exact(scenario, horizon, rtol=rtol, engine=engine)
            rows.append({"engine": engine, "rtol": rtol, **errors(run, ref), "cpu": seconds})
    return rows


def chosen_rows(rows):
    """Per integrator and settings: the run at the smallest timestep (converged), the one of
    least error, and the cheapest whose error is within 10 % of the converged one."""
    out = []
    for key in sorted({(r["integrator"], r.get("settings", "default")) for r in rows}):
        group = [r for r in rows if (r["integrator"], r.get("settings", "default")) == key
                 and math.isfinite(r["path"])]
        if not group:
            continue
        converged = min(group, key=lambda r: r["dt"])
        near = max((r for r in group if abs(r["path"] - converged["path"])
                    <= 0.1 * converged["path"]), key=lambda r: r["dt"])  # fmt: skip
        picks = {}
        for label, pick in (("converged (smallest dt)", converged),
                            ("least error", min(group, key=lambda r: r["path"])),
                            ("cheapest near converged", near)):  # fmt: skip
            picks.setdefault(id(pick), (pick, []))[1].append(label)
        out += [dict(pick, pick=" / ".join(labels)) for pick, labels in picks.values()]
    return out


def matched(mujoco_rows, package_rows):
    """For the chosen MuJoCo runs: the cheapest package run with a path error at most MuJoCo's."""
    out = []
    for row in chosen_rows(mujoco_rows):
        if not math.isfinite(row["path"]):
            continue
        for engine in ("ode", "periodic"):
            fit = [p for p in package_rows if p["engine"] == engine and p["path"] <= row["path"]]
            if fit:
                best = min(fit, key=lambda p: p["cpu"])
                out.append({"mujoco": f"{row['integrator']}, {row.get('settings', 'default')}, "
                                      f"dt {row['dt']:.0e}",
                            "mujoco_path": row["path"], "mujoco_cpu": row["cpu"],
                            "engine": engine, "rtol": best["rtol"], "package_path": best["path"],
                            "package_cpu": best["cpu"],
                            "ratio": row["cpu"] / max(best["cpu"], 1e-9),
                            "pick": row["pick"]})  # fmt: skip
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short horizons, 3 timesteps")
    parser.add_argument("--out", type=Path, default=Path(__file__).parent / "mujoco")
    args = parser.parse_args()
    import mujoco

    args.out.mkdir(parents=True, exist_ok=True)
    toy = rr.preset("toy").scenario
    horizon = 5.0 if args.quick else 20.0
    long_horizon = 20.0 if args.quick else 60.0
    timesteps = QUICK_TIMESTEPS if args.quick else TIMESTEPS
    results = {"machine": {"cpu": platform.processor() or platform.machine(),
                           "python": platform.python_version(), "mujoco": mujoco.__version__,
                           "numpy": np.__version__},
               "command": "python benchmarks/bench_mujoco.py" + (" --quick" if args.quick else ""),
               "horizon": horizon, "long_horizon": long_horizon,
               "wheel_effect": mjcf.wheel_effect(toy.physical)}  # fmt: skip

    print("exact model ...", flush=True)
    ref, ref_cpu = exact(toy, horizon)
    results["reference_cpu"] = ref_cpu

    print("timestep x integrator, default settings ...", flush=True)
    results["sweep"] = sweep(toy, ref, horizon, timesteps, INTEGRATORS, mjcf.Options())
    # the search compares models, not timesteps: at the smallest timestep, where the
    # integrators agree, with the cheapest one whose error there is within 10 % of the median
    finest = min(timesteps)
    rows = [r for r in results["sweep"] if r["dt"] == finest and math.isfinite(r["path"])]
    median = float(np.median([r["path"] for r in rows]))
    integrator = min((r for r in rows if abs(r["path"] - median) <= 0.1 * median),
                     key=lambda r: r["cpu"])["integrator"]
    results["best_integrator"], results["search_dt"] = integrator, finest
    print(f"search at dt = {finest:g} s ({integrator}) ...", flush=True)
    results["search"] = search(toy, ref, horizon, integrator, finest)
    finite = [r for r in results["search"] if math.isfinite(r["path"])]
    best = min(finite, key=lambda r: r["path"])
    results["best_variant"] = best["variant"]
    best_changes = dict(VARIANTS[best["variant"]])
    best_mu = best_changes.pop("mu", None)
    best_options = mjcf.Options(**best_changes)
    print(f"timesteps, best setting ({best['variant']}) ...", flush=True)
    results["sweep_best"] = sweep(toy if best_mu is None else toy.replace(
        floor=Coulomb(mu=best_mu, gravity=mjcf.DEFAULT_GRAVITY)), ref, horizon, timesteps,
        INTEGRATORS, best_options)  # fmt: skip
    for row in results["sweep_best"]:
        row["settings"] = best["variant"]

    print("package engines over their tolerances ...", flush=True)
    results["package"] = package_costs(toy, ref, horizon)
    results["matched"] = matched(results["sweep"] + results["sweep_best"], results["package"])

    print("servo: MuJoCo's position actuator vs the package's servo engine ...", flush=True)
    kp, kd = mjcf.hinge_gains(toy)
    servo = toy.replace(control=Servo(toy.control, kp=kp, kd=kd))
    servo_ref, servo_cpu = exact(servo, horizon, rtol=1e-10, engine="torque")
    results["servo"] = {"kp": kp, "kd": kd, "servo_vs_exact": errors(servo_ref, ref),
                        "servo_cpu": servo_cpu, "rows": []}  # fmt: skip
    for dt in (1e-3, 1e-4):
        run = mujoco_run(servo, horizon, mjcf.Options(timestep=dt))
        results["servo"]["rows"].append({"dt": dt, "vs_servo": errors(run, servo_ref),
                                         "vs_exact": errors(run, ref)})  # fmt: skip

    print(f"long run, {long_horizon:g} s ...", flush=True)
    long_ref, _ = exact(toy, long_horizon)
    exact_speeds = period_speeds(long_ref, toy.control.period)
    results["long"] = {"exact_speeds": exact_speeds.tolist(), "runs": {}}
    long_runs = {}
    plain = mjcf.Options(integrator=integrator)
    for label, mu, options in (("mu 1 (default), dt 1e-3", None, plain),
                               ("mu 2, dt 1e-3", 2.0, plain),
                               ("best, dt 1e-4", best_mu,
                                best_options.replace(timestep=1e-4, integrator=integrator)),
                               ("mu 0.3, dt 1e-3", 0.3, plain)):  # fmt: skip
        run = mujoco_run(toy, long_horizon, options, mu=mu)
        long_runs[label] = run
        speeds = period_speeds(run, toy.control.period)
        results["long"]["runs"][label] = {
            "speeds": speeds.tolist(), "departs_at_period": departure(speeds, exact_speeds),
            "loads": run["loads"], "creep": creep_summary(run),
            "creep_per_period": (1e3 * run["creep"]).tolist(), "errors": errors(run, long_ref)}
        print(f"  {label}: departs at period "
              f"{results['long']['runs'][label]['departs_at_period']}", flush=True)
    # the Coulomb floor mu = 0.3: the skidding engine with MuJoCo's split of the weight
    mj_loads = tuple(results["long"]["runs"]["mu 0.3, dt 1e-3"]["loads"])
    static = normal_loads(Coulomb(mu=0.3, gravity=mjcf.DEFAULT_GRAVITY), toy.physical)
    skid = {}
    for label, friction in (("MuJoCo's loads", Coulomb(mu=0.3, normal_loads=mj_loads)),
                            ("static split", Coulomb(mu=0.3, gravity=mjcf.DEFAULT_GRAVITY))):
        run, seconds = exact(toy.replace(floor=friction), long_horizon, rtol=1e-10,
                             engine="skidding")  # fmt: skip
        skid[label] = run
        results["long"][f"skidding, {label}"] = {
            "loads": list(friction.normal_loads) if friction.normal_loads else list(static),
            "speeds": period_speeds(run, toy.control.period).tolist(), "cpu": seconds}
    mj_speeds = np.array(results["long"]["runs"]["mu 0.3, dt 1e-3"]["speeds"])
    sk_speeds = np.array(results["long"]["skidding, MuJoCo's loads"]["speeds"])
    tail = slice(len(mj_speeds) * 2 // 3, None)
    results["long"]["terminal"] = {
        "mujoco": float(np.mean(mj_speeds[tail])), "skidding": float(np.mean(sk_speeds[tail])),
        "exact_end": float(exact_speeds[-1])}
    results["conclusions"] = conclusions(results)
    (args.out / "results.json").write_text(json.dumps(results, indent=1))
    (args.out / "results.md").write_text(markdown(results))
    plots(args.out, results, long_ref, long_runs, skid)
    print("\n".join(results["conclusions"]))
    print(f"wrote {args.out}")


# -- conclusions and tables ------------------------------------------------------------------
def conclusions(r):
    lines = []
    finest_dt = min(row["dt"] for row in r["sweep"])
    best = min((row for row in r["sweep"] + r["sweep_best"] if row["dt"] == finest_dt
                and math.isfinite(row["path"])), key=lambda row: row["path"])  # fmt: skip
    converged = {i: min((x for x in r["sweep"] if x["integrator"] == i), key=lambda x: x["dt"])
                 for i in INTEGRATORS}  # fmt: skip
    finest = min(r["sweep"], key=lambda x: x["dt"])["dt"]
    values = [converged[i]["path"] for i in INTEGRATORS]
    lines.append(
        f"At dt = {finest:g} s the three integrators give path errors "
        + ", ".join(f"{converged[i]['path']:.2e} ({i})" for i in INTEGRATORS)
        + (f": within {100 * (max(values) / min(values) - 1):.0f} % of each other, so this is "
           "MuJoCo's converged error with the default contacts, a modelling error and not a "
           "timestep error." if max(values) < 1.5 * min(values) else "."))
    lines.append(
        f"Smallest converged path error of MuJoCo: {best['path']:.2e} of the path length "
        f"({best['integrator']}, {best.get('settings', 'default contacts')}, dt = "
        f"{best['dt']:g} s); speed error {best['speed']:.2e}, "
        f"heading error {best['heading']:.2e} rad over {r['horizon']:g} s.")
    for integrator in INTEGRATORS:
        rows = [row for row in r["sweep"] if row["integrator"] == integrator]
        fine = min(rows, key=lambda row: row["dt"])
        coarse = next((row for row in rows if row["dt"] == 1e-3), None)
        if coarse is None or not math.isfinite(coarse["path"]):
            continue
        factor = fine["path"] / coarse["path"]
        lines.append(
            f"{integrator}, default contacts: from dt = 1e-3 to {fine['dt']:g} s the path error "
            f"goes from {coarse['path']:.2e} to {fine['path']:.2e} (x{factor:.2f}): "
            + ("it still converges with the timestep." if factor < 0.5 else
               "no longer a timestep error: what remains is the model's (soft contacts, "
               "servo, wheel mass)."))
        least = min((row for row in rows if math.isfinite(row["path"])),
                    key=lambda row: row["path"])
        if least["path"] < 0.7 * fine["path"]:
            lines.append(
                f"{integrator}'s smaller error at dt = {least['dt']:g} s ({least['path']:.2e}) "
                "does not persist as dt shrinks: the timestep's error (the implicit damping of "
                "implicitfast) cancels part of the contacts' loss there.")
    unstable = [f"{row['integrator']} at dt = {row['dt']:g} s" for row in r["sweep"]
                if not math.isfinite(row["path"]) or row["path"] > 0.5]
    if unstable:
        lines.append("Unusable (unstable or a path error above 50 %): " + ", ".join(unstable) + ".")
    search = {row["variant"]: row for row in r["search"]}
    lines.append(
        f"Search at dt = {r['search_dt']:g} s ({r['best_integrator']}): best setting "
        f"{r['best_variant']}, path error {search[r['best_variant']]['path']:.2e} against "
        f"{search['default']['path']:.2e} with MuJoCo's defaults; the friction coefficient "
        + ("does not matter while the forces stay inside the cone (mu 0.5, 1, 2 agree to 1 %)"
           if abs(search["mu 0.5"]["path"] / search["mu 2"]["path"] - 1) < 0.01
           else "matters") + "; torsional friction (condim 4) multiplies the error by "
        f"{search['condim 4, torsional 0.01']['path'] / search['default']['path']:.0f}, "
        f"rolling friction (condim 6) by "
        f"{search['condim 6, rolling 1e-3']['path'] / search['default']['path']:.0f}.")
    s = r["servo"]
    near = min(s["rows"], key=lambda row: row["dt"])
    lines.append(
        f"Servo (kp = {s['kp']:.4g}, kd = {s['kd']:.4g}): the package's servo engine is within "
        f"{s['servo_vs_exact']['path']:.2e} (path) of the prescribed angle; MuJoCo at dt = "
        f"{near['dt']:g} s is within {near['vs_servo']['path']:.2e} of the servo engine and "
        f"{near['vs_exact']['path']:.2e} of the prescribed angle"
        + ("; the servo's error and the contacts' partly cancel." if near["vs_exact"]["path"]
           < min(near["vs_servo"]["path"], s["servo_vs_exact"]["path"]) else "."))
    long = r["long"]
    for label, run in long["runs"].items():
        departs = run["departs_at_period"]
        lines.append(
            f"Long run, {label}: " + ("the speed-up of the exact model holds to within "
                                       f"{100 * DEPART:g} % at every period end."
                                       if departs is None else
                                       f"the period-end speed departs by more than "
                                       f"{100 * DEPART:g} % from the exact speed-up at period "
                                       f"{departs}.")
            + f" Creep per period (pairs 1, 2): {run['creep'][0]:.3g} mm, "
              f"{run['creep'][1]:.3g} mm.")
    t = long["terminal"]
    lines.append(
        f"Coulomb mu = 0.3: MuJoCo's speed over the last third of the run {t['mujoco']:.3g} m/s "
        f"against the skidding engine's {t['skidding']:.3g} m/s with MuJoCo's normal loads "
        f"{long['runs']['mu 0.3, dt 1e-3']['loads'][0]:.1f} N, "
        f"{long['runs']['mu 0.3, dt 1e-3']['loads'][1]:.1f} N (static split "
        f"{long['skidding, static split']['loads'][0]:.1f} N, "
        f"{long['skidding, static split']['loads'][1]:.1f} N); the ideal racer reaches "
        f"{t['exact_end']:.3g} m/s.")
    for engine in ("ode", "periodic"):
        # per MuJoCo configuration: its cheapest run within 10 % of its converged error
        cheapest = {m["mujoco"]: m for m in r["matched"]
                    if m["engine"] == engine and "cheapest near converged" in m["pick"]}
        if cheapest:
            ratios = [m["ratio"] for m in cheapest.values()]
            fastest = min(cheapest.values(), key=lambda m: m["mujoco_cpu"])
            lines.append(
                f"CPU at matched accuracy, the package's {engine} engine: MuJoCo's cheapest run "
                f"at its converged accuracy takes {min(ratios):.1f}x to {max(ratios):.0f}x the "
                f"CPU of the cheapest {engine} run at least as accurate (the fastest MuJoCo "
                f"configuration, {fastest['mujoco']}: {fastest['mujoco_cpu']:.3f} s for path "
                f"error {fastest['mujoco_path']:.2e}, against {fastest['package_cpu']:.3f} s at "
                f"rtol {fastest['rtol']:g} for {fastest['package_path']:.2e}).")
    return lines


def _e(x):
    return "unstable" if not math.isfinite(x) else f"{x:.2e}"


def markdown(r):
    out = [f"Command: `{r['command']}`; MuJoCo {r['machine']['mujoco']}, Python "
           f"{r['machine']['python']}, numpy {r['machine']['numpy']}. Horizon {r['horizon']:g} s "
           f"(long runs {r['long_horizon']:g} s); errors are maxima over the run against the "
           "exact model (ODE rtol 1e-12): speed relative to max |v1|, heading in rad, path "
           "relative to the path length. CPU s of this process.", "",
           "### Timestep and integrator (default contacts, then the best setting of the "
           "search)", "",
           "| integrator | dt s | speed | heading | path | end m | CPU s | creep 1, 2 mm/period |",
           "|---|---|---|---|---|---|---|---|"]
    for row in r["sweep"] + [dict(x, integrator=f"{x['integrator']}, {r['best_variant']}")
                             for x in r["sweep_best"]]:
        out.append(f"| {row['integrator']} | {row['dt']:g} | {_e(row['speed'])} | "
                   f"{_e(row['heading'])} | {_e(row['path'])} | {_e(row['end'])} | "
                   f"{row['cpu']:.3f} | {row['creep'][0]:.3g}, {row['creep'][1]:.3g} |")
    out += ["", f"### Contact and friction settings ({r['best_integrator']}, dt = "
            f"{r['search_dt']:g} s)", "",
            "| setting | speed | heading | path | CPU s | creep 1, 2 mm/period |",
            "|---|---|---|---|---|---|"]
    for row in r["search"]:
        out.append(f"| {row['variant']} | {_e(row['speed'])} | {_e(row['heading'])} | "
                   f"{_e(row['path'])} | {row['cpu']:.3f} | {row['creep'][0]:.3g}, "
                   f"{row['creep'][1]:.3g} |")
    out += ["", "### The package's engines (same grid, same error measure)", "",
            "| engine | rtol | speed | heading | path | CPU s |", "|---|---|---|---|---|---|"]
    for row in r["package"]:
        out.append(f"| {row['engine']} | {row['rtol']:g} | {_e(row['speed'])} | "
                   f"{_e(row['heading'])} | {_e(row['path'])} | {row['cpu']:.3f} |")
    out += ["", "### CPU at matched accuracy (the cheapest package run at least as accurate)", "",
            "| MuJoCo run | which | its path error | its CPU s | package engine, rtol | "
            "its path error | its CPU s | ratio |", "|---|---|---|---|---|---|---|---|"]
    for row in r["matched"]:
        out.append(f"| {row['mujoco']} | {row['pick']} | {row['mujoco_path']:.2e} | "
                   f"{row['mujoco_cpu']:.3f} | "
                   f"{row['engine']}, {row['rtol']:g} | {row['package_path']:.2e} | "
                   f"{row['package_cpu']:.3f} | {row['ratio']:.0f}x |")
    s = r["servo"]
    out += ["", f"### Servo kp = {s['kp']:.4g} N m/rad, kd = {s['kd']:.4g} N m s/rad", "",
            f"Package servo engine vs prescribed angle: path {_e(s['servo_vs_exact']['path'])}, "
            f"speed {_e(s['servo_vs_exact']['speed'])}.", "",
            "| MuJoCo dt s | vs servo engine: speed, heading, path | vs prescribed: path |",
            "|---|---|---|"]
    for row in s["rows"]:
        v = row["vs_servo"]
        out.append(f"| {row['dt']:g} | {_e(v['speed'])}, {_e(v['heading'])}, {_e(v['path'])} | "
                   f"{_e(row['vs_exact']['path'])} |")
    long = r["long"]
    out += ["", f"### Long run ({r['long_horizon']:g} s)", "",
            "| run | departs at period | speed at the end m/s | loads N1, N2 N "
            "| creep 1, 2 mm/period |",
            "|---|---|---|---|---|",
            f"| exact | — | {long['exact_speeds'][-1]:.3g} | — | 0, 0 |"]
    for label, run in long["runs"].items():
        out.append(f"| MuJoCo {label} | {run['departs_at_period']} | {run['speeds'][-1]:.3g} | "
                   f"{run['loads'][0]:.1f}, {run['loads'][1]:.1f} | {run['creep'][0]:.3g}, "
                   f"{run['creep'][1]:.3g} |")
    for key in ("skidding, MuJoCo's loads", "skidding, static split"):
        out.append(f"| package {key} | — | {long[key]['speeds'][-1]:.3g} | "
                   f"{long[key]['loads'][0]:.1f}, {long[key]['loads'][1]:.1f} | — |")
    out += ["", "### Conclusions (computed)", ""] + [f"* {line}" for line in r["conclusions"]]
    return "\n".join(out) + "\n"


def plots(folder, r, long_ref, long_runs, skid):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, key, label in ((axes[0], "path", "path error / path length"),
                           (axes[1], "speed", "speed error / max |v1|")):  # fmt: skip
        series = [(f"{i}, default contacts", "o-", [x for x in r["sweep"] if x["integrator"] == i])
                  for i in INTEGRATORS]
        series += [(f"{i}, {r['best_variant']}", "s--",
                    [x for x in r["sweep_best"] if x["integrator"] == i]) for i in INTEGRATORS]
        colours = {i: f"C{k}" for k, i in enumerate(INTEGRATORS)}
        for name, style, rows in series:
            ok = [x for x in rows if math.isfinite(x[key]) and x[key] < 1]
            line, = ax.loglog([x["dt"] for x in ok], [x[key] for x in ok], style, label=name,
                              color=colours[name.split(",")[0]], ms=4)
            bad = [x["dt"] for x in rows if not (math.isfinite(x[key]) and x[key] < 1)]
            ax.plot(bad, [1.0] * len(bad), "x", color=line.get_color(), ms=9, mew=2)
        for row in r["package"]:
            if row["engine"] == "ode":
                ax.axhline(max(row[key], 1e-16), color="0.7", lw=0.6)
        ax.set_xlabel("MuJoCo timestep (s)")
        ax.set_ylabel(label)
        ax.set_ylim(top=2.0)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_title(f"toy gait from rest, {r['horizon']:g} s; x at 1: unstable; grey: the "
                      "package's ODE engine, rtol 1e-3 ... 1e-10", fontsize=8)
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(folder / "error_vs_timestep.png", dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5))
    knife = ("mu 1 (default), dt 1e-3", "mu 2, dt 1e-3", "best, dt 1e-4")
    ax = axes[0, 0]
    ax.plot(long_ref["x"], long_ref["y"], "k-", lw=2.5, label="package (exact)")
    for label in knife:
        ax.plot(long_runs[label]["x"], long_runs[label]["y"], lw=1, label=f"MuJoCo {label}")
    ax.set_title(f"knife edges, {r['long_horizon']:g} s (MuJoCo {r['best_integrator']}; "
                 f"best: {r['best_variant']})", fontsize=9)
    ax = axes[0, 1]
    for label, run in skid.items():
        ax.plot(run["x"], run["y"], lw=2.5 if "MuJoCo" in label else 1,
                label=f"package skidding, {label}")
    run = long_runs["mu 0.3, dt 1e-3"]
    ax.plot(run["x"], run["y"], "r--", lw=1.2, label="MuJoCo mu 0.3, dt 1e-3")
    ax.set_title(f"Coulomb floor mu = 0.3, {r['long_horizon']:g} s", fontsize=9)
    for ax in axes[0]:
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    long = r["long"]
    ax = axes[1, 0]
    ax.plot(long["exact_speeds"], "k-", lw=2.5, label="package (exact)")
    for label in knife:
        ax.plot(long["runs"][label]["speeds"], lw=1, label=f"MuJoCo {label}")
    ax = axes[1, 1]
    ax.plot(long["exact_speeds"], "k:", lw=1, label="package (exact, knife edges)")
    for key in ("skidding, MuJoCo's loads", "skidding, static split"):
        ax.plot(long[key]["speeds"], lw=2.5 if "MuJoCo" in key else 1, label=f"package {key}")
    ax.plot(long["runs"]["mu 0.3, dt 1e-3"]["speeds"], "r--", lw=1.2,
            label="MuJoCo mu 0.3, dt 1e-3")
    for ax in axes[1]:
        ax.set_xlabel("period")
        ax.set_ylabel("v1 at the period's end (m/s)")
    for ax in axes.flat:
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(folder / "paths.png", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
