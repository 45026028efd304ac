"""Fixtures of the robodyn.symbolic tests (the helpers themselves live in symbolic_helpers.py)."""

from __future__ import annotations

import numpy as np
import pytest
from symbolic_helpers import SEED


@pytest.fixture
def rng():
    """A fresh generator with the suite's fixed seed, so every test sees the same random states."""
    return np.random.default_rng(SEED)
