"""Integrating the DAE of one system with IDAS (``awefarm simulate``), from Python."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from . import _convert, _core
from ._convert import PathLike
from .farm import scenario_text

__all__ = ["simulate"]


def simulate(scenario: PathLike | Mapping[str, Any], *,
             out: PathLike | None = None) -> dict[str, Any]:
    """Integrates the DAE of one system with IDAS (``awefarm simulate``, docs/simulation.md):
    returns trajectory.json's document (schema awefarm.simulate/1) with ``rows`` as a numpy
    array (samples × ``columns``). With ``out`` the CLI's files are written there. The GIL is
    released; the integration cannot be interrupted (keep ``simulation.t_end`` short)."""
    if scenario is None:
        raise TypeError("simulate needs a scenario (a file or a dict in its layout)")
    text, source = scenario_text(scenario)
    return _core.simulate(text, source, "" if out is None else _convert.path("out", out))
