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


@pytest.fixture(scope="session")
def awefarm_exe() -> Path:
    """The CLI of this build (ctest sets AWEFARM_BUILD_DIR); the CLI comparisons skip without."""
    exe = Path(os.environ.get("AWEFARM_BUILD_DIR", SOURCE_DIR / "build")) / "bin" / "awefarm"
    if not exe.exists():
        pytest.skip(f"no {exe}")
    return exe


#: Keys whose values are measured times (they differ between any two runs).
TIMING_KEYS = {"wall_time_s", "solve_time_s", "build_time_s", "time_s", "elapsed_s"}


def differences(a, b, path="", ignore=TIMING_KEYS):
    """Where two JSON documents differ (keys and values, exactly), timings left out."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        if set(a) != set(b):
            out.append(f"{path}: keys {sorted(set(a) ^ set(b))}")
        for k in sorted(set(a) & set(b)):
            if k in ignore or k.endswith("_time_s"):
                continue
            out += differences(a[k], b[k], f"{path}.{k}", ignore)
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} != {len(b)} elements"]
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += differences(x, y, f"{path}[{i}]", ignore)
        return out
    return [] if a == b or (a != a and b != b) else [f"{path}: {a!r} != {b!r}"]


@pytest.fixture(scope="session")
def table_b(tmp_path_factory):
    """awefarm.table of case B on 8 intervals (one solve on a thread), kept in a folder."""
    out = tmp_path_factory.mktemp("table") / "py"
    return awefarm.table("B", intervals=8, jobs=1, out=out), out
