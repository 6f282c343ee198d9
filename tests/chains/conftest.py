"""The chains' tests derive into a cache folder of their own (never the user's)."""

from __future__ import annotations

import pytest


@pytest.fixture(autouse=True, scope="session")
def _chain_cache(tmp_path_factory):
    folder = tmp_path_factory.mktemp("chain-cache")
    patch = pytest.MonkeyPatch()
    patch.setenv("ROLLERRACER_CACHE_DIR", str(folder))
    yield folder
    patch.undo()
