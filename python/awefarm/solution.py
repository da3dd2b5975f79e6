"""Solutions: a solved (or failed) orbit, what ``awefarm solve`` writes to its folder."""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import _convert, _core
from ._convert import PathLike
from ._errors import InputError, SolverError

__all__ = ["Solution", "Variables"]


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
        self._file: Path | None = None  # the solution.json it was loaded from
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
        """Constraint checks re-evaluated from the grid (not taken from the solver) and the
        IDAS verification of the optimum: solution.json's checks (see :meth:`to_dict`)."""
        return copy.deepcopy(self._document().get("checks"))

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
        """The whole solution.json document (schema awefarm.solution/1) as ``awefarm solve``
        writes it, as Python objects. For a solve of this session the library builds it once,
        on first use, with the IDAS verification of the optimum (and the multi-start report)."""
        return copy.deepcopy(self._document())

    def _document(self) -> dict[str, Any]:
        if self._full is None:
            self._full = json.loads(self._result.json_text())
        return self._full

    def to_json(self, path: PathLike) -> None:
        """Writes solution.json (the document of :meth:`to_dict`) to ``path`` (atomically)."""
        target = _convert.path("path", path)
        if self._result is not None:
            _core.write_file(target, self._result.json_text())
        else:
            assert self._file is not None
            _core.write_file(target, self._file.read_text(encoding="utf-8"))

    def save(self, directory: PathLike, *, figures: bool = True) -> list[str]:
        """Writes the files of ``awefarm solve --out directory`` (the library's function that
        the command calls): solution.json; for a converged solve also trajectory.csv,
        nlp_point.json and (``figures``) orbit.* and timeseries.* (SVG, PNG, PDF). All or
        nothing; returns the paths. A loaded solution copies its folder's files."""
        target = _convert.path("directory", directory)
        if self._result is not None:
            return list(self._result.save(target, bool(figures)))
        assert self._file is not None  # a Solution is a solve's result or a loaded file
        files = {"solution.json": self._file.read_bytes()}
        if self.succeeded and self._dir is not None:
            wanted = ["trajectory.csv", "nlp_point.json"]
            if figures:
                wanted += [f"{s}.{e}" for s in ("orbit", "timeseries") for e in ("svg", "png", "pdf")]
            for n in wanted:
                if (self._dir / n).exists():
                    files[n] = (self._dir / n).read_bytes()
        return list(_core.write_folder(target, files))

    @classmethod
    def load(cls, path: PathLike) -> Solution:
        """Reads a solution folder written by ``awefarm solve`` or :meth:`save` (or its
        solution.json)."""
        path = Path(_convert.path("solution", path))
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
        sol._file = file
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
