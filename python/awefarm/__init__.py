"""awefarm: power-density-optimal periodic orbits of airborne-wind-energy systems, from Python.

The C++ library (Radau collocation + IPOPT, exact derivatives) behind the ``awefarm`` command,
with the same scenario keys, units and validation as its TOML files, and the same drivers for
batches of solves. Quick start (docs/python.md)::

    import awefarm
    sol = awefarm.solve(awefarm.paper_case("B", intervals=8))
    print(sol.status, sol.average_power_W, sol.radius_m, sol.power_density_W_per_m2)
    sol.x["q21"]          # positions of aircraft 21 over the grid, numpy array (n, 3)
    sol.save("case_B")    # the files of `awefarm solve --out case_B`

Modules: scenario (Scenario, paper_case), solution (Solution), solve (solve), sweeps (table,
pareto, powercurve, study), farm, simulate, report. Python converts arguments; every result is
computed, and every file written, by the library.
"""

from __future__ import annotations

from . import _core
from ._errors import InputError, SolverError
from .farm import farm as _farm
from .report import report as _report
from .scenario import Scenario, paper_case, paper_table
from .simulate import simulate as _simulate
from .solution import Solution, Variables
from .solve import Progress, ProgressPrinter, solve as _solve
from .sweeps import SweepResult, pareto, powercurve, study, table

# The functions named like their modules (awefarm.solve is the function; the module is
# awefarm.solve's __module__).
solve = _solve
farm = _farm
simulate = _simulate
report = _report

__version__: str = _core.__version__

__all__ = [
    "InputError",
    "ProgressPrinter",
    "Scenario",
    "Solution",
    "SolverError",
    "SweepResult",
    "Variables",
    "farm",
    "paper_case",
    "paper_table",
    "pareto",
    "powercurve",
    "report",
    "simulate",
    "solve",
    "study",
    "table",
]
