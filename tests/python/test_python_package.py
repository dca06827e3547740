"""The package as shipped: the typed stub names every function, class and attribute of the module
(and nothing it lacks), `cmake --install` puts a working package into the prefix's site folder,
and the hexacopter example runs, its margins agreeing with the layout search's own scores."""

import ast
import json
import os
import pathlib
import subprocess
import sys

import mavrisk
from conftest import SOURCE_DIR
from mavrisk import _mavrisk

STUB = pathlib.Path(_mavrisk.__file__).with_name("_mavrisk.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    top, members = set(), {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            top.add(node.name)
            names = set()
            for item in node.body:
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    names.add(item.name)
                elif isinstance(item, ast.AnnAssign):
                    names.add(item.target.id)
            members[node.name] = names
        elif isinstance(node, ast.FunctionDef):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            top.add(node.target.id)
    return top, members


def public(names):
    return {n for n in names if not n.startswith("_")}


def test_the_stub_is_complete():
    top, members = stub_names()
    module_names = public(dir(_mavrisk)) | {"__version__"}
    assert module_names <= top | {"__version__"}, module_names - top
    assert public(top) - {"PathLike", "ArrayLike", "FloatArray", "Progress", "Wrench", "FaultList"} <= module_names
    for name in ("Rotor", "Airframe", "Project"):
        cls = getattr(_mavrisk, name)
        assert public(dir(cls)) == public(members[name]), name
    # Every function and method has a docstring.
    for name in public(dir(_mavrisk)):
        item = getattr(_mavrisk, name)
        assert item.__doc__, name
        if isinstance(item, type) and not issubclass(item, BaseException):
            for member in public(dir(item)):
                assert getattr(item, member).__doc__ or isinstance(getattr(item, member), property), (name, member)
    assert set(mavrisk.__all__) == public(dir(_mavrisk)) | {"__version__"}


def signatures(doc, name):
    """The parameter names of each signature pybind11 writes at the top of a docstring."""
    out = []
    for line in doc.splitlines():
        line = line.strip()
        if line[:1].isdigit() and ". " in line:
            line = line.split(". ", 1)[1]
        if not line.startswith(name + "("):
            continue
        depth, part, parts = 0, "", []
        for ch in line[len(name) + 1:]:
            if ch in "([{":
                depth += 1
            elif ch in ")]}":
                if depth == 0:
                    break
                depth -= 1
            if ch == "," and depth == 0:
                parts.append(part)
                part = ""
            else:
                part += ch
        parts.append(part)
        names = [p.split(":")[0].split("=")[0].strip() for p in parts]
        out.append([n for n in names if n not in ("", "*", "self")])
    return out


def test_the_stub_has_the_modules_signatures():
    tree = ast.parse(STUB.read_text())
    checked = 0
    for node in tree.body:
        functions = []
        if isinstance(node, ast.FunctionDef):
            functions = [(node, getattr(_mavrisk, node.name))]
        elif isinstance(node, ast.ClassDef) and node.name in ("Rotor", "Airframe", "Project"):
            cls = getattr(_mavrisk, node.name)
            functions = [(item, getattr(cls, item.name)) for item in node.body
                         if isinstance(item, ast.FunctionDef) and (item.name == "__init__" or not (
                             item.name.startswith("__") or isinstance(getattr(cls, item.name), property)))]
        for stub, item in functions:
            names = [a.arg for a in stub.args.args + stub.args.kwonlyargs if a.arg != "self"]
            documented = signatures(item.__doc__ or "", stub.name)
            assert documented, (stub.name, item.__doc__)
            assert names in documented, (stub.name, names, documented)
            checked += 1
    assert checked > 20


def test_install_puts_the_package_into_the_prefix(tmp_path):
    binary = os.environ["MAVRISK_BINARY_DIR"]
    subprocess.run(["cmake", "--install", binary, "--prefix", tmp_path, "--component", "python"], check=True,
                   capture_output=True)
    site = tmp_path / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "dist-packages"
    package = site / "mavrisk"
    assert sorted(p.name for p in package.iterdir()) == sorted(
        ["__init__.py", "_mavrisk.pyi", "py.typed", pathlib.Path(_mavrisk.__file__).name])
    code = ("import mavrisk, sys; p = mavrisk.Project.preset('quad-pnpn'); "
            "print(mavrisk.__file__); print(mavrisk.analyze(p)['summary'][0]['cases'])")
    done = subprocess.run([sys.executable, "-c", code], env={**os.environ, "PYTHONPATH": str(site)},
                          capture_output=True, text=True, check=True)
    where, cases = done.stdout.split()
    assert pathlib.Path(where).parent == package
    assert cases == "1"


def test_the_hexacopter_example(tmp_path):
    figure, data = tmp_path / "study.png", tmp_path / "study.json"
    subprocess.run([sys.executable, SOURCE_DIR / "docs" / "examples" / "hexacopter_study.py", "--step", "10",
                    "--output", figure, "--data", data], check=True, capture_output=True)
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and figure.stat().st_size > 20000
    result = json.loads(data.read_text())
    assert len(result["cases"]) == 22
    margins = result["margins"]
    assert sorted(margins["PNPNPN"]) == ["0", "10", "20", "30"]
    # The search scores each layout by the same fault analysis: its worst single-fault margin is the
    # minimum of the example's single-fault margins.
    for candidate in result["search"]:
        m = margins[candidate["spins"]][f"{candidate['cant']:g}"]
        assert min(m[1:7]) == candidate["worst_single_margin"], candidate["spins"]
