"""The HTML report of a results folder (``awefarm report``), from Python."""

from __future__ import annotations

from typing import Any

from . import _convert, _core
from ._convert import PathLike

__all__ = ["report"]


def report(directory: PathLike, *, farm_case: str | None = None) -> dict[str, Any]:
    """Writes ``directory``/report.html and report_figures/ from the results found there (a
    table, Pareto sweeps, power curves, studies; ``awefarm report DIR``) by the library's report
    writer. ``farm_case`` (A-E) chooses the unit of the farm figure. Returns the paths written
    (``html``, ``figures``) and what was found, as plot::ReportResult counts it (``tables``,
    ``sweeps``, ``studies``, ``cases``, ``curves``, ``solutions``: solution.json files shown on
    their own, ``farms``: farm.json files)."""
    case = ""
    if farm_case is not None:
        if not isinstance(farm_case, str):
            raise TypeError(f"farm_case must be a label A-E (str), not {type(farm_case).__name__}")
        case = farm_case
    return _core.report(_convert.path("directory", directory), case)
