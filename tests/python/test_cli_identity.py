"""Python's table, pareto and powercurve are the CLI's: the same driver (io::run_table,
run_pareto, run_powercurve) with the run engine's thread backend (each run an in-process
`awefarm solve`) where the CLI forks `awefarm solve` children. The folders hold the same files,
the JSON documents the same keys and values, the CSV files, logs and SVG figures the same text:
everything but the measured times (and the run folders' absolute paths in the logs, cairo's
surface numbers in the SVG files)."""

import json
import re
import subprocess
from pathlib import Path

import pytest

import awefarm
from conftest import differences

#: Files whose bytes carry a creation time or are rasterised (PDF, PNG): compared by presence.
BINARY = {".pdf", ".png"}


def run_cli(exe: Path, *args: str) -> int:
    return subprocess.run([str(exe), *args, "--quiet"], capture_output=True).returncode


def files(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*") if p.is_file()}


def without_times(text: str, roots: tuple[Path, ...]) -> str:
    for r in roots:
        text = text.replace(str(r), "ROOT")
    return re.sub(r" +\d+(\.\d+)? s\b", " T s", text)  # right-aligned times: their padding too


def csv_without_times(text: str) -> list[list[str]]:
    rows = [line.split(",") for line in text.splitlines()]
    keep = [i for i, h in enumerate(rows[0]) if not h.endswith("time_s")] if rows else []
    return [[r[i] for i in keep if i < len(r)] for r in rows]


def svg_ids(text: str) -> str:
    """cairo numbers its surfaces per process ("surface406" in a long-lived process, "surface1"
    in a child): renumbered in order of appearance."""
    ids: dict[str, str] = {}
    return re.sub(r"surface\d+", lambda m: ids.setdefault(m.group(0), f"surface{len(ids)}"), text)


def assert_same_folders(py: Path, cli: Path) -> None:
    assert files(py) == files(cli)
    for name in sorted(files(py)):
        a, b = py / name, cli / name
        if a.suffix == ".json":
            d = differences(json.loads(a.read_text()), json.loads(b.read_text()))
            assert not d, (name, d[:5])
        elif a.suffix == ".csv":
            assert csv_without_times(a.read_text()) == csv_without_times(b.read_text()), name
        elif a.suffix in (".log", ".toml"):
            assert without_times(a.read_text(), (py, cli)) == \
                without_times(b.read_text(), (py, cli)), name
        elif a.suffix == ".svg":
            assert svg_ids(a.read_text()) == svg_ids(b.read_text()), name
        else:
            assert a.suffix in BINARY and a.stat().st_size > 0 and b.stat().st_size > 0, name


def test_table_is_the_cli_table(table_b, awefarm_exe, tmp_path):
    doc, py = table_b
    cli = tmp_path / "cli"
    assert run_cli(awefarm_exe, "table", "--cases", "B", "--intervals", "8", "--jobs", "1",
                   "--out", str(cli)) == 0
    assert_same_folders(py, cli)
    assert not differences(dict(doc), json.loads((cli / "table.json").read_text()))


def test_solution_save_is_awefarm_solve(solution_b, table_b, tmp_path):
    # The table's case_B/ was written by `awefarm solve` (in-process) from the case's scenario
    # file; Solution.save of the same problem solved in memory writes the same solution.json
    # (with the IDAS verification) and trajectory.csv.
    _, py = table_b
    solution_b.save(tmp_path, figures=False)
    ours = json.loads((tmp_path / "solution.json").read_text())
    cli = json.loads((py / "case_B" / "solution.json").read_text())
    assert ours["checks"]["verified"] is True
    assert not differences(ours, cli)
    assert (tmp_path / "trajectory.csv").read_text() == (py / "case_B" / "trajectory.csv").read_text()


def test_pareto_is_the_cli_pareto(source_dir, awefarm_exe, tmp_path):
    scenario = source_dir / "scenarios" / "paper_case_B.toml"
    py, cli = tmp_path / "py", tmp_path / "cli"
    doc = awefarm.pareto(scenario, radii=[25.0], intervals=8, jobs=1, out=py)
    assert run_cli(awefarm_exe, "pareto", str(scenario), "--radii", "25:25:1", "--intervals", "8",
                   "--jobs", "1", "--out", str(cli)) == 0
    assert_same_folders(py, cli)
    # The list [25.0] reaches the driver as the range the CLI was given.
    assert not differences(dict(doc), json.loads((cli / "pareto.json").read_text()))
    seed, point = doc["points"]
    assert seed["seed"] and point["radius_m"] == 25.0 and point["converged"]
    # Beyond the PD optimum a larger cylinder costs power density and gains power (Sec. V-B).
    assert point["power_density_MW_per_km2"] < seed["power_density_MW_per_km2"]
    assert point["average_power_kW"] >= seed["average_power_kW"] * (1 - 1e-3)


def test_powercurve_is_the_cli_powercurve(source_dir, awefarm_exe, tmp_path):
    scenario = source_dir / "scenarios" / "paper_case_E.toml"
    py, cli = tmp_path / "py", tmp_path / "cli"
    doc = awefarm.powercurve(scenario, wind_speeds=[6.0, 7.0, 8.0], intervals=8, jobs=2, out=py)
    assert run_cli(awefarm_exe, "powercurve", str(scenario), "--wind-speeds", "6,7,8",
                   "--intervals", "8", "--jobs", "2", "--out", str(cli)) == 0
    assert_same_folders(py, cli)
    pts = doc["points"]
    assert [p["wind_speed_m_per_s"] for p in pts] == [6.0, 7.0, 8.0]
    assert all(p["converged"] and p["region"] == "operating" for p in pts), pts
    power = [p["average_power_kW"] for p in pts]
    assert power[0] < power[1] < power[2]


def tiny_study(scenario: Path) -> dict:
    """Two runs that stop after 3 IPOPT iterations: the study's plumbing, not its solves."""
    return {"study": {"name": "tiny", "design": "full"},
            "base": {"scenario": str(scenario),
                     "set": {"ocp.n_intervals": 6, "solver.max_iter": 3}},
            "factors": {"bounds.ddl_t_max": [2.4, 8.0]}}


def test_study_is_the_cli_study(source_dir, awefarm_exe, tmp_path):
    study = tiny_study(source_dir / "scenarios" / "paper_case_B.toml")
    file = tmp_path / "tiny.toml"
    file.write_text(awefarm._core.to_toml(study))
    py, cli = tmp_path / "py", tmp_path / "cli"
    doc = awefarm.study(file, out=py, jobs=2)
    assert doc.exit_code == 3 and not doc["all_converged"]  # max_iter 3: every run fails
    assert run_cli(awefarm_exe, "study", str(file), "--jobs", "2", "--out", str(cli)) == 3
    assert_same_folders(py, cli)
    assert [r["outcome"] for r in doc["runs"]] == ["failed", "failed"]
    # The same study given as a dict (written as py2/study.toml for the driver): the same runs.
    again = awefarm.study(study, out=tmp_path / "py2", jobs=2)
    assert (tmp_path / "py2" / "study.toml").exists()
    assert not differences(again["points"], doc["points"])
    assert not differences(again["runs"], doc["runs"])
