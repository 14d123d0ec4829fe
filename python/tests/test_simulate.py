"""usvbench.simulate, defaults and list_plugins against the CLI of the same build."""

import csv
import json
import math
import struct

import numpy as np
import pytest

import usvbench
from conftest import load_json, run_cli

SHORT = ["simulation.t_final=3", "simulation.output_interval=0.05"]


def bits(v):
    """The 64 bits of a float (None for JSON null)."""
    return None if v is None else struct.pack("<d", float(v))


def same_bits(a, b, path=""):
    """Every number of two JSON values compared by its float bits; the keys and strings equal."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and sorted(a) == sorted(b), path
        for k in a:
            same_bits(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same_bits(x, y, f"{path}[{i}]")
    elif isinstance(a, bool) or a is None or isinstance(a, str):
        assert a == b, path
    else:
        assert not isinstance(b, (bool, str)) and bits(a) == bits(b), f"{path}: {a!r} != {b!r}"


def without_wall_time(m):
    """metrics.json without its two timings (measured, so different in every run)."""
    return {k: v for k, v in m.items() if k not in ("wall_seconds", "wall_seconds_per_simulated_second")}


@pytest.mark.parametrize("sets", [SHORT, SHORT + ["controller.type=smc", "observer.type=leso"],
                                  SHORT + ["simulation.integrator=dp5"]])
def test_metrics_trajectory_scenario_bit_for_bit_with_the_cli(tmp_path, straight, sets):
    args = [a for s in sets for a in ("--set", s)]
    run_cli("simulate", straight, "--out", tmp_path / "cli", *args)
    r = usvbench.simulate(straight, set=sets)
    same_bits(without_wall_time(load_json(tmp_path / "cli" / "metrics.json")), without_wall_time(r.metrics))
    same_bits(load_json(tmp_path / "cli" / "scenario.json"), r.scenario)
    with open(tmp_path / "cli" / "trajectory.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert list(r.trajectory) == rows[0]
    for j, name in enumerate(rows[0]):
        col = r.trajectory[name]
        assert isinstance(col, np.ndarray) and col.dtype == np.float64 and len(col) == len(rows) - 1
        want = np.array([float(row[j]) for row in rows[1:]])  # float() is correctly rounded
        nan = np.isnan(want)  # "nan" in the CSV: the estimate columns without an observer state
        assert np.array_equal(nan, np.isnan(col)), name
        assert np.array_equal(col[~nan].view(np.uint64), want[~nan].view(np.uint64)), name


def test_a_dict_scenario_and_dict_sets_give_the_same_run(straight):
    a = usvbench.simulate(straight, set=SHORT)
    b = usvbench.simulate(load_json(straight), set={"simulation.t_final": 3, "simulation.output_interval": 0.05})
    same_bits(without_wall_time(a.metrics), without_wall_time(b.metrics))
    for k in a.trajectory:
        assert np.array_equal(a.trajectory[k], b.trajectory[k], equal_nan=True), k
    assert a.status["steps"] == 3000 and not a.status["diverged"]


def cli_error(*args):
    rc, _, err = run_cli(*args, check=False)
    assert rc == 2
    first = err.splitlines()[0]
    assert first.startswith("usvbench: error: ")
    return first[len("usvbench: error: "):]


@pytest.mark.parametrize("bad", ["simulation.dt=-1", "controller.lambda9=3", "observer.type=nope"])
def test_bad_input_is_a_value_error_with_the_cli_message(tmp_path, straight, bad):
    want = cli_error("simulate", straight, "--out", tmp_path / "o", "--set", bad)
    with pytest.raises(ValueError) as e:
        usvbench.simulate(straight, set=[bad])
    assert str(e.value) == want
    assert want.split(":")[0].split(".")[0] == bad.split(".")[0]  # the message names the key's section
    assert not (tmp_path / "o").exists()


def test_a_scenario_that_is_no_object_and_a_missing_file_are_value_errors(tmp_path):
    p = tmp_path / "list.json"
    p.write_text("[1, 2]")
    with pytest.raises(ValueError, match="a scenario must be a JSON object"):
        usvbench.simulate(p)
    with pytest.raises(ValueError) as e:
        usvbench.simulate(tmp_path / "missing.json")
    assert str(e.value) == cli_error("simulate", tmp_path / "missing.json", "--out", tmp_path / "o")


# The controller types of the test plug-ins (tests/plugins/, examples/out_of_tree_controller).
PLUGIN_TYPES = {"los_pid", "test_pd"}


def test_defaults_and_list_equal_the_cli(tmp_path):
    _, out, _ = run_cli("defaults", "--set", "controller.type=smc")
    same_bits(json.loads(out), usvbench.defaults(set="controller.type=smc"))
    _, listing, _ = run_cli("list")
    plugins = usvbench.list_plugins()
    assert set(plugins) == {"references", "disturbances", "controllers", "observers", "integrators"}
    for family, entries in plugins.items():
        assert f"{family}:" in listing
        for name, desc in entries.items():
            if family == "controllers" and name in PLUGIN_TYPES and f"  {name} " not in listing:
                continue  # loaded into this process by test_plugins.py; the child CLI has no --plugin
            assert f"  {name:<12} {desc}" in listing
    assert {"binn_ntsm", "smc", "nftsm"} <= set(plugins["controllers"])


def test_a_diverging_run_returns_its_status(straight):
    r = usvbench.simulate(straight, set=SHORT + ["simulation.divergence_bound=1"])
    assert r.status["diverged"] and r.status["t_end"] < 3
    assert math.isfinite(r.status["diverged_time"])
