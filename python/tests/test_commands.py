"""usvbench.montecarlo, tune, benchmark: the CLI's subcommand in this process, the
same files as `usvbench ...` in a child process, the tables read back."""

import json
import os
import subprocess

import numpy as np
import pytest

import usvbench
from conftest import CLI, load_json, run_cli


def short_base():
    s = load_json(usvbench.data_path("scenarios/paper_straight.json"))
    s["simulation"].update({"t_final": 2, "output_interval": 0.1})
    return s


def small_sweep():
    sw = load_json(usvbench.data_path("sweeps/paper_straight_mc.json"))
    sw.update({"base": short_base(), "runs": 3})
    return sw


def small_tune(tmp_path):
    t = load_json(usvbench.data_path("tuning/paper_straight_binn_ntsm.json"))
    sweep = tmp_path / "sweep.json"
    sweep.write_text(json.dumps(small_sweep()))
    t.update({"base": short_base(), "test": {"sweep": str(sweep), "seed": 11, "draws": 2}})
    return t


def timing(name):
    return "wall" in name or "seconds" in name


def same_tables(a, b):
    """Two results' tables equal, value for value, but for timings."""
    assert sorted(a) == sorted(b)
    for name in a:
        x, y = a[name], b[name]
        assert list(x.columns) == list(y.columns), name
        for col in x.columns:
            if not timing(col):
                assert x[col].equals(y[col]), f"{name}.{col}"


def cli_tables(folder):
    return usvbench.read_tables(folder, use_pandas=True)


def test_montecarlo_writes_the_cli_folder_and_returns_its_tables(tmp_path):
    path = tmp_path / "sweep.json"
    path.write_text(json.dumps(small_sweep()))
    run_cli("montecarlo", path, "--out", tmp_path / "cli", "--no-figures", "--threads", "2")
    r = usvbench.montecarlo(small_sweep(), tmp_path / "py", threads=1, figures=False)
    assert r.exit_code == 0 and r.out == str(tmp_path / "py")
    assert sorted(os.listdir(tmp_path / "cli")) == sorted(os.listdir(tmp_path / "py"))
    assert {"runs", "summary", "paired"} <= set(r.tables)
    same_tables(cli_tables(tmp_path / "cli"), r.tables)
    assert len(r["runs"]) == 3 * 4  # runs x configurations
    # Without pandas: numpy structured arrays with the same values.
    arr = usvbench.read_tables(tmp_path / "py", use_pandas=False)["runs"]
    assert isinstance(arr, np.ndarray) and arr.dtype.names == tuple(r["runs"].columns)
    for col in arr.dtype.names:
        if arr.dtype[col].kind == "f":
            assert np.array_equal(arr[col], r["runs"][col].to_numpy(), equal_nan=True), col


def test_montecarlo_bad_input_is_a_value_error_naming_the_key(tmp_path):
    sw = small_sweep()
    sw["runs"] = -1
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(sw))
    rc, _, err = run_cli("montecarlo", path, "--out", tmp_path / "cli", "--no-figures", check=False)
    assert rc == 2
    with pytest.raises(ValueError) as e:
        usvbench.montecarlo(path, tmp_path / "py", figures=False)
    assert str(e.value) == err.splitlines()[0][len("usvbench: error: "):]
    assert "runs" in str(e.value)
    assert not (tmp_path / "py").exists()
    with pytest.raises(ValueError, match="threads"):
        usvbench.montecarlo(small_sweep(), tmp_path / "py", threads=5000, figures=False)


def test_montecarlo_stop_after_and_resume(tmp_path):
    r = usvbench.montecarlo(small_sweep(), tmp_path / "py", stop_after=5, figures=False)
    assert r.exit_code == 4
    r = usvbench.montecarlo(small_sweep(), tmp_path / "py", resume=True, figures=False)
    assert r.exit_code == 0 and len(r["runs"]) == 12


def test_tune_writes_the_cli_folder_and_returns_its_tables(tmp_path):
    path = tmp_path / "tune.json"
    path.write_text(json.dumps(small_tune(tmp_path)))
    run_cli("tune", path, "--out", tmp_path / "cli", "--no-figures", "--budget", "4")
    r = usvbench.tune(small_tune(tmp_path), tmp_path / "py", budget=4, figures=False)
    assert r.exit_code == 0
    assert sorted(os.listdir(tmp_path / "cli")) == sorted(os.listdir(tmp_path / "py"))
    assert r.tables, "tune writes CSV tables"
    same_tables(cli_tables(tmp_path / "cli"), r.tables)


def cli_has_benchmark():
    return subprocess.run([CLI, "benchmark", "--help"], capture_output=True).returncode == 0


@pytest.mark.skipif(not cli_has_benchmark(), reason="this build has no `usvbench benchmark` subcommand")
def test_benchmark_goes_through_the_same_path(tmp_path):
    with pytest.raises(ValueError):
        usvbench.benchmark(tmp_path / "missing.json", tmp_path / "py")


def test_an_unknown_option_is_the_cli_value_error(tmp_path):
    with pytest.raises(ValueError, match="--no-such-option"):
        usvbench.montecarlo(small_sweep(), tmp_path / "py", no_such_option=1)


def test_only_the_file_references_of_a_dict_spec_are_made_absolute():
    # A controller key named "base" is a value, not a path (it reached a factory as /cwd/mode_a).
    spec = {"base": "scenarios/x.json", "train": {"sweep": "s.json"}, "test": {"sweep": "/abs/t.json"},
            "tasks": [{"name": "a", "base": "b.json", "set": {"controller.base": "mode_a"}}],
            "configurations": [{"name": "c", "controller": {"type": "p", "base": "mode_a", "sweep": "x"}}]}
    out = usvbench._absolute_paths(spec)
    assert out["base"] == os.path.abspath("scenarios/x.json")
    assert out["train"]["sweep"] == os.path.abspath("s.json") and out["test"]["sweep"] == "/abs/t.json"
    assert out["tasks"][0]["base"] == os.path.abspath("b.json")
    assert out["tasks"][0]["set"]["controller.base"] == "mode_a"
    assert out["configurations"][0]["controller"] == {"type": "p", "base": "mode_a", "sweep": "x"}
    assert spec["base"] == "scenarios/x.json"  # the caller's dict is left as it was
