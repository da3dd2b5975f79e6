"""powercurve(): the power curve of ``awefarm powercurve`` from Python (docs/powercurve.md)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

import awefarm


@pytest.fixture(scope="module")
def case_e(source_dir):
    """Paper case E (the cylinder fixed at the scenario's R) on 8 intervals."""
    return awefarm.Scenario.load(source_dir / "scenarios" / "paper_case_E.toml").set(
        "ocp.n_intervals", 8)


@pytest.fixture(scope="module")
def curve_e(case_e, tmp_path_factory):
    out = tmp_path_factory.mktemp("pc") / "e"
    return awefarm.powercurve(case_e, wind_speeds="6:8:1", jobs=2, out=out), out


def test_case_e_curve_rises_on_the_design_cylinder(case_e, curve_e):
    doc, out = curve_e
    assert doc["schema"] == "awefarm.powercurve/1" and doc["mode"] == "fixed"
    assert doc["design_speed_m_per_s"] == 7.0  # the scenario's u_ref
    pts = doc["points"]
    assert [p["wind_speed_m_per_s"] for p in pts] == [6.0, 7.0, 8.0]
    assert all(p["converged"] and p["region"] == "operating" for p in pts), pts
    power = [p["average_power_kW"] for p in pts]
    assert power[0] < power[1] < power[2]
    # The design point is the problem of the scenario itself: a direct solve gives it.
    direct = awefarm.solve(case_e)
    assert pts[1]["average_power_kW"] == pytest.approx(direct.average_power_W / 1e3, rel=1e-9)
    # The other speeds fly the design point's cylinder (R of the scenario, θe of the design).
    for p in pts:
        assert p["radius_m"] == pytest.approx(case_e["ocp.fixed_radius"], rel=1e-9)
        assert p["elevation_deg"] == pytest.approx(pts[1]["elevation_deg"], rel=1e-9)
    assert doc["fixed_elevation_deg"] == pytest.approx(pts[1]["elevation_deg"], rel=1e-12)
    an = doc["annual"]
    assert an["energy_per_km2_MWh"] == pytest.approx(
        an["units_per_km2"] * an["energy_per_unit_MWh"], rel=1e-12)
    assert 0 < an["capacity_factor"] < 1
    on_disk = json.loads((out / "powercurve.json").read_text())
    assert on_disk["points"] == pts
    assert {"powercurve.csv", "powercurve.png", "resource.png"} <= {f.name for f in out.iterdir()}


def test_the_cli_gives_the_same_curve(curve_e, source_dir, tmp_path):
    # The CLI solves each point in a child process, warm-started from the nlp_point.json of its
    # neighbour; the Python package in threads from the neighbour in memory: the same points.
    exe = Path(os.environ.get("AWEFARM_BUILD_DIR", source_dir / "build")) / "bin" / "awefarm"
    if not exe.exists():
        pytest.skip(f"no {exe}")
    doc, _ = curve_e
    out = tmp_path / "cli"
    subprocess.run([str(exe), "powercurve", str(source_dir / "scenarios" / "paper_case_E.toml"),
                    "--wind-speeds", "6:8:1", "--intervals", "8", "--jobs", "2", "--quiet",
                    "--out", str(out)], check=True, capture_output=True)
    cli = json.loads((out / "powercurve.json").read_text())
    for ours, theirs in zip(doc["points"], cli["points"], strict=True):
        for key in ("average_power_kW", "power_density_MW_per_km2", "induction_factor",
                    "elevation_deg", "radius_m", "period_s"):
            assert ours[key] == pytest.approx(theirs[key], rel=1e-6), key
    assert doc["annual"]["energy_per_km2_MWh"] == pytest.approx(
        cli["annual"]["energy_per_km2_MWh"], rel=1e-6)


@pytest.mark.parametrize("kwargs,field", [
    ({"wind_speeds": "8:4:1"}, "wind_speeds"),
    ({"wind_speeds": "-2:4:1"}, "wind_speeds"),
    ({"wind_speeds": "4:8:1", "radius": "fixed"}, "radius"),
    ({"wind_speeds": "4:8:1", "radius": "free"}, "ocp.fixed_radius"),
    ({"wind_speeds": "4:8:1", "fixed_radius": 2.0}, "ocp.fixed_radius"),  # below radius_min
    ({"wind_speeds": "4:8:1", "elevation_deg": 95.0}, "elevation"),
    ({"wind_speeds": "4:8:1", "jobs": -1}, "jobs"),
])
def test_bad_input_is_refused_before_solving(case_e, kwargs, field):
    with pytest.raises(awefarm.InputError) as e:
        awefarm.powercurve(case_e, **kwargs)
    assert e.value.field == field


def test_free_cylinder_steps_through_the_neighbours_cylinder(case_b, solution_b):
    # R free: the next speed is solved first on the design point's cylinder, then with the
    # cylinder freed; the optimum stays a PD optimum near the design R (no runaway to R → ∞).
    doc = awefarm.powercurve(case_b, wind_speeds="7:8:1", radius="free", jobs=1)
    assert doc["mode"] == "free" and doc["fixed_radius_m"] is None
    design, faster = doc["points"]
    assert design["converged"] and faster["converged"], doc["points"]
    assert design["power_density_MW_per_km2"] == pytest.approx(
        solution_b.power_density_W_per_m2, rel=1e-9)
    assert faster["average_power_kW"] > design["average_power_kW"]
    assert faster["power_density_MW_per_km2"] > design["power_density_MW_per_km2"]
    assert abs(faster["radius_m"] / design["radius_m"] - 1) < 0.3
    # A PD optimum at 8 m/s: fixing R at the design point's radius does no better (to the
    # share of the objective's regularisation terms, ~1e-4 here).
    at_design_r = awefarm.solve(case_b.copy().set("wind.u_ref", 8.0).set(
        "ocp.fixed_radius", design["radius_m"]), start=solution_b)
    assert at_design_r.succeeded
    assert at_design_r.power_density_W_per_m2 <= faster["power_density_MW_per_km2"] * (1 + 1e-3)
