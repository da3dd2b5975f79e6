"""Hostile Python input (issue 27's probe): every one an awefarm.InputError with field, value and
rule, or a TypeError for an argument of the wrong type; never a RuntimeError from a cast, an
AttributeError or a RecursionError. No solves here."""

import numpy as np
import pytest

import awefarm


def input_error(call, *args, **kwargs) -> awefarm.InputError:
    with pytest.raises(awefarm.InputError) as e:
        call(*args, **kwargs)
    err = e.value
    assert err.field and err.rule, str(err)
    assert str(err) == f"{err.field} = {err.value}: {err.rule}"
    return err


@pytest.mark.parametrize("data", [None, [], "wind.u_ref = 8", 3, [("wind", {})]])
def test_from_dict_needs_a_dict(data):
    with pytest.raises(TypeError, match="dict"):
        awefarm.Scenario.from_dict(data)


def test_a_key_given_dotted_and_nested_is_refused():
    e = input_error(awefarm.Scenario.from_dict, {"wind.u_ref": 8.0, "wind": {"u_ref": 9.0}})
    assert e.field == "wind.u_ref" and "twice" in e.rule
    # The same through update() and in a farm scenario dict.
    sc = awefarm.Scenario()
    e = input_error(sc.update, {"wind.u_ref": 8.0, "wind": {"u_ref": 9.0}})
    assert e.field == "wind.u_ref"
    assert sc.to_dict() == {}  # unchanged
    e = input_error(awefarm.farm, {"farm.elevation_deg": 30.0, "farm": {"elevation_deg": 40.0}})
    assert e.field == "farm.elevation_deg"


@pytest.mark.parametrize("where", ["value", "key", "nested value", "list element"])
def test_a_lone_surrogate_is_an_input_error(where):
    bad = "case\ud800"
    data = {
        "value": {"system": {"name": bad}},
        "key": {"system": {bad: 1}},
        "nested value": {"system.name": bad},
        "list element": {"system": {"name": ["x", bad]}},
    }[where]
    e = input_error(awefarm.Scenario.from_dict, data)
    assert e.field.startswith("system.")
    assert "Unicode" in e.rule
    with pytest.raises(awefarm.InputError):
        awefarm.Scenario().set("system.name", bad)


def test_a_lone_surrogate_in_a_path_or_label_is_an_input_error(tmp_path):
    e = input_error(awefarm.Scenario.load, str(tmp_path / "x\udc80.toml"))
    assert e.field == "scenario"
    e = input_error(awefarm.paper_case, "B\ud800")
    assert e.field == "case"


def test_farm_units_out_of_range_is_an_input_error():
    for units in (10**12, -1, 2**63, awefarm._core.MAX_UNITS + 1):
        e = input_error(awefarm.farm, units=units)
        assert e.field == "units"
    with pytest.raises(awefarm.InputError) as e:
        awefarm.farm(units=2.5)
    assert e.value.field == "units"


@pytest.mark.parametrize("values", [None, [], "wind.u_ref", 5])
def test_update_needs_a_dict(values):
    with pytest.raises(TypeError, match="dict"):
        awefarm.Scenario().update(values)


def test_set_needs_a_string_key():
    with pytest.raises(TypeError):
        awefarm.Scenario().set(None, 1)
    e = input_error(awefarm.Scenario().set, "wind..u_ref", 1)
    assert e.field == "wind..u_ref"


def test_a_cyclic_dict_is_an_input_error():
    d: dict = {"system": {}}
    d["system"]["self"] = d
    e = input_error(awefarm.Scenario.from_dict, d)
    assert "cyclic" in e.rule and e.field.startswith("system.self")
    lst: list = []
    lst.append(lst)
    e = input_error(awefarm.Scenario.from_dict, {"guess": {"x": lst}})
    assert "cyclic" in e.rule
    e = input_error(awefarm.Scenario().update, {"wind": d})
    assert "cyclic" in e.rule


def test_a_very_deep_dict_is_an_input_error():
    deep: dict = {}
    node = deep
    for _ in range(100_000):
        node["t"] = {}
        node = node["t"]
    e = input_error(awefarm.Scenario.from_dict, deep)
    assert "deeper" in e.rule
    e = input_error(awefarm.Scenario().update, deep)
    assert "deeper" in e.rule
    e = input_error(awefarm.simulate, deep)
    assert "deeper" in e.rule
    deep_list: list = []
    node_l = deep_list
    for _ in range(100_000):
        node_l.append([])
        node_l = node_l[0]
    e = input_error(awefarm.Scenario.from_dict, {"guess": {"x": deep_list}})
    assert "deeper" in e.rule


def test_keyword_arguments_of_the_wrong_type():
    with pytest.raises(TypeError):
        awefarm.paper_case(3)
    e = input_error(awefarm.paper_case, "B", intervals=8.0)
    assert e.field == "intervals"
    e = input_error(awefarm.paper_case, "B", u_ref="7")
    assert e.field == "u_ref"
    with pytest.raises(TypeError):
        awefarm.solve(42)
    with pytest.raises(TypeError):
        awefarm.report(3)
    with pytest.raises(TypeError):
        awefarm.table(cases=3)
    e = input_error(awefarm.table, "B", jobs=-1)
    assert e.field == "jobs"


def test_lists_and_arrays_of_wind_speeds_and_radii_are_refused_before_solving(tmp_path):
    # Converted to the CLI's comma lists and checked by the library's parsers (nothing solved,
    # nothing written).
    sc = awefarm.paper_case("E", intervals=6)
    for speeds in ([8.0, 7.0], np.array([7.0, 7.0]), [], np.zeros((2, 2)), [7.0, float("nan")]):
        e = input_error(awefarm.powercurve, sc, wind_speeds=speeds, out=tmp_path / "pc")
        assert e.field == "wind_speeds"
        assert not (tmp_path / "pc").exists()
    b = awefarm.paper_case("B", intervals=6)
    for radii in ([30.0, 20.0], np.array([-1.0, 5.0]), []):
        e = input_error(awefarm.pareto, b, radii=radii, out=tmp_path / "p")
        assert e.field == "radii"
        assert not (tmp_path / "p").exists()
