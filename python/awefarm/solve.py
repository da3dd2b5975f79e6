"""Solving one orbit: ``awefarm solve`` in-process (study::solve_orbit, the GIL released)."""

from __future__ import annotations

import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from . import _convert, _core
from ._convert import PathLike
from .scenario import Scenario, as_scenario
from .solution import Solution

__all__ = ["Progress", "ProgressPrinter", "solve"]

#: progress(stage, iteration, objective, inf_pr, inf_du) -> None | bool (False stops the solve)
Progress = Callable[[str, int, float, float, float], Any]


class ProgressPrinter:
    """A progress callback that prints like ``awefarm solve`` on stderr: the first and every
    ``every``-th IPOPT iteration of each homotopy stage. ``solve(sc, progress=ProgressPrinter())``
    """

    def __init__(self, every: int = 10, file: Any = None, prefix: str = "[solve]") -> None:
        self.every, self.file, self.prefix = every, file, prefix
        self._stage = ""

    def __call__(self, stage: str, iteration: int, objective: float, inf_pr: float,
                 inf_du: float) -> bool:
        out = self.file or sys.stderr
        if stage != self._stage:
            self._stage = stage
            print(f"{self.prefix} stage '{stage}'", file=out)
        if iteration % self.every == 0:
            print(f"{self.prefix}   {stage:<11} iter {iteration:>5}  objective {objective:>13.6e}"
                  f"  inf_pr {inf_pr:>9.2e}  inf_du {inf_du:>9.2e}", file=out)
        return True


def _start_of(start: Solution | PathLike | None) -> Any:
    if start is None:
        return None
    if isinstance(start, Solution):
        return start._start_point()
    path = Path(_convert.path("start", start))
    return _core.load_nlp_point(str(path / "nlp_point.json" if path.is_dir() else path))


def solve(scenario: Scenario | PathLike | Mapping[str, Any], *, intervals: int | None = None,
          start: Solution | PathLike | None = None, progress: Progress | None = None) -> Solution:
    """Solves one periodic orbit (``awefarm solve``): the homotopy of docs/solver.md from the
    circular-orbit guess, or from ``start`` (a converged :class:`Solution` of the same structure,
    or an nlp_point.json / a solution folder) running only the objective and final stages.

    ``intervals`` overrides ``ocp.n_intervals``. ``progress(stage, iteration, objective, inf_pr,
    inf_du)`` is called for every IPOPT iteration; returning False stops the solve (status
    User_Requested_Stop). The GIL is released while solving; Ctrl-C stops IPOPT at its next
    iteration and raises KeyboardInterrupt. A solver failure is not an exception: check
    ``succeeded`` / ``status``, or call ``raise_for_status()``.
    """
    sc = as_scenario(scenario)
    if progress is not None and not callable(progress):
        raise TypeError("progress must be callable (stage, iteration, objective, inf_pr, inf_du)")
    n = _convert.intervals(intervals)
    result = _core.solve(sc._problem, n, _start_of(start), progress)
    return Solution._from_result(result)


