"""Helpers shared by the command-line tests: run ``main`` in-process, check one-line errors."""

from __future__ import annotations

from rollerracer.cli import main


def run(capsys, *argv):
    """Run the CLI with ``argv`` (converted to strings); return (exit code, stdout, stderr)."""
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line_error(code, err, *fragments):
    """Exit status 2, exactly one ``rollerracer: error:`` line containing every fragment."""
    assert code == 2
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("rollerracer: error: ")
    assert "Traceback" not in err
    for fragment in fragments:
        assert fragment in lines[0]
