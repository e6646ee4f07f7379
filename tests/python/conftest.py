"""Fixtures of the fdaqc Python tests: the repository, the CLI binary, a pair of Kew leaves.

Run by ctest (python_module) with PYTHONPATH=build/release/python and FDAQC_CLI set; by hand:
    PYTHONPATH=build/release/python FDAQC_CLI=build/release/experiments/fdaqc \\
        /usr/bin/python3 -m pytest -q tests/python
"""
import json
import os
import subprocess

import pytest

try:
    import fdaqc  # noqa: F401
except ImportError as e:
    raise ImportError("the Python module fdaqc is not built or not on PYTHONPATH (build the "
                      "target fdaqc_python; ctest sets PYTHONPATH=build/<kind>/python): %s" % e)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
KEW = os.path.join(ROOT, "data", "kew_leaves", "manifest.csv")
SOURCE = KEW + "#Acer_Palmatum_27"
TARGET = KEW + "#Acer_Palmatum_118"


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("FDAQC_CLI", os.path.join(ROOT, "build", "release", "experiments",
                                                    "fdaqc"))
    if not os.path.exists(path):
        pytest.fail("the fdaqc CLI is not built: " + path)
    return path


def run_cli(cli, *args, check=True):
    """Runs the CLI; returns (exit code, stdout, stderr)."""
    p = subprocess.run([cli, *args], capture_output=True, text=True, cwd=ROOT)
    if check and p.returncode != 0:
        raise AssertionError("fdaqc %s failed: %s" % (" ".join(args), p.stderr))
    return p.returncode, p.stdout, p.stderr


def cli_json(cli, *args):
    return json.loads(run_cli(cli, *args)[1])


def cli_error(cli, *args):
    """The one-line error message of a failing CLI call, without the 'fdaqc: error: ' prefix."""
    code, _, err = run_cli(cli, *args, check=False)
    assert code == 1, err
    line = err.strip().splitlines()[-1]
    prefix = "fdaqc: error: "
    assert line.startswith(prefix), line
    return line[len(prefix):]


@pytest.fixture(scope="session")
def pair():
    import fdaqc
    return fdaqc.load(SOURCE), fdaqc.load(TARGET)
