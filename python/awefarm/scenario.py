"""Scenarios: one orbit problem, the content of an ``awefarm solve`` scenario file.

Every construction and change goes through the library's scenario file reader (the dict becomes
TOML) and its problem check, so the keys, units, defaults and rules are those of the files
(docs/solve.md).
"""

from __future__ import annotations

import copy
import os
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from . import _convert, _core
from ._convert import PathLike

__all__ = ["Scenario", "as_scenario", "paper_case", "paper_table"]


class Scenario:
    """One periodic-orbit problem: the content of an ``awefarm solve`` scenario file.

    Keys, units and defaults are those of the TOML files (docs/solve.md): tables ``system``,
    ``aircraft``, ``wind``, ``tether``, ``model``, ``bounds``, ``ocp``, ``guess``, ``solver``;
    angles in degrees. Every change goes through the same reader and validation as a file, so a
    bad value raises :class:`InputError` naming the key and leaves the scenario unchanged.

    ``to_dict()`` gives the keys that were set (as in a file); ``to_dict(full=True)`` every key
    with its resolved value; ``scenario["wind.u_ref"]`` reads one resolved value.
    """

    __slots__ = ("_problem", "_data", "_source")

    def __init__(self, data: Mapping[str, Any] | None = None, *,
                 base_dir: PathLike | None = None) -> None:
        """A scenario from a dict in file layout (nested tables or dotted keys); no argument (or
        None): every default."""
        d = {} if data is None else _convert.nested(data)
        self._source: str | None = None
        self._data, self._problem = self._parse(d, base_dir)

    # -- construction --------------------------------------------------------------------------

    @staticmethod
    def _parse(data: dict[str, Any], base_dir: PathLike | None) -> tuple[dict[str, Any], Any]:
        base = Path(_convert.path("base_dir", base_dir)) if base_dir is not None else Path.cwd()
        aircraft = data.get("aircraft")
        if isinstance(aircraft, dict) and isinstance(aircraft.get("data"), str):
            p = Path(aircraft["data"])
            aircraft["data"] = str(p if p.is_absolute() else (base / p).resolve())
        problem = _core.parse_scenario(data, "scenario", str(base))
        return data, problem

    @classmethod
    def _wrap(cls, problem: Any, data: dict[str, Any], source: str | None = None) -> Scenario:
        obj = cls.__new__(cls)
        obj._problem, obj._data, obj._source = problem, data, source
        return obj

    @classmethod
    def load(cls, path: PathLike) -> Scenario:
        """Reads a scenario file (``awefarm solve`` format); relative ``aircraft.data`` paths
        resolve against its folder."""
        path = Path(_convert.path("scenario", path))
        problem = _core.load_scenario(str(path))  # the file reader: errors name file and line
        with open(path, "rb") as f:
            data = tomllib.load(f)
        aircraft = data.get("aircraft")
        if isinstance(aircraft, dict) and isinstance(aircraft.get("data"), str):
            p = Path(aircraft["data"])
            aircraft["data"] = str(p if p.is_absolute() else (path.parent / p).resolve())
        return cls._wrap(problem, data, str(path.resolve()))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, base_dir: PathLike | None = None) -> Scenario:
        """A scenario from a dict in file layout: ``{"wind": {"u_ref": 12}}`` or
        ``{"wind.u_ref": 12}``. Relative ``aircraft.data`` paths resolve against ``base_dir``
        (default: the current folder)."""
        if not isinstance(data, Mapping):
            raise TypeError(f"Scenario.from_dict takes a dict (the file's layout), not "
                            f"{type(data).__name__}")
        return cls(data, base_dir=base_dir)

    # -- reading -------------------------------------------------------------------------------

    def to_dict(self, *, full: bool = False) -> dict[str, Any]:
        """The scenario as a dict in file layout: the keys that were set, or with ``full`` every
        key with its resolved value (``Scenario.from_dict`` of either gives this problem)."""
        if not full:
            return copy.deepcopy(self._data)
        d = self._problem.to_dict()
        aircraft = self._data.get("aircraft", {})
        if "data" in aircraft:
            d["aircraft"]["data"] = aircraft["data"]
        return d

    def get(self, key: str, default: Any = None) -> Any:
        """The resolved value of a dotted key (``"bounds.omega_max_deg"``), or ``default``."""
        node: Any = self.to_dict(full=True)
        for p in _split_key(key):
            if not isinstance(node, dict) or p not in node:
                return default
            node = node[p]
        return node

    def __getitem__(self, key: str) -> Any:
        sentinel = object()
        v = self.get(key, sentinel)
        if v is sentinel:
            raise KeyError(key)
        return v

    @property
    def name(self) -> str:
        """``system.name``."""
        return str(self._problem.name)

    @property
    def source(self) -> str | None:
        """The file the scenario was loaded from (None if it was not, or was changed since)."""
        return self._source

    # -- changing ------------------------------------------------------------------------------

    def set(self, key: str, value: Any) -> Scenario:
        """Sets one dotted key (``scenario.set("bounds.omega_max_deg", 50)``); None removes it
        (back to its default). Validated like a file; returns the scenario (chainable)."""
        _split_key(key)
        return self.update({key: value})

    def update(self, values: Mapping[str, Any]) -> Scenario:
        """Sets several keys at once (dotted or nested), validated together."""
        data = copy.deepcopy(self._data)
        for key, value in _convert.flatten(_convert.mapping(values, "values")).items():
            parts = _split_key(key)
            node = data
            for p in parts[:-1]:
                nxt = node.setdefault(p, {})
                if not isinstance(nxt, dict):
                    raise _convert.input_error(key, value, f"{p} is not a table")
                node = nxt
            if value is None:
                node.pop(parts[-1], None)
            else:
                node[parts[-1]] = copy.deepcopy(value)
        data = {k: v for k, v in data.items() if v != {}}
        self._data, self._problem = self._parse(data, None)
        self._source = None  # changed: no longer the file's problem
        return self

    def copy(self) -> Scenario:
        """An independent copy."""
        return Scenario._wrap(self._problem, copy.deepcopy(self._data), self._source)

    def save(self, path: PathLike) -> None:
        """Writes the scenario as a TOML file (``awefarm solve path`` solves it)."""
        _core.write_file(_convert.path("path", path), _core.to_toml(self._data))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scenario):
            return NotImplemented
        return self.to_dict(full=True) == other.to_dict(full=True)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        f = self.to_dict(full=True)
        arch = {"single": "S-AWES", "dual": "M-AWES"}.get(f["system"]["architecture"], "?")
        if f["system"]["architecture"] == "multi":
            arch = "M-AWES ({} kites)".format(f["system"].get("kites", "?"))
        return (f"Scenario({self.name!r}: {arch}, b = {f['aircraft']['span']:g} m, "
                f"u_ref = {f['wind']['u_ref']:g} m/s, {f['ocp']['n_intervals']} intervals, "
                f"objective {f['ocp']['objective']})")




def _split_key(key: Any) -> list[str]:
    if not isinstance(key, str):
        raise TypeError(f"a scenario key is a string such as 'bounds.omega_max_deg', not "
                        f"{type(key).__name__}")
    if not key or any(not p for p in key.split(".")):
        raise _convert.input_error(key, "", "must be a dotted scenario key such as "
                                   "'bounds.omega_max_deg'")
    return key.split(".")


def as_scenario(scenario: Scenario | PathLike | Mapping[str, Any]) -> Scenario:
    """A Scenario from a Scenario, a scenario file or a dict in its layout."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, Mapping):
        return Scenario.from_dict(scenario)
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.load(scenario)
    raise TypeError(f"scenario must be a Scenario, a path or a dict, not {type(scenario).__name__}")


def _sparse(full: dict[str, Any], defaults: dict[str, Any]) -> dict[str, Any]:
    """The keys of ``full`` whose values differ from ``defaults``."""
    out: dict[str, Any] = {}
    for table, keys in full.items():
        base = defaults.get(table, {})
        diff = {k: v for k, v in keys.items() if k not in base or base[k] != v}
        if diff:
            out[table] = diff
    return out


def paper_case(label: str, *, intervals: int | None = None, u_ref: float | None = None,
               omega_max_deg: float | None = None, acceleration_limit: bool = False) -> Scenario:
    """The problem of case ``label`` (A-E) of the paper's Table I (``awefarm case L``).

    ``intervals`` overrides the paper's grid (40 intervals for M-AWES, 100 for S-AWES),
    ``u_ref`` the reference wind speed at 100 m (7 m/s, the reading of docs/paper.md), ``omega_max_deg`` the angular-rate
    bound (360 deg/s); ``acceleration_limit=True`` adds the 12 g node-acceleration limit (off in the reading of docs/paper.md).
    """
    if not isinstance(label, str):
        raise TypeError(f"case must be a label A-E (str), not {type(label).__name__}")
    n = _convert.intervals(intervals) or 0
    problem = _core.paper_case(_convert._text("case", label).strip().upper(), n,
                               _convert.optional_number("u_ref", u_ref),
                               _convert.optional_number("omega_max_deg", omega_max_deg),
                               bool(acceleration_limit))
    # The keys that differ from the defaults, as in scenarios/paper_case_L.toml; checked to give
    # the same problem back (else every key is kept).
    data = _sparse(problem.to_dict(), Scenario()._problem.to_dict())
    if _core.parse_scenario(data, "scenario", "").echo() != problem.echo():
        data = problem.to_dict()
    return Scenario._wrap(problem, data)


def paper_table() -> list[dict[str, Any]]:
    """The published Table I of the paper (case, system, span_m, a, R_m, PD_MW_per_km2, P_kW)."""
    return _core.paper_table()

