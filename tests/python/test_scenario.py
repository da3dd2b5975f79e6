"""Scenarios: the same keys and validation as the TOML files (no solves here)."""

import pytest

import awefarm


def test_defaults_are_the_empty_scenario():
    sc = awefarm.Scenario()
    assert sc.to_dict() == {}
    full = sc.to_dict(full=True)
    assert set(full) == {"system", "aircraft", "wind", "tether", "model", "bounds", "ocp",
                         "guess", "solver"}
    # Every resolved key is accepted back and gives the same problem.
    assert awefarm.Scenario.from_dict(full) == sc


def test_dotted_and_nested_keys_are_the_same_scenario():
    a = awefarm.Scenario.from_dict({"wind": {"u_ref": 12.5}, "bounds": {"omega_max_deg": 50}})
    b = awefarm.Scenario.from_dict({"wind.u_ref": 12.5, "bounds.omega_max_deg": 50})
    assert a == b
    assert a["wind.u_ref"] == 12.5
    assert a.get("bounds.omega_max_deg") == pytest.approx(50)
    assert a.get("bounds.no_such_key") is None


def test_set_is_validated_and_keeps_the_scenario_on_error():
    sc = awefarm.paper_case("B", intervals=8)
    sc.set("bounds.omega_max_deg", 50)
    assert sc["bounds.omega_max_deg"] == pytest.approx(50)
    before = sc.to_dict()
    with pytest.raises(awefarm.InputError) as e:
        sc.set("bounds.omega_max_deg", -5)
    assert e.value.field == "bounds.omega_max_deg"
    assert e.value.value == "-5"
    assert "must be in (0, 36000" in e.value.rule
    assert str(e.value) == f"{e.value.field} = {e.value.value}: {e.value.rule}"
    assert isinstance(e.value, ValueError)
    assert sc.to_dict() == before


@pytest.mark.parametrize("key,value,field,rule", [
    ("bounds.omega_maxdeg", 1.0, "bounds.omega_maxdeg", "unknown key"),
    ("ocp.n_intervals", 8.5, "ocp.n_intervals", "must be an integer"),
    ("system.architecture", "triple", "system.architecture", "must be one of"),
    ("guess.l_t", 5000.0, "guess.l_t", "must be in [bounds.l_t_min, bounds.l_t_max]"),
    ("wind.u_ref", "fast", "wind.u_ref", "must be a number"),
    ("wind.u_ref", float("nan"), "wind.u_ref", "must be a finite number"),
    ("wind.u_ref", object(), "wind.u_ref", "must be a number, true/false"),
])
def test_bad_values_name_the_field(key, value, field, rule):
    with pytest.raises(awefarm.InputError) as e:
        awefarm.Scenario().set(key, value)
    assert e.value.field == field
    assert rule in e.value.rule


def test_none_in_a_dict_is_an_input_error():
    with pytest.raises(awefarm.InputError) as e:
        awefarm.Scenario.from_dict({"ocp": {"fixed_radius": None}})
    assert e.value.field == "ocp.fixed_radius"


def test_set_none_restores_the_default():
    sc = awefarm.Scenario().set("wind.u_ref", 12.0)
    assert sc.set("wind.u_ref", None).to_dict() == {}
    assert sc == awefarm.Scenario()


def test_defaults_that_follow_other_keys_follow_them():
    # As in a file: tether.diameter is also the guess of diam_t unless guess.diam_t is given.
    sc = awefarm.Scenario().set("tether.diameter", 0.005)
    assert sc["guess.diam_t"] == pytest.approx(0.005)


def test_paper_case_equals_its_scenario_file(source_dir):
    from_file = awefarm.Scenario.load(source_dir / "scenarios" / "paper_case_B.toml")
    assert from_file.source.endswith("paper_case_B.toml")
    assert from_file == awefarm.paper_case("B")
    assert from_file.name == "case_B"


def test_paper_case_dict_is_compact_and_complete():
    sc = awefarm.paper_case("C", intervals=12, u_ref=8.0)
    d = sc.to_dict()
    assert d["aircraft"]["span"] == 26.0
    assert d["ocp"]["n_intervals"] == 12
    assert d["wind"]["u_ref"] == 8.0
    assert "bounds" not in d or "l_t_max" not in d["bounds"]  # defaults are left out
    assert awefarm.Scenario.from_dict(d) == sc


@pytest.mark.parametrize("kwargs,field", [
    ({"label": "F"}, "case"),
    ({"label": "B", "intervals": 2}, "intervals"),
    ({"label": "B", "intervals": True}, "intervals"),
    ({"label": "B", "u_ref": -1.0}, "u_ref"),
    ({"label": "B", "omega_max_deg": 0.0}, "omega_max_deg"),
])
def test_paper_case_bad_arguments(kwargs, field):
    label = kwargs.pop("label")
    with pytest.raises(awefarm.InputError) as e:
        awefarm.paper_case(label, **kwargs)
    assert e.value.field == field


def test_paper_table_is_the_published_table():
    rows = {r["case"]: r for r in awefarm.paper_table()}
    assert sorted(rows) == list("ABCDE")
    assert rows["B"]["system"] == "M-AWES"
    assert rows["B"]["R_m"] == 18.4 and rows["B"]["P_kW"] == 11.0


def test_toml_round_trip(tmp_path):
    sc = awefarm.paper_case("B", intervals=8).set("bounds.omega_max_deg", 200)
    sc.save(tmp_path / "b.toml")
    again = awefarm.Scenario.load(tmp_path / "b.toml")
    assert again == sc
    assert again.to_dict() == sc.to_dict()


def test_syntax_error_names_file_and_line(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text("[wind]\nu_ref = = 3\n")
    with pytest.raises(awefarm.InputError) as e:
        awefarm.Scenario.load(f)
    assert "bad.toml:2:" in str(e.value)
    with pytest.raises(awefarm.InputError) as e:
        awefarm.Scenario.load(tmp_path / "missing.toml")
    assert e.value.field == "scenario"


def test_aircraft_data_paths_resolve_against_the_file(tmp_path, source_dir):
    ap2 = source_dir / "data" / "aircraft" / "ap2.toml"
    (tmp_path / "ap2.toml").write_text(ap2.read_text())
    (tmp_path / "s.toml").write_text('[system]\nname = "s"\n[aircraft]\ndata = "ap2.toml"\n')
    sc = awefarm.Scenario.load(tmp_path / "s.toml")
    assert sc.to_dict()["aircraft"]["data"] == str(tmp_path / "ap2.toml")
    sc.set("wind.u_ref", 9.0)  # re-read from the absolute path
    assert sc["aircraft.span"] == pytest.approx(awefarm.Scenario()["aircraft.span"])


def test_repr_names_the_problem():
    r = repr(awefarm.paper_case("B", intervals=8))
    assert "case_B" in r and "M-AWES" in r and "8 intervals" in r
