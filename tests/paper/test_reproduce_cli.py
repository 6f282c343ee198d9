"""``rollerracer reproduce``: the search options and their one-line errors."""

from __future__ import annotations

from cli_helpers import assert_one_line_error, run


def test_search_options_are_documented(capsys):
    code, out, _ = run(capsys, "reproduce", "--help")
    assert code == 0 and "--search" in out and "full" in out and "--jobs" in out


def test_bad_search_or_jobs_is_one_line(capsys, tmp_path):
    code, _, err = run(capsys, "reproduce", "--out", tmp_path, "--search", "deep")
    assert code == 2 and err.count("\n") == 1 and "invalid choice: 'deep'" in err
    code, _, err = run(capsys, "reproduce", "--out", tmp_path, "--jobs", "0", "--quiet")
    assert_one_line_error(code, err, "jobs must be an integer >= 1, got 0")
    assert not any(tmp_path.iterdir())  # refused before anything is written
