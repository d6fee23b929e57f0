"""Shared fixtures: where the read-only team folder ../shared (oracles, real data) is."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]


def shared_dir() -> Path:
    """``../shared`` beside the repository (override with MEGAROVER_SHARED)."""
    return Path(os.environ.get("MEGAROVER_SHARED", REPO_ROOT.parent / "shared"))


@pytest.fixture(scope="session")
def shared() -> Path:
    path = shared_dir()
    if not path.is_dir():
        pytest.skip(f"{path} is absent: the oracle and real-data checks need the team's shared folder")
    return path


@pytest.fixture(scope="session")
def seed_sim(shared: Path):
    """The runnable reconstruction of the seed's simulation (test oracle only)."""
    ref = shared / "reference"
    pytest.importorskip("scipy", reason="the seed oracle needs scipy")
    sys.path.insert(0, str(ref))
    try:
        import friction_quadrature  # type: ignore[import-not-found]  # noqa: F401
        import seed_sim  # type: ignore[import-not-found]
    finally:
        sys.path.remove(str(ref))
    return seed_sim


@pytest.fixture(scope="session")
def friction_quadrature(seed_sim):
    import friction_quadrature  # type: ignore[import-not-found]

    return friction_quadrature
