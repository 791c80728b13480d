"""Shared test setup: every test session gets its own empty cache folder."""

import pytest


@pytest.fixture(autouse=True, scope="session")
def _isolated_cache(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("WHEELRAIL_CACHE_DIR", str(tmp_path_factory.mktemp("wheelrail-cache")))
    yield
    mp.undo()


@pytest.fixture(scope="session")
def paper_wheelset(_isolated_cache):
    """The paper's FE wheelset, built once per test session (in the session's own cache)."""
    from wheelrail.wheelset import Wheelset

    ws = Wheelset.paper()
    ws.natural_frequencies()  # builds the model now, not inside the first test that uses it
    return ws
