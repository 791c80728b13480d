"""Shared test setup: every test session gets its own empty cache folder."""

import pytest


@pytest.fixture(autouse=True, scope="session")
def _isolated_cache(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("WHEELRAIL_CACHE_DIR", str(tmp_path_factory.mktemp("wheelrail-cache")))
    yield
    mp.undo()
