"""awefarm: power-density-optimal periodic orbits of airborne-wind-energy systems, from Python.

The C++ library (Radau collocation + IPOPT, exact derivatives) behind the ``awefarm`` command,
with the same scenario keys, units and validation as its TOML files. Quick start
(docs/python.md)::

    import awefarm
    sol = awefarm.solve(awefarm.paper_case("B", intervals=8))
    print(sol.status, sol.average_power_W, sol.radius_m, sol.power_density_W_per_m2)
    sol.x["q21"]          # positions of aircraft 21 over the grid, numpy array (n, 3)
    sol.save("case_B")    # solution.json, trajectory.csv, nlp_point.json, figures

Solves release the GIL (run several in threads); ``progress`` callbacks may stop a solve;
Ctrl-C interrupts one cleanly (KeyboardInterrupt once IPOPT has stopped).
"""

from __future__ import annotations

import copy
import json
import math
import os
import shutil
import sys
import threading
import time
import tomllib
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from pathlib import Path
from typing import Any, Union

import numpy as np

from . import _core
from ._errors import InputError, SolverError

__version__: str = _core.__version__

__all__ = [
    "InputError",
    "ProgressPrinter",
    "Scenario",
    "Solution",
    "SolverError",
    "Variables",
    "farm",
    "paper_case",
    "paper_table",
    "pareto",
    "powercurve",
    "simulate",
    "solve",
    "table",
]

PathLike = Union[str, "os.PathLike[str]"]
#: progress(stage, iteration, objective, inf_pr, inf_du) -> None | bool (False stops the solve)
Progress = Callable[[str, int, float, float, float], Any]


# ---------------------------------------------------------------------------------------------
# helpers


def _nested(data: Mapping[str, Any], what: str = "scenario") -> dict[str, Any]:
    """A deep copy of ``data`` with dotted keys ("bounds.omega_max_deg") expanded into tables."""
    if not isinstance(data, Mapping):
        raise InputError(f"{what} = {data!r}: must be a dict (scenario file layout)", what,
                         repr(data), "must be a dict (scenario file layout)")
    out: dict[str, Any] = {}
    for key, value in data.items():
        if not isinstance(key, str):
            raise InputError(f"{key!r} = {value!r}: keys must be strings", repr(key), repr(value),
                             "keys must be strings")
        if isinstance(value, Mapping):
            value = _nested(value, what)
        else:
            value = copy.deepcopy(value)
        parts = key.split(".")
        node = out
        for p in parts[:-1]:
            node = node.setdefault(p, {})
            if not isinstance(node, dict):
                raise InputError(f"{key} = {value!r}: {p} is not a table", key, repr(value),
                                 f"{p} is not a table")
        if isinstance(value, dict) and isinstance(node.get(parts[-1]), dict):
            _merge(node[parts[-1]], value)
        else:
            node[parts[-1]] = value
    return out


def _merge(into: dict[str, Any], other: Mapping[str, Any]) -> None:
    for k, v in other.items():
        if isinstance(v, Mapping) and isinstance(into.get(k), dict):
            _merge(into[k], v)
        else:
            into[k] = copy.deepcopy(v)


def _split_key(key: str) -> list[str]:
    if not isinstance(key, str) or not key or any(not p for p in key.split(".")):
        raise InputError(f"{key!r}: must be a dotted scenario key such as 'bounds.omega_max_deg'",
                         str(key), "", "must be a dotted scenario key such as "
                         "'bounds.omega_max_deg'")
    return key.split(".")


def _integer(field: str, value: Any, lo: int, hi: int | None = None) -> int:
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))
    rule = f"must be an integer in [{lo}, {hi}]" if hi is not None else f"must be an integer >= {lo}"
    if not ok or value < lo or (hi is not None and value > hi):
        raise InputError(f"{field} = {value!r}: {rule}", field, repr(value), rule)
    return int(value)


def _intervals(value: Any) -> int:
    """The interval count of a transcription, by the library's rule (ocp::require_interval_count)."""
    return _integer("intervals", value, _core.MIN_INTERVALS, _core.MAX_INTERVALS)


def _number(field: str, value: Any) -> float:
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_))
    if not ok or not math.isfinite(float(value)):
        raise InputError(f"{field} = {value!r}: must be a finite number", field, repr(value),
                         "must be a finite number")
    return float(value)


def _jobs(jobs: int | None) -> int:
    if jobs is None or jobs == 0:
        return max(1, os.cpu_count() or 1)
    return _integer("jobs", jobs, 0)


def _write_atomic(path: Path, text: str) -> None:
    """Writes ``text`` to a temporary name beside ``path`` and renames it into place."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{threading.get_ident()}")
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except OSError as e:
        try:
            tmp.unlink()
        except OSError:
            pass
        raise InputError(f"{path} = {path}: cannot be written ({e.strerror})", str(path),
                         str(path), f"cannot be written ({e.strerror})") from e


def _scenario_text(scenario: PathLike | Mapping[str, Any] | None) -> tuple[str, str]:
    """TOML text and a source name for the farm/simulate readers."""
    if scenario is None:
        return "", ""
    if isinstance(scenario, Mapping):
        return _core.to_toml(_nested(scenario)), "scenario"
    path = os.fspath(scenario)
    try:
        return Path(path).read_text(encoding="utf-8"), path
    except OSError as e:
        raise InputError(f"scenario = {path}: cannot be read (no such file?)", "scenario", path,
                         "cannot be read (no such file?)") from e


# ---------------------------------------------------------------------------------------------
# scenarios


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
        """A scenario from a dict in file layout (nested tables or dotted keys); None: defaults."""
        d = _nested(data or {})
        self._source: str | None = None
        self._data, self._problem = self._parse(d, base_dir)

    # -- construction --------------------------------------------------------------------------

    @staticmethod
    def _parse(data: dict[str, Any], base_dir: PathLike | None) -> tuple[dict[str, Any], Any]:
        base = Path(base_dir) if base_dir is not None else Path.cwd()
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
        path = Path(os.fspath(path))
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
        """The file the scenario was loaded from (None if it was not)."""
        return self._source

    # -- changing ------------------------------------------------------------------------------

    def set(self, key: str, value: Any) -> Scenario:
        """Sets one dotted key (``scenario.set("bounds.omega_max_deg", 50)``); None removes it
        (back to its default). Validated like a file; returns the scenario (chainable)."""
        return self.update({key: value})

    def update(self, values: Mapping[str, Any]) -> Scenario:
        """Sets several keys at once (dotted or nested), validated together."""
        data = copy.deepcopy(self._data)
        for key, value in _flatten(values).items():
            parts = _split_key(key)
            node = data
            for p in parts[:-1]:
                nxt = node.setdefault(p, {})
                if not isinstance(nxt, dict):
                    raise InputError(f"{key} = {value!r}: {p} is not a table", key, repr(value),
                                     f"{p} is not a table")
                node = nxt
            if value is None:
                node.pop(parts[-1], None)
            else:
                node[parts[-1]] = copy.deepcopy(value)
        data = {k: v for k, v in data.items() if v != {}}
        self._data, self._problem = self._parse(data, None)
        return self

    def copy(self) -> Scenario:
        """An independent copy."""
        return Scenario._wrap(self._problem, copy.deepcopy(self._data), self._source)

    def save(self, path: PathLike) -> None:
        """Writes the scenario as a TOML file (``awefarm solve path`` solves it)."""
        _write_atomic(Path(os.fspath(path)), _core.to_toml(self._data))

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


def _flatten(values: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in values.items():
        key = f"{prefix}{k}"
        if isinstance(v, Mapping) and v:
            out.update(_flatten(v, key + "."))
        else:
            out[key] = v
    return out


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
        raise InputError(f"case = {label!r}: must be one of A, B, C, D, E (paper Table I)",
                         "case", repr(label), "must be one of A, B, C, D, E (paper Table I)")
    n = 0 if intervals is None else _intervals(intervals)
    problem = _core.paper_case(label.strip().upper(), n,
                               None if u_ref is None else _number("u_ref", u_ref),
                               None if omega_max_deg is None else _number("omega_max_deg",
                                                                          omega_max_deg),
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


# ---------------------------------------------------------------------------------------------
# solutions


class Variables(Mapping[str, np.ndarray]):
    """One block of the solution grid (x, z, u or outputs) by awebox name.

    ``block["q21"]`` is an (n, 3) array (a view of ``values``), ``block["l_t"]`` an (n,) array;
    ``units["q21"]`` is its unit, ``component_names`` the columns of ``values`` ("q21[0]", ...).
    """

    def __init__(self, names: Sequence[str], units: Sequence[str], values: np.ndarray) -> None:
        self.values: np.ndarray = values
        self.component_names: list[str] = list(names)
        self.units: dict[str, str] = {}
        self._slices: dict[str, tuple[int, int, bool]] = {}
        for i, (name, unit) in enumerate(zip(names, units)):
            base, vector = (name.split("[", 1)[0], True) if "[" in name else (name, False)
            if base in self._slices:
                start, size, vec = self._slices[base]
                if start + size != i:
                    raise RuntimeError(f"components of {base} are not contiguous")
                self._slices[base] = (start, size + 1, vec)
            else:
                self._slices[base] = (i, 1, vector)
                self.units[base] = unit

    def __getitem__(self, name: str) -> np.ndarray:
        start, size, vector = self._slices[name]
        return self.values[:, start:start + size] if vector else self.values[:, start]

    def __iter__(self) -> Iterator[str]:
        return iter(self._slices)

    def __len__(self) -> int:
        return len(self._slices)

    def __repr__(self) -> str:
        shapes = ", ".join(f"{k}{list(self[k].shape[1:]) or ''}" for k in self)
        return f"Variables({shapes})"


def _component_key(name: str) -> tuple[str, int]:
    """"q21[10]" → ("q21", 10): components of a vector in index order."""
    base, _, index = name.partition("[")
    return (base, int(index.rstrip("]")) if index.rstrip("]").isdigit() else -1)


def _grid_from_document(grid: Mapping[str, Any], order: Sequence[str] = ()) -> dict[str, Any]:
    """The grid arrays from solution.json's grid (null = non-finite → NaN). JSON objects do not
    keep the model's component order: ``order`` gives it (trajectory.csv's columns); names not in
    it follow in sorted order."""
    def values(v: Sequence[Any]) -> np.ndarray:
        return np.array([np.nan if e is None else e for e in v], dtype=float)

    out: dict[str, Any] = {
        "time": values(grid["time"]["values"]),
        "phase": np.array(grid["phase"]["values"], dtype=np.int32),
    }
    n = len(out["time"])
    for block in ("x", "z", "u", "outputs"):
        cols = grid[block]
        rank = {name: i for i, name in enumerate(order)}
        names = sorted(cols, key=lambda c: (rank.get(c, len(rank)), _component_key(c)))
        m = np.empty((n, len(names)))
        for k, name in enumerate(names):
            m[:, k] = values(cols[name]["values"])
        out[block] = {"names": names, "units": [cols[c]["unit"] for c in names], "values": m}
    return out


class Solution:
    """A solved (or failed) periodic orbit: what ``awefarm solve`` writes to solution.json.

    * ``status`` (IPOPT's: "Solve_Succeeded", or the failed stage's status such as
      "Maximum_Iterations_Exceeded" or "User_Requested_Stop"), ``succeeded``, ``failure``;
    * summary numbers as attributes in SI units (``average_power_W``, ``radius_m``,
      ``elevation_deg``, ``induction_factor``, ``period_s``, ``power_density_W_per_m2``, ...;
      None where they do not apply), all of them in ``summary``;
    * ``checks`` (the independent constraint checks), ``stages`` (one report per homotopy stage);
    * the grid: ``time``, ``phase``, and ``x``, ``z``, ``u``, ``outputs`` (:class:`Variables`,
      numpy arrays by awebox name, ``sol.x["q21"]`` of shape (n, 3)), ``theta`` (dict).

    A failed solve's numbers are its last iterate, not an optimum.
    """

    def __init__(self, document: Mapping[str, Any], grid: Mapping[str, Any] | None,
                 result: Any = None, directory: Path | None = None) -> None:
        self._doc = dict(document)
        self._result = result
        self._dir = directory
        self._full: dict[str, Any] | None = None
        g = grid or {}
        self.time: np.ndarray = g.get("time", np.zeros(0))
        self.phase: np.ndarray = g.get("phase", np.zeros(0, dtype=np.int32))
        empty = {"names": [], "units": [], "values": np.zeros((len(self.time), 0))}
        self.x = Variables(**g.get("x", empty))
        self.z = Variables(**g.get("z", empty))
        self.u = Variables(**g.get("u", empty))
        self.outputs = Variables(**g.get("outputs", empty))
        grid_doc = self._doc.get("grid") or {}
        self.theta: dict[str, float] = {
            k: (math.nan if v["value"] is None else v["value"])
            for k, v in (grid_doc.get("theta") or {}).items()}
        self.theta_units: dict[str, str] = {
            k: v["unit"] for k, v in (grid_doc.get("theta") or {}).items()}

    @classmethod
    def _from_result(cls, result: Any) -> Solution:
        return cls(result.document(), result.grid(), result=result)

    # -- status --------------------------------------------------------------------------------

    @property
    def name(self) -> str:
        return str(self._doc.get("name", ""))

    @property
    def succeeded(self) -> bool:
        """True if every homotopy stage succeeded (the last with Solve_Succeeded)."""
        return bool(self._doc.get("succeeded", False))

    @property
    def status(self) -> str:
        """IPOPT's status: Solve_Succeeded, or that of the stage that failed."""
        if self.succeeded:
            return "Solve_Succeeded"
        f = self._doc.get("failure")
        return str(f.get("ipopt_status", "?")) if f else "Not_Solved"

    @property
    def failure(self) -> dict[str, Any] | None:
        """stage, ipopt_status, worst_constraint, worst_violation of a failed solve."""
        return self._doc.get("failure")

    def raise_for_status(self) -> Solution:
        """Raises :class:`SolverError` (with the IPOPT status) unless the solve succeeded."""
        if not self.succeeded:
            f = self.failure or {}
            raise SolverError(
                f"solve of {self.name!r} failed in stage {f.get('stage', '?')!r}: IPOPT status "
                f"{self.status}; worst constraint {f.get('worst_constraint') or '(none)'} "
                f"(violation {f.get('worst_violation')})", self.status, str(f.get("stage", "")),
                self)
        return self

    # -- report --------------------------------------------------------------------------------

    @property
    def summary(self) -> dict[str, Any] | None:
        """The summary of solution.json (SI units; key suffixes name the unit)."""
        return self._doc.get("summary")

    @property
    def checks(self) -> dict[str, Any] | None:
        """Constraint checks re-evaluated from the grid (not taken from the solver)."""
        return self._doc.get("checks")

    @property
    def stages(self) -> list[dict[str, Any]]:
        """One report per homotopy stage (name, ipopt_status, iterations, wall_time_s, ...)."""
        return list(self._doc.get("stages", []))

    @property
    def iterations(self) -> int:
        return int(self._doc.get("total_iterations", 0))

    @property
    def solve_time_s(self) -> float:
        return float(self._doc.get("solve_time_s", 0.0))

    @property
    def build_time_s(self) -> float:
        return float(self._doc.get("build_time_s", 0.0))

    @property
    def problem(self) -> dict[str, Any]:
        """The problem that was solved, in scenario layout (as solution.json echoes it)."""
        return copy.deepcopy(self._doc.get("problem", {}))

    def _summary(self, key: str) -> Any:
        s = self.summary
        return None if s is None else s.get(key)

    average_power_W = property(lambda self: self._summary("average_power_W"),
                               doc="Average power P̄ over the period [W].")
    period_s = property(lambda self: self._summary("period_s"), doc="Period T [s].")
    t_ro_s = property(lambda self: self._summary("t_ro_s"), doc="Reel-out time [s].")
    t_ri_s = property(lambda self: self._summary("t_ri_s"), doc="Reel-in time [s].")
    induction_factor = property(lambda self: self._summary("induction_factor"),
                                doc="Averaged induction factor a [-].")
    radius_m = property(lambda self: self._summary("radius_m"),
                        doc="Flight-cylinder radius R [m] (None without the cylinder).")
    elevation_deg = property(lambda self: self._summary("elevation_deg"),
                             doc="Cylinder elevation θe [deg] (None without the cylinder).")
    power_density_W_per_m2 = property(
        lambda self: self._summary("power_density_W_per_m2"),
        doc="Power density ρ_circle P̄/(πR²) [W/m² = MW/km²] (None without the cylinder).")
    power_per_wing_area_W_per_m2 = property(
        lambda self: self._summary("power_per_wing_area_W_per_m2"),
        doc="P̄/(|K| S) [W/m²].")
    diam_t_m = property(lambda self: self._summary("diam_t_m"), doc="Main-tether diameter [m].")
    diam_s_m = property(lambda self: self._summary("diam_s_m"),
                        doc="Secondary-tether diameter [m] (M-AWES).")
    l_s_m = property(lambda self: self._summary("l_s_m"),
                     doc="Secondary-tether length [m] (M-AWES).")
    phi0_deg = property(lambda self: self._summary("phi0_deg"),
                        doc="No-overlap half-plane angle [deg] (M-AWES with no-overlap).")
    l_t_min_m = property(lambda self: self._summary("l_t_min_m"), doc="Shortest tether [m].")
    l_t_max_m = property(lambda self: self._summary("l_t_max_m"), doc="Longest tether [m].")
    max_tension_N = property(lambda self: self._summary("max_tension_N"),
                             doc="Largest tether tension [N].")
    max_airspeed_m_per_s = property(lambda self: self._summary("max_airspeed_m_per_s"),
                                    doc="Largest airspeed [m/s].")
    wing_area_m2 = property(lambda self: self._summary("wing_area_m2"), doc="Wing area S [m²].")
    kite_mass_kg = property(lambda self: self._summary("kite_mass_kg"),
                            doc="Mass of one aircraft [kg].")

    # -- files ---------------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """The whole solution.json document (schema awefarm.solution/1) as Python objects."""
        if self._full is None:
            if self._result is not None:
                self._full = json.loads(self._result.json_text())
            else:
                self._full = copy.deepcopy(self._doc)
        return copy.deepcopy(self._full)

    def to_json(self, path: PathLike) -> None:
        """Writes solution.json (the same document as ``awefarm solve``) to ``path``."""
        if self._result is not None:
            text = self._result.json_text()
        else:
            text = json.dumps(self._doc, indent=1) + "\n"
        _write_atomic(Path(os.fspath(path)), text)

    def save(self, directory: PathLike, *, figures: bool = True) -> list[str]:
        """Writes the files of ``awefarm solve --out directory``: solution.json; for a
        converged solve also trajectory.csv, nlp_point.json and (``figures``) orbit.* and
        timeseries.* (SVG, PNG, PDF). All or nothing; returns the paths."""
        directory = Path(os.fspath(directory))
        if self._result is not None:
            return list(self._result.save(str(directory), figures))
        return _copy_solution_files(self, directory, figures)

    @classmethod
    def load(cls, path: PathLike) -> Solution:
        """Reads a solution folder written by ``awefarm solve`` or :meth:`save` (or its
        solution.json)."""
        path = Path(os.fspath(path))
        file = path / "solution.json" if path.is_dir() else path
        try:
            doc = json.loads(file.read_text(encoding="utf-8"))
        except (OSError, ValueError) as e:
            raise InputError(f"solution = {file}: cannot be read as solution.json ({e})",
                             "solution", str(file), "cannot be read as solution.json") from e
        if not isinstance(doc, dict) or doc.get("schema") != "awefarm.solution/1":
            raise InputError(f"solution = {file}: is not an awefarm.solution/1 document",
                             "solution", str(file), "is not an awefarm.solution/1 document")
        grid = None
        if doc.get("grid"):
            grid = _grid_from_document(doc["grid"], _csv_columns(file.parent / "trajectory.csv"))
        light = {k: v for k, v in doc.items() if k != "grid"}
        if doc.get("grid"):
            light["grid"] = {k: v for k, v in doc["grid"].items()
                             if k not in ("time", "phase", "x", "z", "u", "outputs")}
        sol = cls(light, grid, directory=file.parent)
        sol._full = doc
        return sol

    def _start_point(self) -> Any:
        """The final NLP point (to start another solve from)."""
        if self._result is not None:
            p = self._result.final_point()
            if p is not None:
                return p
        elif self._dir is not None and (self._dir / "nlp_point.json").exists():
            return _core.load_nlp_point(str(self._dir / "nlp_point.json"))
        raise InputError(f"start = {self.name}: must be a converged solution with its final point "
                         f"(status {self.status})", "start", self.name,
                         "must be a converged solution with its final point")

    def pareto_point(self, *, seed: bool = False) -> dict[str, Any]:
        """This solution as a point of a Pareto front (a row of pareto.json's points)."""
        if self._result is not None:
            return self._result.pareto_point(seed)
        return _core.pareto_point(self.to_dict(), seed)

    # -- tables --------------------------------------------------------------------------------

    def to_pandas(self) -> Any:
        """The grid as a pandas DataFrame: time, phase and one column per component
        ("q21[0]", ..., "tension10", ...). Needs pandas (Debian: python3-pandas)."""
        try:
            import pandas as pd  # type: ignore[import-not-found]
        except ImportError as e:
            raise ImportError("Solution.to_pandas needs pandas (Debian: apt-get install "
                              "python3-pandas)") from e
        columns: dict[str, np.ndarray] = {"time": self.time, "phase": self.phase}
        for block in (self.x, self.z, self.u, self.outputs):
            for k, name in enumerate(block.component_names):
                columns[name if name not in columns else f"{name} ({k})"] = block.values[:, k]
        return pd.DataFrame(columns)

    def __repr__(self) -> str:
        if self.summary is None:
            return f"<Solution {self.name!r}: {self.status}, no grid>"
        parts = [f"P = {self.average_power_W / 1e3:.3g} kW"]
        if self.radius_m is not None:
            parts.append(f"R = {self.radius_m:.3g} m")
        if self.power_density_W_per_m2 is not None:
            parts.append(f"PD = {self.power_density_W_per_m2:.3g} MW/km2")
        n = self.problem.get("ocp", {}).get("n_intervals", "?")
        return (f"<Solution {self.name!r}: {self.status}, {', '.join(parts)}, {n} intervals, "
                f"{len(self.time)} grid points>")


def _csv_columns(path: Path) -> list[str]:
    """The column names of a trajectory.csv ("q21[0] [m]" → "q21[0]"); [] if there is none."""
    try:
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip()
    except OSError:
        return []
    return [h.rsplit(" [", 1)[0] for h in header.split(",")] if header else []


def _copy_solution_files(sol: Solution, directory: Path, figures: bool) -> list[str]:
    """save() of a loaded solution: its solution.json and the files beside it, all or nothing."""
    directory.mkdir(parents=True, exist_ok=True)
    staging = directory / f".awefarm-staging-{os.getpid()}-{threading.get_ident()}"
    staging.mkdir()
    try:
        names = ["solution.json"]
        (staging / "solution.json").write_text(json.dumps(sol.to_dict(), indent=1) + "\n",
                                               encoding="utf-8")
        if sol.succeeded and sol._dir is not None:
            wanted = ["trajectory.csv", "nlp_point.json"]
            if figures:
                wanted += [f"{s}.{e}" for s in ("orbit", "timeseries") for e in ("svg", "png", "pdf")]
            for n in wanted:
                src = sol._dir / n
                if src.exists():
                    shutil.copyfile(src, staging / n)
                    names.append(n)
        for n in names:
            os.replace(staging / n, directory / n)
        return [str(directory / n) for n in names]
    finally:
        shutil.rmtree(staging, ignore_errors=True)


# ---------------------------------------------------------------------------------------------
# solving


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


def _as_scenario(scenario: Scenario | PathLike | Mapping[str, Any]) -> Scenario:
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, Mapping):
        return Scenario.from_dict(scenario)
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.load(scenario)
    raise TypeError(f"scenario must be a Scenario, a path or a dict, not {type(scenario).__name__}")


def _start_of(start: Solution | PathLike | None) -> Any:
    if start is None:
        return None
    if isinstance(start, Solution):
        return start._start_point()
    path = Path(os.fspath(start))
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
    sc = _as_scenario(scenario)
    if progress is not None and not callable(progress):
        raise TypeError("progress must be callable (stage, iteration, objective, inf_pr, inf_du)")
    n = None if intervals is None else _intervals(intervals)
    result = _core.solve(sc._problem, n, _start_of(start), progress)
    return Solution._from_result(result)


class _Pool:
    """Solves in worker threads (the GIL is released while solving) with one stop flag: Ctrl-C
    or an error in the calling thread stops every running solve at its next IPOPT iteration."""

    def __init__(self, jobs: int) -> None:
        self._ex = ThreadPoolExecutor(max_workers=jobs, thread_name_prefix="awefarm")
        self._stop = threading.Event()
        self.running: dict[Future[Solution], Any] = {}

    def submit(self, key: Any, scenario: Scenario, start: Solution | None = None) -> None:
        def go_on(*_: Any) -> bool:
            return not self._stop.is_set()

        self.running[self._ex.submit(solve, scenario, start=start, progress=go_on)] = key

    def next_done(self) -> tuple[Any, Solution]:
        done, _ = wait(list(self.running), return_when=FIRST_COMPLETED)
        fut = next(iter(done))
        key = self.running.pop(fut)
        return key, fut.result()

    def __enter__(self) -> _Pool:
        return self

    def __exit__(self, *exc: Any) -> None:
        self._stop.set()  # an exception (KeyboardInterrupt) stops the others; no-op when done
        self._ex.shutdown(wait=True, cancel_futures=True)


def _labels(cases: str | Sequence[str]) -> list[str]:
    items = [c for c in cases.replace(",", " ").split()] if isinstance(cases, str) else list(cases)
    if isinstance(cases, str) and len(items) == 1 and len(items[0]) > 1:
        items = list(items[0])  # "ABCDE"
    table_labels = [r["case"] for r in paper_table()]
    for c in items:
        if c not in table_labels:
            raise InputError(f"cases = {cases!r}: must list labels among A, B, C, D, E "
                             "(paper Table I)", "cases", repr(cases),
                             "must list labels among A, B, C, D, E (paper Table I)")
    if not items:
        raise InputError(f"cases = {cases!r}: must list at least one of A-E", "cases",
                         repr(cases), "must list at least one of A-E")
    return items


def _rel(ours: float, paper: float) -> float:
    return (ours - paper) / paper if paper != 0 else 0.0


def _table_row(label: str, paper: Mapping[str, Any], sol: Solution) -> dict[str, Any]:
    ok = sol.succeeded and sol.summary is not None
    row: dict[str, Any] = {
        "case": label, "system": paper["system"], "span_m": paper["span_m"], "succeeded": ok,
        "exit_code": 0 if ok else 3,
        "paper": {"a": paper["a"], "R_m": paper["R_m"], "PD_MW_per_km2": paper["PD_MW_per_km2"],
                  "P_kW": paper["P_kW"]}}
    if ok:
        s = sol.summary or {}
        a, r, pd = s["induction_factor"], s["radius_m"], s["power_density_W_per_m2"]
        p = s["average_power_W"] / 1e3
        # Independent check: PD = ρ_circle P̄/(π R²) from the reported numbers (paper Sec. IV-C).
        rho = sol.problem["ocp"]["packing_density"]
        pd_check = rho * p * 1e3 / (math.pi * r * r)
        row["ours"] = {"a": a, "R_m": r, "PD_MW_per_km2": pd, "P_kW": p,
                       "theta_e_deg": s["elevation_deg"], "period_s": s["period_s"],
                       "pd_identity_error": abs(pd_check - pd) / pd}
        row["relative_difference"] = {"a": _rel(a, paper["a"]), "R": _rel(r, paper["R_m"]),
                                      "PD": _rel(pd, paper["PD_MW_per_km2"]),
                                      "P": _rel(p, paper["P_kW"])}
        row["iterations"] = sol.iterations
        row["solve_time_s"] = sol.solve_time_s
        row["checks"] = sol.checks
    else:
        f = sol.failure or {}
        row["failure"] = f"{f.get('ipopt_status', '?')} in stage {f.get('stage', '?')}"
    return row


def table(cases: str | Sequence[str] = "ABCDE", *, jobs: int | None = None,
          intervals: int | None = None, max_iter: int | None = None, u_ref: float | None = None,
          omega_max_deg: float | None = None, acceleration_limit: bool = False,
          verbose: bool = False) -> dict[str, Any]:
    """The paper's Table I recomputed (``awefarm table``): the cases solved in ``jobs`` threads
    (default: one per core), returned as table.json's document (schema awefarm.table/1: rows
    with ours, paper, relative_difference, checks, or failure). Settings as in
    :func:`paper_case`; ``max_iter`` per homotopy stage; ``verbose`` prints one line per case on
    stderr."""
    labels = _labels(cases)
    scenarios = {l: paper_case(l, intervals=intervals, u_ref=u_ref, omega_max_deg=omega_max_deg,
                               acceleration_limit=acceleration_limit) for l in labels}
    if max_iter is not None:
        m = _integer("max_iter", max_iter, 1)
        for sc in scenarios.values():
            sc.set("solver.max_iter", m)
    n_jobs = _jobs(jobs)
    published = {r["case"]: r for r in paper_table()}
    t0 = time.monotonic()
    solutions: dict[str, Solution] = {}
    with _Pool(n_jobs) as pool:
        pending = list(labels)
        while pending or pool.running:
            while pending and len(pool.running) < n_jobs:
                label = pending.pop(0)
                pool.submit(label, scenarios[label])
                if verbose:
                    print(f"[table] case {label} started ({time.monotonic() - t0:.0f} s)",
                          file=sys.stderr)
            label, sol = pool.next_done()
            solutions[label] = sol
            if verbose:
                print(f"[table] case {label} finished: {sol.status} ({len(solutions)}/"
                      f"{len(labels)} done, {time.monotonic() - t0:.0f} s)", file=sys.stderr)
    rows = [_table_row(l, published[l], solutions[l]) for l in labels]
    return {
        "schema": "awefarm.table/1",
        "source": "paper Table I (De Schutter, Harzer, Diehl, Sec. V-A) recomputed",
        "settings": {"u_ref_m_per_s": 10.0 if u_ref is None else float(u_ref),
                     "acceleration_limit_12g": bool(acceleration_limit),
                     "omega_max_deg_per_s": 360.0 if omega_max_deg is None else float(omega_max_deg),
                     "intervals": intervals if intervals is not None else "paper (40 / 100)"},
        "wall_time_s": time.monotonic() - t0,
        "rows": rows,
    }


def _radii_spec(radii: str | int | Sequence[float]) -> str | list[float]:
    if isinstance(radii, str):
        _core.sweep_radii(radii, 1.0)  # checks the syntax now, before anything is solved
        return radii
    if isinstance(radii, (int, np.integer)) and not isinstance(radii, bool):
        spec = str(int(radii))
        _core.sweep_radii(spec, 1.0)
        return spec
    if isinstance(radii, Sequence) or isinstance(radii, np.ndarray):
        values = [_number("radii", r) for r in radii]
        if not values or any(r <= 0 for r in values):
            raise InputError(f"radii = {list(radii)!r}: must be a non-empty list of radii > 0 [m]",
                             "radii", repr(list(radii)), "must be a non-empty list of radii > 0 [m]")
        return sorted(values)
    raise InputError(f"radii = {radii!r}: must be 'auto', a count N, 'FROM:TO:STEP' or a list of "
                     "radii [m]", "radii", repr(radii),
                     "must be 'auto', a count N, 'FROM:TO:STEP' or a list of radii [m]")


def pareto(scenario: Scenario | PathLike | Mapping[str, Any], *,
           radii: str | int | Sequence[float] = "auto", jobs: int | None = None,
           seed: Solution | None = None, intervals: int | None = None,
           max_iter: int | None = None, verbose: bool = False) -> dict[str, Any]:
    """The Pareto front of power density against power per wing area (``awefarm pareto``,
    paper Sec. V-B), returned as pareto.json's document (schema awefarm.pareto/1).

    The PD-optimal solution (``seed``; solved first unless given) fixes R*; then orbits at fixed,
    increasing R (``radii``: "auto" = R*·1.15^i until the cylinder is inactive or P̄ stops growing,
    a count N = R*·3^(i/N), "FROM:TO:STEP", or a list of radii [m]) are solved in ``jobs``
    threads, each warm-started from the finished point with the largest smaller R.
    """
    sc = _as_scenario(scenario).copy()
    if intervals is not None:
        sc.set("ocp.n_intervals", _intervals(intervals))
    if max_iter is not None:
        sc.set("solver.max_iter", _integer("max_iter", max_iter, 1))
    full = sc.to_dict(full=True)
    if not full["model"]["flight_cylinder"]:
        raise InputError("model.flight_cylinder = false: must be true for a Pareto sweep (the "
                         "sweep fixes the cylinder radius R)", "model.flight_cylinder", "false",
                         "must be true for a Pareto sweep (the sweep fixes the cylinder radius R)")
    if "fixed_radius" in full["ocp"]:
        r = full["ocp"]["fixed_radius"]
        raise InputError(f"ocp.fixed_radius = {r}: must be unset for a Pareto sweep (the sweep "
                         "starts from the PD optimum, R free)", "ocp.fixed_radius", str(r),
                         "must be unset for a Pareto sweep (the sweep starts from the PD "
                         "optimum, R free)")
    if full["ocp"]["objective"] != "power_density":
        o = full["ocp"]["objective"]
        raise InputError(f"ocp.objective = {o}: must be \"power_density\" for a Pareto sweep",
                         "ocp.objective", o, "must be \"power_density\" for a Pareto sweep")
    spec = _radii_spec(radii)
    n_jobs = _jobs(jobs)
    t0 = time.monotonic()

    if seed is None:
        if verbose:
            print("[pareto] solving the PD-optimal seed (R free)", file=sys.stderr)
        seed = solve(sc)
    elif not isinstance(seed, Solution):
        raise TypeError("seed must be a Solution")
    elif seed.problem != sc._problem.echo():
        raise InputError(f"seed = {seed.name}: must be a solution of this scenario (the same "
                         "problem)", "seed", seed.name,
                         "must be a solution of this scenario (the same problem)")
    seed_row = seed.pareto_point(seed=True)
    if not seed_row["converged"]:
        raise SolverError(f"the PD-optimal seed failed ({seed_row['status']})", seed.status,
                          str((seed.failure or {}).get("stage", "")), seed)
    r_star = seed_row["radius_m"]
    if verbose:
        print(f"[pareto] seed: R* = {r_star:.3f} m, PD {seed_row['power_density_MW_per_km2']:.3f}"
              f" MW/km2 ({time.monotonic() - t0:.0f} s)", file=sys.stderr)
    if isinstance(spec, str):
        todo = list(_core.sweep_radii(spec, r_star))
        spec_text = spec
    else:
        todo = [r for r in spec if r > r_star * (1 + 1e-6)]
        spec_text = ",".join(f"{r:g}" for r in spec)
    if not todo:
        raise InputError(f"radii = {spec_text}: gives no radius above the PD-optimal "
                         f"R* = {r_star:.4g} m", "radii", spec_text,
                         f"gives no radius above the PD-optimal R* = {r_star:.4g} m")

    done: dict[float, dict[str, Any]] = {}
    start_of: dict[float, Solution] = {r_star: seed}

    def inactive_radius() -> float:
        # Where the front ends: the smallest R with the cylinder inactive, or where P̄ grew by
        # less than 0.5 % from the next smaller converged radius (as `awefarm pareto`).
        prev = seed_row["average_power_kW"]
        for r in sorted(done):
            p = done[r]
            if not p["converged"]:
                continue
            if p["cylinder_inactive"] or p["average_power_kW"] < prev * 1.005:
                return r
            prev = p["average_power_kW"]
        return math.inf

    with _Pool(n_jobs) as pool:
        nxt = 0
        while True:
            while len(pool.running) < n_jobs and nxt < len(todo):
                r = todo[nxt]
                nxt += 1
                if r in done or r > inactive_radius():
                    continue
                warm = max(k for k in start_of if k < r)
                pool.submit(r, sc.copy().set("ocp.fixed_radius", r), start_of[warm])
                if verbose:
                    print(f"[pareto] R = {r:.3f} m started (warm start from R = {warm:.3f} m)",
                          file=sys.stderr)
            if not pool.running:
                break
            r, sol = pool.next_done()
            row = sol.pareto_point(seed=False)
            row["radius_m"] = r
            done[r] = row
            if row["converged"]:
                start_of[r] = sol
            if verbose:
                print(f"[pareto] R = {r:.3f} m {row['status']}: PD "
                      f"{row['power_density_MW_per_km2']:.3f} MW/km2, P "
                      f"{row['average_power_kW']:.2f} kW ({time.monotonic() - t0:.0f} s)",
                      file=sys.stderr)

    rows = [seed_row] + [done[r] for r in sorted(done)]
    points, trends = _core.pareto_front(rows)
    converged = [p for p in points if p["converged"]]
    p_max = max([seed_row["average_power_kW"]] + [p["average_power_kW"] for p in converged])
    pd_min = min([seed_row["power_density_MW_per_km2"]] +
                 [p["power_density_MW_per_km2"] for p in converged])
    r_in = inactive_radius()
    return {
        "schema": "awefarm.pareto/1",
        "source": "paper Sec. V-B: PD against P_S at fixed, increasing R",
        "scenario": sc.source,
        "name": sc.name,
        "radii": spec_text,
        "seed_radius_m": r_star,
        "front_ends_at_m": None if math.isinf(r_in) else r_in,
        "not_solved_beyond_inactive_m": [r for r in todo if r not in done],
        "power_gain": p_max / seed_row["average_power_kW"],
        "power_density_loss": seed_row["power_density_MW_per_km2"] / pd_min,
        "trends": trends or "PD non-increasing, P non-decreasing in R",
        "all_converged": all(p["converged"] for p in points),
        "points": points,
    }


def powercurve(scenario: Scenario | PathLike | Mapping[str, Any], *, wind_speeds: str,
               radius: str | None = None, fixed_radius: float | None = None,
               elevation_deg: float | None = None, design: Solution | None = None,
               site: PathLike | Mapping[str, Any] | None = None, jobs: int | None = None,
               intervals: int | None = None, max_iter: int | None = None,
               out: PathLike | None = None, figures: bool = True,
               verbose: bool = False) -> dict[str, Any]:
    """The power curve of a unit and its annual energy (``awefarm powercurve``,
    docs/powercurve.md), returned as powercurve.json's document (schema awefarm.powercurve/1).

    The orbit is re-optimised at each speed u_ref of ``wind_speeds`` ("FROM:TO:STEP" [m/s]): the
    design point (the speed nearest the scenario's u_ref) first, then outward both ways, each
    point warm-started from its side's last operating point, in ``jobs`` threads (one per side).
    The cylinder is fixed (``fixed_radius`` [m] and ``elevation_deg``, or the R and θe of a
    ``design`` solution, or the scenario's ocp.fixed_radius) or free (``radius="free"``: the
    PD-optimal design at each speed). ``site`` is a farm scenario with the wind resource (None:
    Weibull k 2, mean 7 m/s at 100 m). With ``out`` powercurve.json, powercurve.csv and (with
    ``figures``) the figures are written there. Raises :class:`SolverError` if the design point
    fails.
    """
    sc = _as_scenario(scenario).copy()
    if intervals is not None:
        sc.set("ocp.n_intervals", _intervals(intervals))
    if max_iter is not None:
        sc.set("solver.max_iter", _integer("max_iter", max_iter, 1))
    if design is not None and not isinstance(design, Solution):
        raise TypeError("design must be a Solution")
    site_text, site_source = _scenario_text(site)
    plan = _core.powercurve_plan(
        sc._problem, str(wind_speeds), "" if radius is None else str(radius),
        None if fixed_radius is None else _number("fixed_radius", fixed_radius),
        None if elevation_deg is None else _number("elevation", elevation_deg),
        None if design is None else design.to_dict(), "" if design is None else design.name,
        site_text, site_source)
    speeds = list(plan.speeds)
    n_jobs = _jobs(jobs)
    t0 = time.monotonic()
    schedule = _core.CurveSchedule(len(speeds), plan.design)
    solutions: list[Solution | None] = [None] * len(speeds)

    with _Pool(n_jobs) as pool:
        def scenario_at(keys: Sequence[tuple[str, float]]) -> Scenario:
            point = sc.copy()
            for key, value in keys:
                point.set(key, value)
            return point

        def submit_ready() -> None:
            for i, warm in schedule.take_ready():
                if plan.two_step(warm):
                    # First the new speed on the neighbour's cylinder, then the cylinder freed.
                    s = solutions[warm].summary
                    keys = plan.start_keys(i, s["radius_m"], s["elevation_deg"])
                    pool.submit((i, True), scenario_at(keys), solutions[warm])
                else:
                    pool.submit((i, False), scenario_at(plan.point_keys(i)),
                                None if warm is None else solutions[warm])
                if verbose:
                    start = "cold" if warm is None else f"warm start from {speeds[warm]:g} m/s"
                    print(f"[powercurve] u_ref = {speeds[i]:g} m/s started ({start})",
                          file=sys.stderr)

        submit_ready()
        while pool.running:
            (i, first_step), sol = pool.next_done()
            s = sol.summary if sol.succeeded else None
            operating = s is not None and s["average_power_W"] > 0
            if first_step and operating:
                pool.submit((i, False), scenario_at(plan.point_keys(i)), sol)
                continue
            solutions[i] = sol
            if i == plan.design and operating and plan.fixed_mode and plan.elevation_deg is None:
                plan.elevation_deg = s["elevation_deg"]  # the other points fly at its θe
            if verbose:
                what = (f"P {s['average_power_W'] / 1e3:.2f} kW, R {s['radius_m']:.2f} m"
                        if s is not None else sol.status)
                print(f"[powercurve] u_ref = {speeds[i]:g} m/s {sol.status}: {what} "
                      f"({time.monotonic() - t0:.0f} s)", file=sys.stderr)
            schedule.finished(i, operating)
            submit_ready()

    if not schedule.design_operating:
        d = solutions[plan.design]
        assert d is not None
        raise SolverError(f"the design point at u_ref = {speeds[plan.design]:g} m/s failed "
                          f"({d.status})", d.status, str((d.failure or {}).get("stage", "")), d)
    doc = _core.powercurve_document(plan, [None if x is None else x.to_dict() for x in solutions],
                                    sc.source or "", [])
    if out is not None:
        _core.write_powercurve_files(doc, os.fspath(out), figures)
    return doc


# ---------------------------------------------------------------------------------------------
# farm and simulation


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
    text, source = _scenario_text(scenario)
    overrides: dict[str, Any] = {}
    for k, v in (("wind_speed", wind_speed), ("elevation_deg", elevation_deg),
                 ("wind_direction_deg", wind_direction_deg), ("park_diameter", park_diameter),
                 ("unit_diameter", unit_diameter), ("l_min", l_min),
                 ("packing_density", packing_density)):
        if v is not None:
            overrides[k] = _number(k, v)
    if units is not None:
        overrides["units"] = _integer("units", units, 0)
    return _core.farm(text, source, overrides, "" if out is None else os.fspath(out), figures)


def simulate(scenario: PathLike | Mapping[str, Any], *,
             out: PathLike | None = None) -> dict[str, Any]:
    """Integrates the DAE of one system with IDAS (``awefarm simulate``, docs/simulation.md):
    returns trajectory.json's document (schema awefarm.simulate/1) with ``rows`` as a numpy
    array (samples × ``columns``). With ``out`` the CLI's files are written there."""
    text, source = _scenario_text(scenario)
    return _core.simulate(text, source, "" if out is None else os.fspath(out))
