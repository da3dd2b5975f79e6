"""Progress callbacks (stopping a solve), Ctrl-C, and solves in several Python threads."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import awefarm


def tiny() -> awefarm.Scenario:
    """Case B on 6 intervals with 12 iterations per stage: a short run that ends in the first
    homotopy stage with Maximum_Iterations_Exceeded (what matters is that it is the same run
    every time; without the tracking stage's fallback, which would run a second homotopy)."""
    return (awefarm.paper_case("B", intervals=6).set("solver.max_iter", 12)
            .set("solver.dynamics_slacks", "off"))


def test_progress_false_stops_the_solve():
    calls = []

    def progress(stage, iteration, objective, inf_pr, inf_du):
        calls.append((stage, iteration, objective, inf_pr, inf_du))
        return iteration < 3

    sol = awefarm.solve(tiny(), progress=progress)
    assert not sol.succeeded
    assert sol.status == "User_Requested_Stop"
    assert sol.failure["stage"] == calls[-1][0]
    assert [c[1] for c in calls] == [0, 1, 2, 3]
    assert all(isinstance(c[0], str) and all(isinstance(v, float) for v in c[2:]) for c in calls)
    with pytest.raises(awefarm.SolverError) as e:
        sol.raise_for_status()
    assert e.value.status == "User_Requested_Stop"
    assert e.value.solution is sol


def test_progress_none_continues():
    seen = []
    sol = awefarm.solve(tiny(), progress=lambda *a: seen.append(a[1]))
    assert sol.status != "User_Requested_Stop"
    assert sol.status == "Maximum_Iterations_Exceeded"
    assert seen == list(range(13))  # iterations 0..12 of the first stage


def test_exception_in_progress_propagates():
    def progress(stage, iteration, *_):
        if iteration == 2:
            raise ZeroDivisionError("from the callback")
        return True

    t0 = time.monotonic()
    with pytest.raises(ZeroDivisionError, match="from the callback"):
        awefarm.solve(tiny(), progress=progress)
    assert time.monotonic() - t0 < 60


def test_ctrl_c_interrupts_a_solve():
    """SIGINT while the solve runs with the GIL released: IPOPT stops at its next iteration
    (PyErr_CheckSignals in the progress path) and solve() raises KeyboardInterrupt."""
    state = {"solving": False, "interrupted": False}

    def handler(signum, frame):
        if state["solving"]:
            state["interrupted"] = True
            raise KeyboardInterrupt
    old = signal.signal(signal.SIGINT, handler)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    try:
        state["solving"] = True
        t0 = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            awefarm.solve(awefarm.paper_case("B", intervals=8))
        elapsed = time.monotonic() - t0
        state["solving"] = False
    finally:
        state["solving"] = False
        timer.cancel()
        signal.signal(signal.SIGINT, old)
    assert state["interrupted"]
    assert elapsed < 30


def test_ctrl_c_stops_every_solve_of_a_table():
    state = {"solving": False}

    def handler(signum, frame):
        if state["solving"]:
            raise KeyboardInterrupt
    old = signal.signal(signal.SIGINT, handler)
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    try:
        state["solving"] = True
        t0 = time.monotonic()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            awefarm.table("AB", intervals=8, jobs=2)
        elapsed = time.monotonic() - t0
    finally:
        state["solving"] = False
        timer.cancel()
        signal.signal(signal.SIGINT, old)
    assert elapsed < 40
    assert not [t for t in threading.enumerate() if t.name.startswith("awefarm")]


def same_result(a: awefarm.Solution, b: awefarm.Solution) -> None:
    assert a.status == b.status
    assert [s["iterations"] for s in a.stages] == [s["iterations"] for s in b.stages]
    np.testing.assert_array_equal(a.time, b.time)
    for block in ("x", "z", "u", "outputs"):
        np.testing.assert_array_equal(getattr(a, block).values, getattr(b, block).values)


def test_two_threads_equal_sequential():
    sequential = awefarm.solve(tiny())

    events = []
    results = [None, None]

    def run(i):
        def progress(stage, iteration, *_):
            events.append(i)
            return True
        results[i] = awefarm.solve(tiny(), progress=progress)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        same_result(r, sequential)
    # The two solves ran at the same time (the GIL is released while solving): their
    # iterations interleave instead of one solve's following the other's.
    switches = sum(1 for a, b in zip(events, events[1:]) if a != b)
    assert switches >= 3, events


def test_mumps_calls_are_serialised_not_whole_solves():
    # The module's dmumps_c interposition is in effect (docs/solver.md "Threads").
    assert awefarm._core.mumps_calls_serialised()
