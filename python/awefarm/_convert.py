"""Argument conversion: Python values checked and turned into what the C++ library takes.

Nothing here computes a result; every rule about a scenario's content is the library's
(the dict becomes TOML and goes through the scenario file reader). What is checked here is
only what the reader cannot see: the shape of the Python objects (a dict, string keys, no
cycle, a bounded depth, text that UTF-8 can encode) and the types of the keyword arguments.
"""

from __future__ import annotations

import copy
import math
import os
from collections.abc import Mapping, Sequence
from typing import Any, Union

import numpy as np

from . import _core
from ._errors import InputError

PathLike = Union[str, "os.PathLike[str]"]

#: Tables nest at most this deep in a scenario, farm or study dict (the files use 3 levels).
MAX_DEPTH = 32


def input_error(field: str, value: Any, rule: str) -> InputError:
    """InputError(field, value, rule) with the message ``field = value: rule``."""
    text = value if isinstance(value, str) else _show(value)
    return InputError(f"{field} = {text}: {rule}", field, text, rule)


def _show(value: Any) -> str:
    try:
        s = repr(value)
    except Exception:  # noqa: BLE001 - a repr that fails must not hide the input error
        s = f"<{type(value).__name__}>"
    return s if len(s) <= 60 else s[:57] + "..."


def _text(field: str, s: str) -> str:
    """``s`` if UTF-8 can encode it (a lone surrogate cannot)."""
    try:
        s.encode("utf-8")
    except UnicodeEncodeError:
        raise input_error(field, s.encode("utf-8", "backslashreplace").decode("ascii"),
                          "must be valid Unicode text (no lone surrogate)") from None
    return s


def check_tree(data: Any, what: str) -> None:
    """Checks a dict of tables before anything reads it: string keys, valid text, no cycle,
    at most MAX_DEPTH levels (iteratively: a 100,000-deep dict is an InputError, not a
    RecursionError)."""
    stack: list[tuple[Any, str, int, frozenset[int]]] = [(data, "", 0, frozenset())]
    while stack:
        node, path, depth, above = stack.pop()
        field = path or what
        if isinstance(node, str):
            _text(field, node)
            continue
        if not isinstance(node, (Mapping, list, tuple)):
            continue
        if id(node) in above:
            raise input_error(field, "...", "contains itself (a cyclic dict or list)")
        if depth >= MAX_DEPTH:
            raise input_error(field, "...", f"nests deeper than {MAX_DEPTH} levels")
        inner = above | {id(node)}
        if isinstance(node, Mapping):
            for key, value in node.items():
                if not isinstance(key, str):
                    raise input_error(f"{path}.{_show(key)}" if path else _show(key),
                                      value, "keys must be strings")
                _text(f"{path}.{key}" if path else key, key)
                stack.append((value, f"{path}.{key}" if path else key, depth + 1, inner))
        else:
            for i, value in enumerate(node):
                stack.append((value, f"{field}[{i}]", depth + 1, inner))


def mapping(data: Any, what: str) -> Mapping[str, Any]:
    """``data`` if it is a dict (TypeError otherwise), checked by check_tree."""
    if not isinstance(data, Mapping):
        raise TypeError(f"{what} must be a dict (the file's layout), not {type(data).__name__}")
    check_tree(data, what)
    return data


def nested(data: Any, what: str = "scenario") -> dict[str, Any]:
    """A copy of the dict ``data`` with dotted keys ("bounds.omega_max_deg") expanded into
    tables. A key given twice (dotted and in its table) is an InputError."""
    out: dict[str, Any] = {}
    for key, value in flatten(mapping(data, what)).items():
        parts = key.split(".")
        if any(not p for p in parts):
            raise input_error(key, value, "is not a dotted key such as 'bounds.omega_max_deg'")
        node = out
        for i, p in enumerate(parts[:-1]):
            nxt = node.setdefault(p, {})
            if not isinstance(nxt, dict):
                raise input_error(key, value, f"{'.'.join(parts[:i + 1])} is not a table")
            node = nxt
        if parts[-1] in node:
            raise input_error(key, value, "is given twice (as a dotted key and in its table)")
        node[parts[-1]] = copy.deepcopy(value)  # safe: check_tree found no cycle
    return out


def flatten(values: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """{"wind": {"u_ref": 7}, "ocp.n_intervals": 8} → {"wind.u_ref": 7, "ocp.n_intervals": 8}
    (lists and non-empty tables inside arrays stay values). A key reached twice is refused."""
    out: dict[str, Any] = {}
    stack: list[tuple[Mapping[str, Any], str]] = [(values, prefix)]
    while stack:
        table, pre = stack.pop()
        for k, v in table.items():
            key = f"{pre}{k}"
            if isinstance(v, Mapping) and v:
                stack.append((v, key + "."))
            elif key in out:
                raise input_error(key, v, "is given twice (as a dotted key and in its table)")
            else:
                out[key] = v
    return out


def integer(field: str, value: Any, lo: int, hi: int | None = None) -> int:
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))
    rule = f"must be an integer in [{lo}, {hi}]" if hi is not None else f"must be an integer >= {lo}"
    if not ok or value < lo or (hi is not None and value > hi):
        raise input_error(field, value, rule)
    return int(value)


def optional_integer(field: str, value: Any, lo: int, hi: int | None = None) -> int | None:
    return None if value is None else integer(field, value, lo, hi)


def intervals(value: Any) -> int | None:
    """The interval count of a transcription by the library's rule (ocp::require_interval_count)."""
    return optional_integer("intervals", value, _core.MIN_INTERVALS, _core.MAX_INTERVALS)


def number(field: str, value: Any) -> float:
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_))
    if not ok or not math.isfinite(float(value)):
        raise input_error(field, value, "must be a finite number")
    return float(value)


def optional_number(field: str, value: Any) -> float | None:
    return None if value is None else number(field, value)


def jobs(value: Any) -> int:
    """--jobs: 0 or None is one per core (the run engine's rule)."""
    return 0 if value is None else integer("jobs", value, 0, 1024)


def path(field: str, value: Any) -> str:
    if not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{field} must be a path (str or os.PathLike), not {type(value).__name__}")
    p = os.fspath(value)
    if not isinstance(p, str):
        raise TypeError(f"{field} must be a text path, not bytes")
    if not p:
        raise input_error(field, '""', "must name a file or folder")
    return _text(field, p)


def _number_text(x: float) -> str:
    """The shortest text that reads back as ``x`` ("6" for 6.0, as a user types it)."""
    s = repr(x)
    return s[:-2] if s.endswith(".0") else s


def values_text(field: str, value: Any, unit: str) -> str:
    """A list or numpy array of numbers as the CLI's comma list ("6,7,8.5"; one value X as the
    range "X:X:1"); a string as is."""
    if isinstance(value, str):
        return _text(field, value)
    if isinstance(value, np.ndarray):
        if value.ndim != 1:
            raise input_error(field, value, "must be a one-dimensional array of numbers")
        value = value.tolist()
    if isinstance(value, Sequence):
        xs = [number(field, v) for v in value]
        if not xs:
            raise input_error(field, "[]", f"must hold at least one value [{unit}]")
        if len(xs) == 1:
            return f"{_number_text(xs[0])}:{_number_text(xs[0])}:1"
        return ",".join(_number_text(x) for x in xs)
    raise TypeError(f"{field} must be a string, a list or a numpy array of numbers, not "
                    f"{type(value).__name__}")


def toml_value(value: Any) -> str:
    """One TOML value for a --set KEY=VALUE override (the library reads it back)."""
    return _core.to_toml({"v": value}).split("=", 1)[1].strip()


def overrides(values: Mapping[str, Any] | None) -> list[str]:
    """{"bounds.ddl_t_max": 8} (dotted or nested) → ["bounds.ddl_t_max=8"] (--set)."""
    if values is None:
        return []
    flat = flatten(mapping(values, "overrides"))
    return [f"{k}={toml_value(v)}" for k, v in flat.items()]
