"""Latency of the explorer: a slider change in a real browser to updated plots.

Run from the repository root (needs the explorer and test extras and Debian's chromium):

    python benchmarks/bench_explorer.py            # markdown table on stdout
    python benchmarks/bench_explorer.py --reps 3   # fewer presses per row

What is measured: ``rollerracer explore --port 0 --no-browser`` runs in a subprocess; headless
Chromium (Playwright) opens the page, sets the preset and t_end, then presses the arrow keys
on the alpha slider's handle (one step of 0.01 each, alternately right and left). Inside the
browser, ``performance.now()`` is taken at the keydown, when the plotted ``trajectory`` data
source receives the new run ("data in page", from a listener on the source's change signal),
and at the start of the second animation frame after that ("painted": the figures paint the
new data in the first frame, so it is on screen when the second begins). The latency
therefore covers the widget event to the server, the background run (``rr.simulate``), the
transfer of every column and the redraw of the figures shown; the ``analyze`` summary follows
separately and is not included.

Two unmeasured presses warm the page up first (the browser compiles its drawing code on the
first updates). For comparison the same run alone (``rr.simulate`` in this process, same
parameters) is timed with ``time.perf_counter``, once bare (what the page computes with its
first tab, "motion", shown) and once with the deferred energy columns the "hinge" tab plots
(a second integration, computed only while that tab is shown).

On a shared machine the wall times follow the load; the CPU time per press of the server
process and of the browser's processes (read from /proc, Linux only; the pause after each
press, in which the summary is computed, included) is what the page itself costs, whatever the
load. "run in the server" is the time the page's status line reports for the run (problem,
``rr.simulate`` and plotted columns in the explorer's worker thread).
"""

from __future__ import annotations

import argparse
import os
import platform
import queue
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

import rollerracer as rr  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
CASES = [("fig3", 50.0), ("fig9", 100.0), ("fig5", 200.0), ("fig10b", 200.0)]
ENGINES = ["periodic", "ode"]
#: seconds between presses: the summary of a run (analyze, 0.1-0.3 s) is done before the next
PAUSE = 0.6

# Installed once: the moment the plotted `trajectory` source gets new data, and the second
# animation frame after it. The figures' own handlers of that change run first and ask for
# their paint in the next animation frame, so the first frame paints them and the second
# begins after it is on screen.
HOOK = """() => {
    const source = Bokeh.documents[0].get_model_by_name('trajectory');
    source.properties.data.change.connect(() => {
        window.__rrData = performance.now();
        requestAnimationFrame(() => requestAnimationFrame(() => {
            window.__rrPainted = performance.now();
        }));
    });
}"""
ARM = """() => {
    window.__rrKey = window.__rrData = window.__rrPainted = null;
    document.addEventListener('keydown', () => { window.__rrKey = performance.now(); },
                              {capture: true, once: true});
}"""
PAINTED = "() => window.__rrPainted !== null"
TIMES = "() => [window.__rrKey, window.__rrData, window.__rrPainted]"


def cpu_seconds(pid: int) -> float:
    """User + system CPU seconds of process ``pid`` (0.0 if it is gone or not on Linux)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def browser_cpu_seconds() -> float:
    """CPU seconds of the Chromium processes descended from this process."""
    parents = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            text = stat.read_text()
        except OSError:
            continue
        name, rest = text.split("(", 1)[1].rsplit(")", 1)
        parents[int(stat.parent.name)] = (int(rest.split()[1]), name)
    total, me = 0.0, os.getpid()
    for pid, (_, name) in parents.items():
        up = pid
        while up in parents and up not in (me, 0, 1):
            up = parents[up][0]
        if up == me and "chrom" in name:
            total += cpu_seconds(pid)
    return total


def start_server():
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    proc = subprocess.Popen([sys.executable, "-m", "rollerracer", "explore", "--port", "0",
                             "--no-browser"], stdout=subprocess.PIPE, text=True, env=env)
    lines: queue.Queue[str] = queue.Queue()
    threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout], daemon=True).start()
    while True:
        match = re.search(r"(http://127\.0\.0\.1:\d+/)", lines.get(timeout=120))
        if match:
            return proc, match.group(1)


def server_run_ms(page) -> float:
    """The run's time in the server as the page's status line gives it ("computed in N ms":
    the problem, rr.simulate and the plotted columns, in the explorer's worker thread)."""
    status = page.locator(".rr-status").first.evaluate(
        "el => (el.shadowRoot ? el.shadowRoot.textContent : el.textContent)")
    return float(re.search(r"computed in (\d+) ms", status).group(1))


def measure(page, reps: int, server: int):
    """Latencies (data in page, painted) of ``reps`` presses, the run's time in the server,
    and the CPU seconds per press of the server process and of the browser."""
    handle = page.locator(".rr-alpha .noUi-handle")
    data, painted, runs = [], [], []
    server_cpu, browser_cpu = cpu_seconds(server), browser_cpu_seconds()
    for i in range(reps):
        page.evaluate(ARM)
        handle.focus()
        handle.press("ArrowRight" if i % 2 == 0 else "ArrowLeft")
        page.wait_for_function(PAINTED, polling=50, timeout=60_000)
        key, changed, shown = page.evaluate(TIMES)
        data.append(changed - key)
        painted.append(shown - key)
        runs.append(server_run_ms(page))
        time.sleep(PAUSE)
    return (data, painted, runs, (cpu_seconds(server) - server_cpu) / reps,
            (browser_cpu_seconds() - browser_cpu) / reps)


def warm_up(page, presses: int = 2) -> None:
    """Unmeasured presses after the page loads: the browser compiles the drawing code on
    the first updates (the first press took up to 0.9 s where the next took 0.2 s)."""
    handle = page.locator(".rr-alpha .noUi-handle")
    for i in range(presses):
        page.evaluate(ARM)
        handle.focus()
        handle.press("ArrowRight" if i % 2 == 0 else "ArrowLeft")
        page.wait_for_function(PAINTED, polling=50, timeout=60_000)
        time.sleep(PAUSE)


def settle(page, action) -> None:
    """Do ``action`` and wait until the plotted data have changed and the page is idle."""
    page.evaluate(ARM)
    action()
    page.wait_for_function(PAINTED, polling=50, timeout=120_000)
    time.sleep(1.0)


def alone(name: str, t_end: float, engine: str, reps: int) -> tuple[float, float]:
    """Median seconds of the bare run, and of the run with the energy columns the hinge tab
    plots (a second integration the page computes only while that tab is shown)."""
    problem = rr.preset(name).with_overrides({"t_end": t_end})
    bare, plotted = [], []
    for _ in range(reps):
        start = time.perf_counter()
        traj = rr.simulate(problem.params, problem.control, t_end, problem.state,
                           engine=engine)
        bare.append(time.perf_counter() - start)
        {c: np.asarray(traj[c]) for c in traj.columns}
        plotted.append(time.perf_counter() - start)
    return statistics.median(bare), statistics.median(plotted)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=7, help="presses per row (default 7)")
    parser.add_argument("--engines", nargs="+", default=ENGINES, choices=ENGINES,
                        help="engines to measure (default: %(default)s)")
    parser.add_argument("--tab", default="motion", choices=["motion", "hinge"],
                        help="the tab of time plots shown while measuring (default: motion; "
                             "hinge adds its energy columns to every run)")
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    load_start = os.getloadavg()[0]
    proc, url = start_server()
    rows = []
    try:
        with sync_playwright() as pw, tempfile.TemporaryDirectory() as profile:
            context = pw.chromium.launch_persistent_context(
                profile, executable_path=CHROMIUM, headless=True, args=ARGS,
                viewport={"width": 1500, "height": 1300})
            page = context.new_page()
            page.goto(url)
            page.wait_for_function("() => window.Bokeh && Bokeh.documents.length > 0 && "
                                   "Bokeh.documents[0].get_model_by_name('trajectory')"
                                   ".data.t.length > 0", timeout=120_000)
            page.evaluate(HOOK)
            time.sleep(1.0)
            if args.tab != "motion":
                page.locator(".bk-tab", has_text=args.tab).click()
                time.sleep(1.0)
            warm_up(page)
            for engine in args.engines:
                page.locator(".rr-engine select").select_option(engine)
                time.sleep(1.5)
                for name, t_end in CASES:
                    if page.locator(".rr-preset select").input_value() != name:
                        settle(page, lambda n=name: page.locator(".rr-preset select")
                               .select_option(n))
                    box = page.locator(".rr-t_end input").first
                    if float(box.input_value()) != t_end:
                        def set_t_end(box=box, t_end=t_end):
                            box.fill(f"{t_end:g}")
                            box.press("Enter")
                        settle(page, set_t_end)
                    data, painted, runs, server_cpu, browser_cpu = measure(
                        page, args.reps, proc.pid)
                    rows.append((name, t_end, engine, statistics.median(data), max(data),
                                 statistics.median(painted), max(painted),
                                 statistics.median(runs),
                                 *alone(name, t_end, engine, args.reps),
                                 server_cpu, browser_cpu))
            context.close()
    finally:
        proc.terminate()
        proc.wait(timeout=20)
    load = os.getloadavg()[0]
    print(f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}; load average {load_start:.1f} at the start, "
          f"{load:.1f} at the end; {args.reps} presses per row; tab {args.tab} shown\n")
    print("| preset | t_end | engine | data in page, median ms | max ms | painted, median ms "
          "| max ms | run in the server, median ms | rr.simulate alone, median ms "
          "| with the hinge tab's energy columns, median ms | server CPU per press, ms "
          "| browser CPU per press, ms |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (name, t_end, engine, dmed, dmax, pmed, pmax, run, bare, plotted, scpu,
         bcpu) in rows:
        print(f"| {name} | {t_end:g} | {engine} | {dmed:.0f} | {dmax:.0f} | {pmed:.0f} "
              f"| {pmax:.0f} | {run:.0f} | {bare * 1e3:.0f} | {plotted * 1e3:.0f} "
              f"| {scpu * 1e3:.0f} | {bcpu * 1e3:.0f} |")


if __name__ == "__main__":
    main()
