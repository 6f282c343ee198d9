"""The chains' tests derive into a cache folder of their own (never the user's)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

# the shared CLI helpers (tests/cli_helpers.py) for test_chain_cli.py and
# test_chain_geometry.py: this folder has no __init__.py, and it is collected before the
# folders whose __init__.py puts tests/ on sys.path
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


@pytest.fixture(autouse=True, scope="session")
def _chain_cache(tmp_path_factory):
    folder = tmp_path_factory.mktemp("chain-cache")
    patch = pytest.MonkeyPatch()
    patch.setenv("ROLLERRACER_CACHE_DIR", str(folder))
    yield folder
    patch.undo()
