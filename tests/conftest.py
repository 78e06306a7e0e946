from __future__ import annotations

import pytest


@pytest.fixture(autouse=True)
def _isolated_cache(tmp_path_factory, monkeypatch):
    """Keep validation verdict caches out of the user's home; no extra network folders."""
    monkeypatch.setenv("ARCRL_CACHE_DIR", str(tmp_path_factory.mktemp("cache")))
    monkeypatch.delenv("ARCRL_NETWORKS_DIR", raising=False)
