import pytest


@pytest.fixture(autouse=True)
def _cache_in_tmp(tmp_path_factory, monkeypatch):
    """Every structure test caches in a temporary folder (never the user's cache)."""
    monkeypatch.setenv("THINWALL_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "structure_cache"))
