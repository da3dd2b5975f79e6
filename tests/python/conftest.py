"""Shared fixtures of the Python tests: case B on a coarse grid, solved once per session."""

import os
from pathlib import Path

import pytest

import awefarm

SOURCE_DIR = Path(os.environ.get("AWEFARM_SOURCE_DIR", Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def source_dir() -> Path:
    return SOURCE_DIR


@pytest.fixture(scope="session")
def case_b() -> awefarm.Scenario:
    """Paper case B (M-AWES, b = 5.5 m) on 8 intervals (the paper's 40 are for bench/)."""
    return awefarm.paper_case("B", intervals=8)


@pytest.fixture(scope="session")
def solution_b(case_b: awefarm.Scenario) -> awefarm.Solution:
    """The one full solve of the suite, shared by every test that reads a converged orbit."""
    sol = awefarm.solve(case_b)
    assert sol.succeeded, sol.stages
    return sol
