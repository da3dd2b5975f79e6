"""Batches of solves: ``awefarm table``, ``pareto``, ``powercurve`` and ``study`` from Python.

Each function converts its arguments and calls the library's driver, the same function the
command calls, with the run engine's thread backend: every solve runs on a thread of this
process through the library's solve-to-folder function (the command forks ``awefarm solve``
children instead), so the folders and documents are those of the command. The result is the
document the driver wrote (table.json, pareto.json, powercurve.json, study.json) as a
:class:`SweepResult`.
"""

from __future__ import annotations

import contextlib
import copy
import json
import os
import shutil
import signal
import tempfile
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from . import _convert, _core
from ._convert import PathLike
from ._errors import SolverError
from .scenario import Scenario, as_scenario
from .solution import Solution

__all__ = ["SweepResult", "pareto", "powercurve", "study", "table"]


class SweepResult(dict):  # type: ignore[type-arg]
    """A batch's document (the JSON file the command writes) as a dict, with

    * ``folder``: where the runs were written (None when ``out`` was not given: the runs were
      solved in a temporary folder, removed afterwards);
    * ``exit_code``: the command's (0 every run converged, 3 some did not);
    * ``to_pandas()``: its rows (table), points (pareto, powercurve) or runs (study) as a pandas
      DataFrame, nested keys as dotted columns (needs pandas, Debian: python3-pandas).
    """

    rows_key = "rows"

    def __init__(self, doc: Mapping[str, Any], folder: Path | None, exit_code: int) -> None:
        super().__init__(doc)
        self.folder = folder
        self.exit_code = exit_code

    def to_pandas(self) -> Any:
        """The document's rows as a DataFrame (``pandas.json_normalize``)."""
        try:
            import pandas as pd  # type: ignore[import-not-found]
        except ImportError as e:
            raise ImportError("to_pandas needs pandas (Debian: apt-get install python3-pandas)"
                              ) from e
        key = {"awefarm.table/1": "rows", "awefarm.study/1": "runs"}.get(self.get("schema", ""),
                                                                         "points")
        return pd.json_normalize(self.get(key, []))


def _cases_text(cases: str | Sequence[str]) -> str:
    if isinstance(cases, str):
        text = _convert._text("cases", cases)
        # "ABCDE" (the labels run together) is the list A,B,C,D,E.
        return ",".join(text) if "," not in text and " " not in text and len(text) > 1 else text
    if isinstance(cases, Sequence) and all(isinstance(c, str) for c in cases):
        return ",".join(_convert._text("cases", c) for c in cases)
    raise TypeError("cases must be a string ('A,B' or 'AB') or a list of labels")


def _signal_name(code: int) -> str:
    try:
        return signal.Signals(code - 128).name
    except ValueError:
        return f"signal {code - 128}"


class _Folder:
    """The driver's --out: the given folder, or a temporary one removed at the end. Input files
    the package writes for the driver (a Scenario object, a design Solution, a dict) go into it,
    so that --resume finds them under the same name; they are removed again if the driver
    refuses its input (nothing written)."""

    def __init__(self, out: PathLike | None, kind: str) -> None:
        self.temporary = out is None
        if out is None:
            self.path = Path(tempfile.mkdtemp(prefix=f"awefarm-{kind}-"))
            self.created = True
        else:
            self.path = Path(_convert.path("out", out))
            self.created = not self.path.exists()
        self.inputs: list[Path] = []

    def write_input(self, name: str, text: str) -> str:
        p = self.path / name
        if p.exists():  # an earlier run's input: kept; the same one lets resume find it again
            if p.is_file() and p.read_bytes() == text.encode():
                return str(p)
            raise _convert.input_error("out", str(self.path), f"holds another {name} (of an "
                                       "earlier run): choose another folder")
        if not self.path.exists():
            self.path.mkdir(parents=True)
        _core.write_file(str(p), text)
        self.inputs.append(p)
        return str(p)

    def run(self, kind: str, call: Callable[[str], int]) -> SweepResult:
        try:
            code = call(str(self.path))
        except BaseException:
            self.discard_inputs()
            raise
        try:
            if code >= 128:
                if code - 128 == signal.SIGINT:
                    raise KeyboardInterrupt
                raise RuntimeError(f"awefarm {kind} interrupted by {_signal_name(code)}"
                                   + ("" if self.temporary else "; resume=True continues"))
            doc_file = self.path / f"{kind}.json"
            if not doc_file.exists():
                raise _failure(kind, self.path)
            doc = json.loads(doc_file.read_text(encoding="utf-8"))
            return SweepResult(doc, None if self.temporary else self.path, code)
        finally:
            if self.temporary:
                shutil.rmtree(self.path, ignore_errors=True)

    @contextlib.contextmanager
    def preparing(self) -> Iterator[None]:
        """Around the argument conversion: the input files written so far go if it fails."""
        try:
            yield
        except BaseException:
            self.discard_inputs()
            raise

    def discard_inputs(self) -> None:
        for p in self.inputs:
            p.unlink(missing_ok=True)
        if self.created and self.path.exists() and not any(self.path.iterdir()):
            self.path.rmdir()


def _failure(kind: str, folder: Path) -> SolverError:
    """The run a sweep cannot go on without (pareto's seed, powercurve's design point)."""
    run = {"pareto": "seed"}.get(kind)
    candidates = [folder / run] if run else sorted((folder / "points").glob("*"))
    for d in candidates:
        meta = d / "run.json"
        if not meta.exists():
            continue
        sol = d / "solution.json"
        solution = Solution.load(d) if sol.exists() else None
        status = solution.status if solution else json.loads(meta.read_text()).get("outcome", "")
        stage = str(((solution.failure if solution else None) or {}).get("stage", ""))
        if solution is None or not solution.succeeded:
            what = "the PD-optimal seed" if run else "the design point"
            return SolverError(f"awefarm {kind}: {what} failed ({status})", status, stage,
                               solution)
    return SolverError(f"awefarm {kind} wrote no {kind}.json", "", "", None)


def _common(jobs: Any, resume: Any, verbose: Any, intervals: Any = None, max_iter: Any = None,
            overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The options every batch command has (--jobs, --resume, --quiet, --intervals,
    --max-iter, --set)."""
    return dict(jobs=_convert.jobs(jobs), resume=bool(resume), quiet=not verbose,
                intervals=_convert.intervals(intervals),
                max_iter=_convert.optional_integer("max_iter", max_iter, 1),
                overrides=_convert.overrides(overrides))


def _scenario_file(scenario: Scenario | PathLike | Mapping[str, Any], folder: _Folder) -> str:
    """The scenario as a file for the driver: the file itself when it is one (or an unchanged
    Scenario.load of it), else written into the output folder as scenario.toml."""
    if isinstance(scenario, (str, os.PathLike)) and not isinstance(scenario, Scenario):
        return _convert.path("scenario", scenario)
    sc = as_scenario(scenario)
    if sc.source is not None:
        return sc.source
    return folder.write_input("scenario.toml", _core.to_toml(sc.to_dict()))


def table(cases: str | Sequence[str] = "A,B,C,D,E", *, out: PathLike | None = None,
          jobs: int | None = None, resume: bool = False, intervals: int | None = None,
          max_iter: int | None = None, u_ref: float | None = None,
          omega_max_deg: float | None = None, acceleration_limit: bool = False,
          overrides: Mapping[str, Any] | None = None, verbose: bool = False) -> SweepResult:
    """The paper's Table I recomputed (``awefarm table``, drivers::run_table): the cases solved in
    ``jobs`` threads (default: one per core), returned as table.json's document (schema
    awefarm.table/1). ``out`` keeps the folder (case_L/ per case, table.json, table.csv);
    ``u_ref``, ``omega_max_deg``, ``intervals``, ``max_iter`` as the command's options;
    ``acceleration_limit=True`` adds the 12 g limit (the override model.acceleration_limit);
    ``overrides`` are ``--set`` keys ({"bounds.ddl_t_max": 8}); ``verbose`` prints the engine's
    progress on stderr."""
    args = _common(jobs, resume, verbose, intervals, max_iter, overrides)
    if acceleration_limit:
        args["overrides"].append("model.acceleration_limit=true")
    args.update(cases=_cases_text(cases), u_ref=_convert.optional_number("u_ref", u_ref),
                omega_max_deg=_convert.optional_number("omega_max_deg", omega_max_deg))
    folder = _Folder(out, "table")
    return folder.run("table", lambda o: _core.run_table(out=o, **args))


def pareto(scenario: Scenario | PathLike | Mapping[str, Any], *,
           radii: str | int | Sequence[float] = "auto", out: PathLike | None = None,
           jobs: int | None = None, resume: bool = False, intervals: int | None = None,
           max_iter: int | None = None, overrides: Mapping[str, Any] | None = None,
           verbose: bool = False) -> SweepResult:
    """The Pareto front of power density against power per wing area (``awefarm pareto``,
    drivers::run_pareto; paper Sec. V-B), returned as pareto.json's document (awefarm.pareto/1).

    The PD-optimal seed (R free) fixes R*; then orbits at fixed, increasing R (``radii``:
    "auto" = R*·1.15^i until the cylinder is inactive or P̄ stops growing, a count N =
    R*·3^(i/N), "FROM:TO:STEP", or a list / numpy array of radii [m]), each warm-started from
    the finished point with the largest smaller R. Raises :class:`SolverError` if the seed
    fails."""
    if isinstance(radii, bool):
        raise TypeError("radii must be 'auto', a count, 'FROM:TO:STEP' or a list of radii")
    radii_text = str(int(radii)) if isinstance(radii, int) else _convert.values_text(
        "radii", radii, "m")
    folder = _Folder(out, "pareto")
    with folder.preparing():
        args = _common(jobs, resume, verbose, intervals, max_iter, overrides)
        args.update(scenario=_scenario_file(scenario, folder), radii=radii_text)
    return folder.run("pareto", lambda o: _core.run_pareto(out=o, **args))


def powercurve(scenario: Scenario | PathLike | Mapping[str, Any], *,
               wind_speeds: str | Sequence[float], radius: str | None = None,
               fixed_radius: float | None = None, elevation_deg: float | None = None,
               design: Solution | PathLike | None = None,
               site: PathLike | Mapping[str, Any] | None = None, out: PathLike | None = None,
               jobs: int | None = None, resume: bool = False, intervals: int | None = None,
               max_iter: int | None = None, overrides: Mapping[str, Any] | None = None,
               predictor: str = "off", predicted_max_iter: int | None = None,
               verbose: bool = False) -> SweepResult:
    """The power curve of a unit and its annual energy (``awefarm powercurve``,
    drivers::run_powercurve; docs/powercurve.md), returned as powercurve.json's document
    (awefarm.powercurve/1, with its ``coverage`` of the resource unchanged).

    The orbit is re-optimised at each speed u_ref of ``wind_speeds`` ("FROM:TO:STEP", or a list
    / numpy array [m/s]): the design point (the speed nearest the scenario's u_ref) first, then
    outward both ways, each warm-started from its side's last operating point. The cylinder is
    fixed (``fixed_radius`` [m] and ``elevation_deg``, or the R and θe of a ``design`` solution,
    or the scenario's ocp.fixed_radius) or free (``radius="free"``). ``site`` is a farm scenario
    (file or dict) with the wind resource (None: Weibull k 2, mean 7 m/s at 100 m).
    ``predictor`` ("off" or "secant") and ``predicted_max_iter`` are ``--predictor`` and
    ``--predicted-max-iter`` (the free cylinder's predicted step). Raises
    :class:`SolverError` if the design point fails."""
    folder = _Folder(out, "powercurve")
    with folder.preparing():
        scenario_file = _scenario_file(scenario, folder)
        if design is None:
            design_file = ""
        elif isinstance(design, Solution):
            design_file = (str(design._file) if design._file is not None else
                           folder.write_input("design_solution.json", design._result.json_text()))
        else:
            design_file = _convert.path("design", design)
        if site is None:
            site_file = ""
        elif isinstance(site, Mapping):
            site_file = folder.write_input(
                "site.toml", _core.to_toml(_convert.nested(site, "site")))
        else:
            site_file = _convert.path("site", site)
        if radius is not None and not isinstance(radius, str):
            raise TypeError("radius must be None or 'free'")
        args = _common(jobs, resume, verbose, intervals, max_iter, overrides)
        args.update(scenario=scenario_file,
                    wind_speeds=_convert.values_text("wind_speeds", wind_speeds, "m/s"),
                    radius=radius or "",
                    fixed_radius=_convert.optional_number("fixed_radius", fixed_radius),
                    elevation_deg=_convert.optional_number("elevation", elevation_deg),
                    design=design_file, site=site_file, predictor=predictor)
        if predicted_max_iter is not None:
            args["predicted_max_iter"] = _convert.integer("predicted_max_iter",
                                                          predicted_max_iter, 1)
    return folder.run("powercurve", lambda o: _core.run_powercurve(out=o, **args))


def study(study: PathLike | Mapping[str, Any], *, out: PathLike | None = None,
          jobs: int | None = None, resume: bool = False, force: bool = False,
          verbose: bool = False) -> SweepResult:
    """A design study over scenario keys (``awefarm study``, drivers::run_study; docs/study.md),
    returned as study.json's document (awefarm.study/1). ``study`` is a study file or a dict in
    its layout (a relative ``base.scenario`` then resolves against the current folder); ``force``
    allows more than 200 runs. Unlike the command, ``out`` has no default folder: without it the
    runs are solved in a temporary folder."""
    folder = _Folder(out, "study")
    with folder.preparing():
        if isinstance(study, Mapping):
            # As written: the study file's factor keys are dotted names, not tables to expand.
            data = copy.deepcopy(dict(_convert.mapping(study, "study")))
            base = data.get("base")
            if isinstance(base, dict) and isinstance(base.get("scenario"), str):
                base["scenario"] = str(Path(base["scenario"]).resolve())
            study_file = folder.write_input("study.toml", _core.to_toml(data))
        else:
            study_file = _convert.path("study", study)
        args = _common(jobs, resume, verbose)
        del args["intervals"], args["max_iter"], args["overrides"]  # not options of `study`
    return folder.run("study", lambda o: _core.run_study(
        study_file=study_file, out=o, force=bool(force), **args))
