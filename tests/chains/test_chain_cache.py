"""The derived structure of a chain shape is cached: in the process and on disk."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from rollerracer.model import chain as model_chain

SRC = Path(__file__).resolve().parents[2] / "src"


def _child(code: str, cache: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, ROLLERRACER_CACHE_DIR=str(cache), PYTHONPATH=str(SRC))
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, timeout=300, check=False)


PROBE = """
import sys
from rollerracer.model.chain import structure
constraints, dynamics, coefficients = structure((3, (2,)))
print("sympy" in sys.modules)
"""


def test_a_second_process_reads_the_disk_cache_without_sympy(tmp_path):
    first = _child(PROBE, tmp_path)
    assert first.returncode == 0, first.stderr
    assert first.stdout.split() == ["True"]  # derived: SymPy was needed
    files = list((tmp_path / "chains").iterdir())
    assert [f.name for f in files] == [model_chain._cache_name((3, (2,)))]  # no temporary
    second = _child(PROBE, tmp_path)
    assert second.returncode == 0, second.stderr
    assert second.stdout.split() == ["False"]  # read from the disk: no SymPy at all


def test_a_damaged_cache_file_is_derived_again(tmp_path, monkeypatch):
    monkeypatch.setenv("ROLLERRACER_CACHE_DIR", str(tmp_path))
    path = tmp_path / "chains" / model_chain._cache_name((2, ()))
    path.parent.mkdir(parents=True)
    path.write_text("def constraints(:\n")
    monkeypatch.setattr(model_chain, "_STRUCTURES", {})
    constraints, dynamics, coefficients = model_chain.structure((2, ()))
    assert "def constraints(q, k)" in path.read_text()
    q = np.array([0.0, 0.0, 0.3, 0.2])
    assert constraints(q, coefficients(np.ones(16))).shape == (2, 4)


def test_an_unwritable_cache_folder_costs_only_the_derivation(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("ROLLERRACER_CACHE_DIR", str(blocker))
    monkeypatch.setattr(model_chain, "_STRUCTURES", {})
    constraints, _, _ = model_chain.structure((2, ()))
    assert callable(constraints)
    assert blocker.read_text() == "not a folder"


def test_the_cache_key_follows_the_derivation_source():
    # the name holds a hash of symbolic/chain.py: a changed derivation never reads old code
    name = model_chain._cache_name((4, (1, 3)))
    assert name.startswith("chain_n4_rotors_1_3_") and name.endswith(".py")
    assert model_chain._derivation_hash() in name
