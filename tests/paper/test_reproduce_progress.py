"""reproduce()'s progress without a terminal: the jobs are planned first, so the first line
carries the total; one line per finished job, no carriage returns; a cached run plans none."""

from __future__ import annotations

from rollerracer.paper import load_readings, reproduce
from rollerracer.paper import reproduction as module

from .test_reproduce_run import _fake_search


def test_one_line_per_job_with_the_total_from_the_first(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(module, "_search_job", _fake_search)
    readings = [r for r in load_readings() if r.figure == "fig10c"]
    # two jobs: the panel, then fig10c's search (the fake names a misprint, so it includes
    # the misprint's run at the panels' accuracy)
    reproduce(tmp_path, panels=("fig10c",), animation=False, beyond=False, jobs=1,
              readings=readings)  # fmt: skip
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert "\r" not in err and len(lines) == 2
    assert lines[0].startswith("reproduce: 1/2 fig10c done (")
    assert lines[1].startswith("reproduce: 2/2 fig10c search done (")
    # everything unchanged: nothing planned, nothing written
    reproduce(tmp_path, panels=("fig10c",), animation=False, beyond=False, jobs=1,
              readings=readings)  # fmt: skip
    assert capsys.readouterr().err == ""
    # quiet
    reproduce(tmp_path, panels=("fig10c",), animation=False, beyond=False, jobs=1,
              readings=readings, force=True, progress=False)  # fmt: skip
    assert capsys.readouterr().err == ""
