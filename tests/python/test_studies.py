"""table(), pareto(), farm() and simulate(): the CLI's documents as Python objects."""

import json
import math
import os

import numpy as np
import pytest

import awefarm


def test_table_row_is_the_solution(solution_b, table_b):
    # The same problem as the shared solve, solved by the driver on a thread: the same optimum.
    doc, _ = table_b
    assert isinstance(doc, awefarm.SweepResult) and isinstance(doc, dict)
    assert doc["schema"] == "awefarm.table/1" and doc.exit_code == 0
    assert doc["settings"]["intervals"] == 8
    assert doc["settings"]["u_ref_m_per_s"] == 7.0  # the reading's u_ref (study::PaperSettings)
    assert doc["all_converged"]
    (row,) = doc["rows"]
    assert row["case"] == "B" and row["succeeded"] and row["exit_code"] == 0
    assert row["paper"] == {"a": 0.21, "R_m": 18.4, "PD_MW_per_km2": 7.3, "P_kW": 11.0}
    ours = row["ours"]
    assert ours["P_kW"] == pytest.approx(solution_b.average_power_W / 1e3, rel=1e-9)
    assert ours["R_m"] == pytest.approx(solution_b.radius_m, rel=1e-9)
    assert ours["pd_identity_error"] < 1e-9
    assert row["relative_difference"]["R"] == pytest.approx((ours["R_m"] - 18.4) / 18.4)
    assert row["checks"]["verified"] is True  # the IDAS verification of `awefarm solve`
    json.dumps(doc)  # plain Python objects


def test_table_to_pandas(table_b):
    doc, _ = table_b
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="python3-pandas"):
            doc.to_pandas()
        pytest.skip("pandas is not installed (Debian: python3-pandas)")
    df = doc.to_pandas()
    assert list(df["case"]) == ["B"]
    assert df["ours.P_kW"].iloc[0] == doc["rows"][0]["ours"]["P_kW"]


def test_table_failure_row(tmp_path):
    doc = awefarm.table(["B"], intervals=6, max_iter=3, jobs=1, out=tmp_path)
    assert doc.exit_code == 3 and doc.folder == tmp_path and not doc["all_converged"]
    (row,) = doc["rows"]
    assert not row["succeeded"] and row["outcome"] == "failed" and row["exit_code"] == 3
    assert row["failure"].startswith("Maximum_Iterations_Exceeded")
    assert "ours" not in row
    assert (tmp_path / "case_B" / "solve.log").exists()


@pytest.mark.parametrize("kwargs,field", [
    ({"cases": "BX"}, "cases"),
    ({"cases": ""}, "cases"),
    ({"cases": "B", "jobs": -1}, "jobs"),
    ({"cases": "B", "max_iter": 0}, "max_iter"),
    ({"cases": "B", "intervals": 1}, "intervals"),
    ({"cases": "B", "overrides": {"bounds.bogus": 1}}, "bounds.bogus"),
])
def test_table_bad_input(kwargs, field, tmp_path):
    with pytest.raises(awefarm.InputError) as e:
        awefarm.table(out=tmp_path / "t", **kwargs)
    assert e.value.field == field
    assert not (tmp_path / "t").exists()  # nothing written


@pytest.mark.parametrize("radii", ["0:1", "3:1:1", "x", 0, [], [-1.0], [30.0, 20.0]])
def test_pareto_bad_radii(case_b, radii, tmp_path):
    with pytest.raises(awefarm.InputError) as e:
        awefarm.pareto(case_b, radii=radii, out=tmp_path / "p")
    assert e.value.field == "radii"
    assert not (tmp_path / "p").exists()


def test_pareto_needs_the_pd_problem(case_b, tmp_path):
    with pytest.raises(awefarm.InputError) as e:
        awefarm.pareto(case_b.copy().set("model.flight_cylinder", False), out=tmp_path)
    assert e.value.field == "model.flight_cylinder"
    with pytest.raises(awefarm.InputError) as e:
        awefarm.pareto(case_b.copy().set("ocp.fixed_radius", 30.0), out=tmp_path)
    assert e.value.field == "ocp.fixed_radius"
    assert list(tmp_path.iterdir()) == []  # the scenario.toml it wrote for the driver is gone


def test_farm_default_is_paper_fig1():
    doc = awefarm.farm()
    assert doc["schema"] == "awefarm.farm/1"
    b = doc["bound_theta_45"]
    # Wind power density of the cubic-mean 7 m/s at rho = 1.2: rho v^3 / 2 (hand calculation).
    assert b["wind_power_density_W_per_m2"] == pytest.approx(0.5 * 1.2 * 7.0 ** 3)
    assert b["pd_max_MW_per_km2"] == pytest.approx(b["eta_total"] * b["wind_power_density_W_per_m2"])
    assert doc["layout"]["unit_count"] == 30
    # Power density scales with the cube of the wind speed.
    fast = awefarm.farm(wind_speed=14.0)
    assert fast["bound_theta_45"]["pd_max_MW_per_km2"] == pytest.approx(8 * b["pd_max_MW_per_km2"])


def test_farm_scenario_file_dict_and_files(source_dir, tmp_path):
    from_file = awefarm.farm(source_dir / "scenarios" / "farm_weibull.toml")
    assert from_file["site"]["wind"]["kind"] == "weibull"
    d = awefarm.farm({"farm": {"elevation_deg": 30.0}}, out=tmp_path, figures=False)
    assert d["layout"]["elevation_deg"] == pytest.approx(30.0)
    assert json.loads((tmp_path / "farm.json").read_text()) == d
    with pytest.raises(awefarm.InputError) as e:
        awefarm.farm({"site": {"air_density": -1.0}})
    assert e.value.field == "site.air_density"
    with pytest.raises(awefarm.InputError) as e:
        awefarm.farm(units=-1)
    assert e.value.field == "units"
    with pytest.raises(awefarm.InputError) as e:
        awefarm.farm(wind_speed="7")
    assert e.value.field == "wind_speed"


def test_simulate_conserves_energy_without_aerodynamics(tmp_path):
    # Gravity only, fixed tether length: the kite swings on its tether as a pendulum and the
    # mechanical energy is constant (docs/simulation.md).
    doc = awefarm.simulate({"system": {"aerodynamics": False, "tether_drag": False},
                            "initial": {"ground_speed": 10.0},
                            "simulation": {"t_end": 1.0, "output_step": 0.1}}, out=tmp_path)
    assert doc["schema"] == "awefarm.simulate/1"
    cols = doc["columns"]
    rows = doc["rows"]
    assert isinstance(rows, np.ndarray) and rows.shape == (11, len(cols))
    assert cols[0] == "time [s]" and cols[-1] == "energy [J]"
    np.testing.assert_allclose(rows[:, 0], np.linspace(0, 1, 11), atol=1e-9)
    energy = rows[:, -1]
    assert np.ptp(energy) <= 1e-4 * np.max(np.abs(energy))
    on_disk = json.loads((tmp_path / "trajectory.json").read_text())
    np.testing.assert_allclose(np.array(on_disk["rows"]), rows, rtol=1e-12)
    assert (tmp_path / "trajectory.csv").exists()


def test_simulate_bad_input(source_dir, tmp_path):
    with pytest.raises(awefarm.InputError) as e:
        awefarm.simulate({"simulation": {"t_end": -1.0}})
    assert e.value.field.startswith("simulation.")
    with pytest.raises(awefarm.InputError) as e:
        awefarm.simulate(source_dir / "scenarios" / "nothing.toml")
    assert e.value.field == "scenario"
    short = tmp_path / "short.toml"
    short.write_text((source_dir / "scenarios" / "simulate_single.toml").read_text()
                     .replace("t_end = 8.0", "t_end = 0.2"))
    assert math.isfinite(awefarm.simulate(short)["summary"]["energy_J"]["end"])


def test_report_of_a_table_folder(table_b, tmp_path):
    # awefarm.report is `awefarm report DIR` (io::write_report) on the table's folder.
    import shutil
    _, folder = table_b
    d = tmp_path / "t"
    shutil.copytree(folder, d)
    r = awefarm.report(d)
    assert r["html"] == str(d / "report.html") and (d / "report.html").stat().st_size > 0
    assert r["tables"] == 1 and r["cases"] == 1
    # The counts plot::ReportResult has: the table's case shown on its own, no farm.
    assert r["solutions"] == 1 and r["farms"] == 0 and r["sweeps"] == 0 and r["curves"] == 0
    assert r["figures"] and all(os.path.exists(f) for f in r["figures"])
    with pytest.raises(awefarm.InputError) as e:
        awefarm.report(tmp_path / "empty_or_missing")
    assert e.value.field


def test_an_earlier_runs_input_file_is_kept(case_b, tmp_path):
    # A Scenario object reaches the driver as out/scenario.toml: an earlier run's file of another
    # scenario is not overwritten (its runs' identities name it), the same one is reused.
    (tmp_path / "scenario.toml").write_text("# another scenario\n")
    with pytest.raises(awefarm.InputError) as e:
        awefarm.pareto(case_b, radii="x", out=tmp_path)
    assert e.value.field == "out" and "another scenario.toml" in e.value.rule
    assert (tmp_path / "scenario.toml").read_text() == "# another scenario\n"
    (tmp_path / "scenario.toml").write_text(awefarm._core.to_toml(case_b.to_dict()))
    with pytest.raises(awefarm.InputError) as e:
        awefarm.pareto(case_b, radii="x", out=tmp_path)
    assert e.value.field == "radii"
    assert (tmp_path / "scenario.toml").exists()  # not this call's file: not removed
