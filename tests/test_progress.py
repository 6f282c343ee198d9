"""The one progress reporter: a bar on a terminal, one plain line per job elsewhere, or nothing.

``sweep``'s use of it is checked here too (a serial run with stderr not a terminal);
``animate``'s in tests/test_animate.py, ``reproduce``'s in tests/paper/.
"""

from __future__ import annotations

import io

from rollerracer.progress import Progress
from rollerracer.studies import loads_study, run_study


class Tty(io.StringIO):
    def isatty(self):
        return True


def test_plain_lines_one_per_job_with_the_total_from_the_first():
    stream = io.StringIO()
    with Progress("reproduce", 3, stream=stream) as bar:
        assert bar.plain
        bar.done("fig3a", seconds=1.25)
        bar.done("fig5")
        bar.update()
    lines = stream.getvalue().splitlines()
    assert len(lines) == 3 and "\r" not in stream.getvalue()
    assert lines[0].startswith("reproduce: 1/3 fig3a done (1.2 s, ")
    assert lines[1].startswith("reproduce: 2/3 fig5 done (") and lines[2].startswith(
        "reproduce: 3/3 job done (")


def test_a_resumed_run_counts_from_the_jobs_done_before():
    stream = io.StringIO()
    bar = Progress("sweep", 5, initial=3, unit="chunk", stream=stream)
    bar.update(2)
    assert [line.split()[1] for line in stream.getvalue().splitlines()] == ["4/5", "5/5"]


def test_a_terminal_gets_a_bar_with_the_total_from_the_start():
    stream = Tty()
    bar = Progress("reproduce", 4, stream=stream)
    assert bar.bar is not None and not bar.plain and bar.bar.total == 4
    bar.done("fig3a")
    bar.close()
    assert "\r" in stream.getvalue() and "1/4" in stream.getvalue()


def test_disabled_and_closed_reporters_write_nothing():
    for stream in (io.StringIO(), Tty()):
        off = Progress("x", 2, enabled=False, stream=stream)
        off.done("a")
        off.close()
        assert stream.getvalue() == ""
    stream = io.StringIO()
    bar = Progress("x", 2, stream=stream)
    bar.close()
    bar.done("late")
    assert stream.getvalue() == ""


#: four points of one chunk each (chunk_size 1): four jobs
STUDY = """
base = "fig5"
quantities = ["mean_G1"]
t_end = 6.0
chunk_size = 1
[axes]
alpha = [0.2, 0.4, 0.6, 0.8]
"""


def test_sweep_writes_one_line_per_chunk_without_a_terminal(tmp_path, capsys):
    run_study(loads_study(STUDY), tmp_path / "s.zarr", serial=True, progress=True)
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert "\r" not in err and len(lines) == 4
    assert [line.split()[:2] for line in lines] == [["sweep:", f"{i}/4"] for i in range(1, 5)]
