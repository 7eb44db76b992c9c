"""Shared fixtures: small seeded networks and the paper's network when ../shared/data exists."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from nwnbook.model.network import NanowireNetwork, paper_network

PAPER_ADJACENCY = (
    Path(__file__).resolve().parents[1].parent / "shared" / "data" / ("xu2025_500nw_9905jns.npy")
)


@pytest.fixture(scope="session")
def small_network() -> NanowireNetwork:
    """A 60-node network of the paper's family (seed 3)."""
    return paper_network(3, n_nodes=60)


@pytest.fixture(scope="session")
def paper_size_network() -> NanowireNetwork:
    """A generated 500-node network (seed 0)."""
    return paper_network(0)


@pytest.fixture(scope="session")
def paper_adjacency() -> np.ndarray:
    """The paper's own adjacency matrix; skipped when ../shared/data is absent."""
    if not PAPER_ADJACENCY.exists():
        pytest.skip(f"paper network not available at {PAPER_ADJACENCY} (optional reference data)")
    return np.load(PAPER_ADJACENCY)
