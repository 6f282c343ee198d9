"""A command run without the optional extra it needs says which extra to install, on one line.

A missing package is simulated by ``sys.modules[name] = None``, which makes ``import name``
(and ``import name.sub``) raise ImportError as if the package were not installed.
"""

from __future__ import annotations

import subprocess
import sys

import pytest
from cli_helpers import assert_one_line_error, run

from rollerracer.cli import common
from rollerracer.cli import sweep as sweep_command

# (command line, extra it needs); the files need not exist: the extra is checked first
COMMANDS = [
    (["sweep", "study.toml", "--out", "s.zarr"], "studies"),
    (["sweep", "study.toml", "--out", "s.zarr", "--serial"], "studies"),  # the store needs zarr
    (["map", "s.zarr", "--x", "alpha", "--y", "beta", "--quantity", "mean_G1"], "studies"),
    (["explore", "--no-browser", "--port", "0"], "explorer"),
    (["animate", "--t-end", "1", "--out", "run.mp4"], "video"),
]


def _cases():
    for argv, extra in COMMANDS:
        for module in common.EXTRAS[extra]:
            yield pytest.param(argv, extra, module, id=f"{argv[0]}-{argv[-1]}-{module}")


@pytest.mark.parametrize(("argv", "extra", "module"), list(_cases()))
def test_a_missing_extra_is_one_line_naming_it(capsys, monkeypatch, tmp_path, argv, extra,
                                               module):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setitem(sys.modules, module, None)
    code, out, err = run(capsys, *argv)
    assert_one_line_error(code, err, f"the '{argv[0]}' command needs the '{extra}' extra",
                          f"pip install 'rollerracer[{extra}]'", module)  # fmt: skip
    assert out == ""
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_a_submodule_imported_deep_in_a_command_is_caught_by_main(capsys, monkeypatch):
    # dask itself imports (so require_extra passes), dask.array does not: the ImportError is
    # raised inside the command and main turns it into the same line
    def fake_run(args):
        import dask.array  # noqa: F401

    monkeypatch.setitem(sys.modules, "dask.array", None)
    monkeypatch.setattr(sweep_command, "run", fake_run)
    code, _, err = run(capsys, "sweep", "study.toml", "--out", "s.zarr")
    assert_one_line_error(code, err, "the 'sweep' command needs the 'studies' extra",
                          "dask.array")  # fmt: skip


def test_an_import_error_of_another_module_is_not_disguised(capsys, monkeypatch):
    # only the extras' modules are named as a missing extra; any other ImportError is a bug
    def fake_run(args):
        import rollerracer_no_such_module  # noqa: F401

    monkeypatch.setattr(sweep_command, "run", fake_run)
    with pytest.raises(ModuleNotFoundError, match="rollerracer_no_such_module"):
        run(capsys, "sweep", "study.toml", "--out", "s.zarr")


def test_list_quantities_needs_no_dask(capsys, monkeypatch):
    for module in common.EXTRAS["studies"]:
        monkeypatch.setitem(sys.modules, module, None)
    code, out, err = run(capsys, "sweep", "--list-quantities", "x.toml", "--out", "s.zarr")
    assert code == 0 and err == ""
    assert "mean_G1" in out


def test_the_extras_are_those_of_pyproject():
    # the names pip installs: every extra the CLI names exists in pyproject.toml
    import tomllib
    from pathlib import Path

    pyproject = Path(__file__).resolve().parents[2] / "pyproject.toml"
    extras = tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"][
        "optional-dependencies"]
    for extra, modules in common.EXTRAS.items():
        listed = " ".join(extras[extra]).lower().replace("-", "_")
        for module in modules:
            assert module in listed, (extra, module, listed)


def test_a_real_process_prints_no_traceback(tmp_path):
    code = (
        "import sys; sys.modules['dask'] = None\n"
        "from rollerracer.cli import main\n"
        "sys.exit(main(['sweep', 'study.toml', '--out', 's.zarr']))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            cwd=tmp_path, timeout=120)  # fmt: skip
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.splitlines() == [
        "rollerracer: error: the 'sweep' command needs the 'studies' extra: "
        "pip install 'rollerracer[studies]' (import of dask halted; None in sys.modules)"
    ]
