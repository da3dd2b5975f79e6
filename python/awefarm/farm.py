"""The farm-level analysis of paper Sec. II (``awefarm farm``), from Python."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from . import _convert, _core
from ._convert import PathLike
from ._errors import InputError

__all__ = ["farm", "scenario_text"]


def scenario_text(scenario: PathLike | Mapping[str, Any] | None, what: str = "scenario"
                  ) -> tuple[str, str]:
    """TOML text and a source name for the library's farm and simulate readers ("" for None)."""
    if scenario is None:
        return "", ""
    if isinstance(scenario, Mapping):
        return _core.to_toml(_convert.nested(scenario, what)), what
    path = _convert.path(what, scenario)
    try:
        with open(path, encoding="utf-8") as f:
            return f.read(), path
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{what} = {path}: cannot be read (no such file?)", what, path,
                         "cannot be read (no such file?)") from e


def farm(scenario: PathLike | Mapping[str, Any] | None = None, *,
         wind_speed: float | None = None, elevation_deg: float | None = None,
         wind_direction_deg: float | None = None, park_diameter: float | None = None,
         units: int | None = None, unit_diameter: float | None = None,
         l_min: float | None = None, packing_density: float | None = None,
         out: PathLike | None = None, figures: bool = True) -> dict[str, Any]:
    """The farm-level analysis of paper Sec. II (``awefarm farm``): returns farm.json's document.

    ``scenario`` is a farm scenario file or dict (scenarios/farm_fig1.toml layout; None: the
    paper's Fig. 1 farm); the keyword arguments override it like the CLI options (a wind speed
    replaces the wind resource by a cubic-mean speed). With ``out`` the CLI's files are written
    there (farm.json and, with ``figures``, farm.svg/.png/.pdf).
    """
    text, source = scenario_text(scenario)
    overrides: dict[str, Any] = {}
    for k, v in (("wind_speed", wind_speed), ("elevation_deg", elevation_deg),
                 ("wind_direction_deg", wind_direction_deg), ("park_diameter", park_diameter),
                 ("unit_diameter", unit_diameter), ("l_min", l_min),
                 ("packing_density", packing_density)):
        if v is not None:
            overrides[k] = _convert.number(k, v)
    if units is not None:
        overrides["units"] = _convert.integer("units", units, 0, _core.MAX_UNITS)
    target = "" if out is None else _convert.path("out", out)
    return _core.farm(text, source, overrides, target, bool(figures))
