"""Shared helpers of the mavrisk module's tests: the checkout, the CLI and its JSON."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import mavrisk

SOURCE_DIR = pathlib.Path(os.environ.get("MAVRISK_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
PROJECTS_DIR = SOURCE_DIR / "projects"
PROJECTS = sorted(PROJECTS_DIR.glob("*.json"))


def cli_json(*args):
    """The JSON `mavrisk ARGS --json -` prints (the CLI the tests compare the module with)."""
    cli = os.environ.get("MAVRISK_CLI")
    if not cli:
        pytest.fail("MAVRISK_CLI is not set (ctest sets it to the build tree's mavrisk)")
    done = subprocess.run([cli, *map(str, args), "--json", "-"], capture_output=True, text=True, check=False)
    assert done.returncode == 0, f"mavrisk {' '.join(map(str, args))}: {done.stderr}"
    return json.loads(done.stdout)


def rows(values):
    """A list of JSON rows as a float array (None, JSON's NaN, as NaN)."""
    return np.array([[np.nan if x is None else x for x in r] for r in values], dtype=float)


def same(actual, expected):
    """Identical numbers (the CLI prints doubles to 17 digits, so they read back bit for bit)."""
    np.testing.assert_array_equal(np.asarray(actual, dtype=float), np.asarray(expected, dtype=float))


@pytest.fixture(params=PROJECTS, ids=[p.stem for p in PROJECTS])
def project_path(request):
    return request.param


assert mavrisk.__file__  # the module under test is importable


def load(name):
    """A sample project by its file name's stem ('hexa-pnpnpn')."""
    return mavrisk.Project.load(PROJECTS_DIR / f"{name}.json")
