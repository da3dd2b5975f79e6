"""The package itself: stubs, docstrings, the examples, `cmake --install`."""

import ast
import inspect
import json
import os
import py_compile
import subprocess
import sys
from pathlib import Path

import pytest

import awefarm
from awefarm import _core

PACKAGE = Path(awefarm.__file__).parent


def test_core_stub_lists_exactly_the_module():
    tree = ast.parse((PACKAGE / "_core.pyi").read_text())
    stub = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    stub |= {n.target.id for n in tree.body if isinstance(n, ast.AnnAssign)}
    module = {n for n in dir(_core) if not n.startswith("_")} | {"__version__"}
    assert stub == module
    for cls in (n for n in tree.body if isinstance(n, ast.ClassDef)):
        members = {n.name for n in cls.body
                   if isinstance(n, ast.FunctionDef) and not n.name.startswith("_")}
        actual = {n for n in dir(getattr(_core, cls.name)) if not n.startswith("_")}
        assert members == actual, cls.name


def test_public_api_is_documented_and_typed():
    assert (PACKAGE / "py.typed").exists()
    for name in awefarm.__all__:
        obj = getattr(awefarm, name)
        assert inspect.getdoc(obj), name
        if inspect.isfunction(obj):
            assert "return" in obj.__annotations__, name
    assert awefarm.__version__ == _core.__version__
    assert issubclass(awefarm.InputError, ValueError)


def test_examples_compile(source_dir, tmp_path):
    examples = source_dir / "examples"
    scripts = sorted(examples.glob("*.py"))
    assert scripts
    for s in scripts:
        py_compile.compile(str(s), cfile=str(tmp_path / (s.name + "c")), doraise=True)
    notebooks = sorted(examples.glob("*.ipynb"))
    assert notebooks
    for nb in notebooks:
        doc = json.loads(nb.read_text())
        assert doc["nbformat"] == 4
        code = [c for c in doc["cells"] if c["cell_type"] == "code"]
        assert code
        for i, cell in enumerate(code):
            compile("".join(cell["source"]), f"{nb.name}[{i}]", "exec")
    assert not (examples / "CMakeLists.txt").exists()  # no C++ examples


def test_cmake_install(tmp_path):
    build = os.environ.get("AWEFARM_BUILD_DIR")
    if not build:
        pytest.skip("AWEFARM_BUILD_DIR not set (ctest sets it)")
    subprocess.run(["cmake", "--install", build, "--prefix", str(tmp_path)], check=True,
                   capture_output=True)
    found = list(tmp_path.rglob("awefarm/__init__.py"))
    assert len(found) == 1
    site = found[0].parent.parent
    assert list((site / "awefarm").glob("_core*.so"))
    assert (site / "awefarm" / "py.typed").exists() and (site / "awefarm" / "_core.pyi").exists()
    env = dict(os.environ, PYTHONPATH=str(site))
    out = subprocess.run([sys.executable, "-c", "import awefarm; print(awefarm.__file__); "
                          "print(awefarm.paper_case('B').name)"], env=env, check=True,
                         capture_output=True, text=True, cwd=tmp_path).stdout.split()
    assert out[0].startswith(str(site)) and out[1] == "case_B"
