"""powercurve(): the power curve of ``awefarm powercurve`` from Python (docs/powercurve.md);
the fixed-cylinder curve of case E is compared with the CLI's in test_cli_identity.py."""

import numpy as np
import pytest

import awefarm


@pytest.fixture(scope="module")
def case_e(source_dir):
    """Paper case E (the cylinder fixed at the scenario's R) on 8 intervals."""
    return awefarm.Scenario.load(source_dir / "scenarios" / "paper_case_E.toml").set(
        "ocp.n_intervals", 8)


@pytest.mark.parametrize("kwargs,field", [
    ({"wind_speeds": "8:4:1"}, "wind_speeds"),
    ({"wind_speeds": "-2:4:1"}, "wind_speeds"),
    ({"wind_speeds": "4:8:1", "radius": "fixed"}, "radius"),
    ({"wind_speeds": "4:8:1", "radius": "free"}, "ocp.fixed_radius"),
    ({"wind_speeds": "4:8:1", "fixed_radius": 2.0}, "ocp.fixed_radius"),  # below radius_min
    ({"wind_speeds": "4:8:1", "elevation_deg": 95.0}, "elevation"),
    ({"wind_speeds": "4:8:1", "jobs": -1}, "jobs"),
    ({"wind_speeds": np.array([4.0, 4.0])}, "wind_speeds"),
    ({"wind_speeds": "4:8:1", "overrides": {"wind.u_ref": 9}}, "set"),
])
def test_bad_input_is_refused_before_solving(case_e, kwargs, field, tmp_path):
    with pytest.raises(awefarm.InputError) as e:
        awefarm.powercurve(case_e, out=tmp_path / "pc", **kwargs)
    assert e.value.field == field
    assert not (tmp_path / "pc").exists()  # nothing written, not even the scenario file


def test_free_cylinder_steps_through_the_neighbours_cylinder(case_b, solution_b):
    # R free: the next speed is solved first on the design point's cylinder, then with the
    # cylinder freed; the optimum stays a PD optimum near the design R (no runaway to R → ∞).
    doc = awefarm.powercurve(case_b, wind_speeds=[7, 8], radius="free", jobs=1)
    assert doc["mode"] == "free" and doc["fixed_radius_m"] is None and doc.folder is None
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
