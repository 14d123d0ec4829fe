"""Shared set-up of the Python module's tests: the CLI binary of the same build
(USVBENCH_TEST_CLI, set by ctest) for the comparisons, and short scenarios."""

import json
import os
import subprocess

import pytest

import usvbench

CLI = os.environ.get("USVBENCH_TEST_CLI", "usvbench")
SOURCE_DIR = os.environ.get("USVBENCH_TEST_SOURCE_DIR",
                            os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..")))


def run_cli(*args, check=True):
    """The usvbench executable in a child process: (exit code, stdout, stderr)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"usvbench {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
    return p.returncode, p.stdout, p.stderr


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


@pytest.fixture
def straight():
    """The paper's straight-line scenario file."""
    return usvbench.data_path("scenarios/paper_straight.json")
