"""solve() and Solution on case B, 8 intervals (one shared solve, conftest.solution_b)."""

import json
import math

import numpy as np
import pytest

import awefarm


def test_converged_with_summary_attributes(solution_b):
    sol = solution_b
    assert sol.succeeded and sol.status == "Solve_Succeeded"
    assert sol.failure is None
    sol.raise_for_status()
    for key in ("average_power_W", "radius_m", "elevation_deg", "induction_factor", "period_s",
                "power_density_W_per_m2", "power_per_wing_area_W_per_m2", "l_s_m", "diam_t_m"):
        assert getattr(sol, key) == sol.summary[key]
    assert sol.average_power_W > 0 and sol.radius_m > 0
    assert 0 < sol.elevation_deg < 90
    # The paper's OCP objective (Sec. IV-C): PD = rho_circle P / (pi R^2), from the reported numbers.
    rho = sol.problem["ocp"]["packing_density"]
    assert sol.power_density_W_per_m2 == pytest.approx(
        rho * sol.average_power_W / (math.pi * sol.radius_m ** 2), rel=1e-9)
    # P / (|K| S) with the two aircraft of the M-AWES.
    assert sol.power_per_wing_area_W_per_m2 == pytest.approx(
        sol.average_power_W / (2 * sol.wing_area_m2), rel=1e-9)
    # [N] and [m²/s²] rows; measured 4.9e-3 for case B's reading on 8 intervals.
    assert sol.checks["max_dae_residual"] < 1e-2
    assert sol.iterations == sum(s["iterations"] for s in sol.stages)
    assert sol.problem["ocp"]["n_intervals"] == 8
    assert "Solve_Succeeded" in repr(sol) and "case_B" in repr(sol)


def test_arrays_have_awebox_names_and_shapes(solution_b):
    sol = solution_b
    n = len(sol.time)
    assert n == 8 * 4  # the degree-4 Radau points of 8 intervals, the last one at t = T
    assert sol.phase.shape == (n,)
    assert np.all(np.diff(sol.time) > 0)
    assert 0 < sol.time[0] and sol.time[-1] == pytest.approx(sol.period_s)
    # Reel-out (0) then reel-in (1), split by ocp.reel_out_fraction of the intervals.
    n_ro = round(8 * sol.problem["ocp"]["reel_out_fraction"]) * 4
    assert list(sol.phase) == [0] * n_ro + [1] * (n - n_ro)
    for node in ("q10", "q21", "q31", "dq10", "dq21", "dq31"):
        assert sol.x[node].shape == (n, 3), node
        assert sol.x.units[node] in ("m", "m/s")
    assert sol.x["q21"].base is not None  # a view of the block matrix, no copy
    assert np.shares_memory(sol.x["q21"], sol.x.values)
    assert sol.x["l_t"].shape == (n,)
    assert sol.x.values.shape == (n, len(sol.x.component_names))
    assert "tension10" in sol.outputs and sol.outputs["tension10"].shape == (n,)
    assert set(sol.theta) >= {"ell_radius", "l_s", "a", "diam_t"}
    # Independent of the solver: the main tether runs from the ground station to node 10, so
    # |q10| = l_t, and the secondary tethers 10-21, 10-31 have length l_s, at every grid point
    # (to the drift of the index-reduced constraint on 8 intervals, ~1e-4).
    assert np.allclose(np.linalg.norm(sol.x["q10"], axis=1), sol.x["l_t"], rtol=1e-3)
    for k in ("q21", "q31"):
        assert np.allclose(np.linalg.norm(sol.x[k] - sol.x["q10"], axis=1), sol.theta["l_s"],
                           rtol=1e-3)
    assert sol.theta["ell_radius"] == pytest.approx(sol.radius_m)


def test_to_json_is_solution_json(solution_b, tmp_path):
    solution_b.to_json(tmp_path / "s.json")
    doc = json.loads((tmp_path / "s.json").read_text())
    assert doc["schema"] == "awefarm.solution/1"
    assert doc == solution_b.to_dict()
    assert doc["grid"]["x"]["q21[1]"]["values"] == pytest.approx(list(solution_b.x["q21"][:, 1]))


def test_save_load_round_trip(solution_b, tmp_path):
    files = solution_b.save(tmp_path / "out", figures=False)
    names = sorted(p.split("/")[-1] for p in files)
    assert names == ["nlp_point.json", "solution.json", "trajectory.csv"]
    assert not [p for p in (tmp_path / "out").iterdir() if p.name.startswith(".")]
    loaded = awefarm.Solution.load(tmp_path / "out")
    assert loaded.status == solution_b.status and loaded.succeeded
    assert loaded.summary == solution_b.summary
    assert loaded.checks == solution_b.checks
    assert loaded.theta == solution_b.theta
    np.testing.assert_array_equal(loaded.time, solution_b.time)
    np.testing.assert_array_equal(loaded.phase, solution_b.phase)
    for block in ("x", "z", "u", "outputs"):
        a, b = getattr(loaded, block), getattr(solution_b, block)
        assert list(a) == list(b) and a.units == b.units  # in trajectory.csv's order
        assert a.component_names == b.component_names
        np.testing.assert_array_equal(a.values, b.values)
    assert loaded.to_dict() == solution_b.to_dict()
    # Its solution.json alone, and a copy of the folder.
    assert awefarm.Solution.load(tmp_path / "out" / "solution.json").summary == loaded.summary
    copied = loaded.save(tmp_path / "copy")
    assert sorted(p.split("/")[-1] for p in copied) == names
    assert (tmp_path / "copy" / "trajectory.csv").read_text() == \
        (tmp_path / "out" / "trajectory.csv").read_text()


def test_save_writes_the_figures(solution_b, tmp_path):
    files = solution_b.save(tmp_path, figures=True)
    for f in ("orbit.svg", "orbit.png", "orbit.pdf", "timeseries.svg"):
        assert (tmp_path / f).stat().st_size > 0
        assert str(tmp_path / f) in files


def test_load_rejects_other_files(tmp_path):
    (tmp_path / "solution.json").write_text('{"schema": "other"}')
    with pytest.raises(awefarm.InputError) as e:
        awefarm.Solution.load(tmp_path)
    assert e.value.field == "solution"
    with pytest.raises(awefarm.InputError):
        awefarm.Solution.load(tmp_path / "nothing")


def test_to_pandas(solution_b):
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="python3-pandas"):
            solution_b.to_pandas()
        return
    df = solution_b.to_pandas()
    assert len(df) == len(solution_b.time)
    np.testing.assert_array_equal(df["q21[2]"].to_numpy(), solution_b.x["q21"][:, 2])


def test_start_from_a_solution_and_a_folder(case_b, solution_b, tmp_path):
    # Warm start from the optimum: only the objective and final stages run and land on it.
    again = awefarm.solve(case_b, start=solution_b)
    assert again.succeeded
    assert [s["name"] for s in again.stages] == ["objective", "final"]
    assert again.iterations < solution_b.iterations
    assert again.average_power_W == pytest.approx(solution_b.average_power_W, rel=1e-6)
    solution_b.save(tmp_path, figures=False)
    from_folder = awefarm.solve(case_b, start=tmp_path)
    assert from_folder.average_power_W == pytest.approx(solution_b.average_power_W, rel=1e-6)


def test_start_of_another_structure_is_an_input_error(solution_b):
    with pytest.raises(awefarm.InputError) as e:
        awefarm.solve(awefarm.paper_case("B", intervals=6), start=solution_b)
    assert e.value.field == "start"


@pytest.mark.parametrize("intervals", [3, 2001, 8.0, "8"])
def test_bad_intervals(case_b, intervals):
    with pytest.raises(awefarm.InputError) as e:
        awefarm.solve(case_b, intervals=intervals)
    assert e.value.field == "intervals"


def test_solve_takes_paths_and_dicts(source_dir):
    with pytest.raises(TypeError):
        awefarm.solve(42)
    with pytest.raises(awefarm.InputError) as e:
        awefarm.solve({"wind": {"u_ref": -1}})
    assert e.value.field == "wind.u_ref"
    with pytest.raises(awefarm.InputError) as e:
        awefarm.solve(source_dir / "scenarios" / "no_such.toml")
    assert e.value.field == "scenario"
