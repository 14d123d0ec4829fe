"""C++ plug-ins in the Python module: `run_cli(["--plugin", PATH, ...])` and
usvbench.load_plugin(PATH) load examples/out_of_tree_controller's los_pid into
this process (the module's library symbols are made global for it), simulate
with it, and give the metrics of the usvbench executable with the same plug-in
bit for bit; refusals are ValueErrors naming the plug-in and the reason."""

import json
import os
import shutil

import pytest

import usvbench
from conftest import load_json, run_cli

PLUGIN_DIR = os.environ.get("USVBENCH_TEST_PLUGIN_DIR")
pytestmark = pytest.mark.skipif(not PLUGIN_DIR, reason="needs the build's test plug-ins (ctest sets the folder)")


def plugin(name):
    p = os.path.join(PLUGIN_DIR, f"lib{name}.so")
    assert os.path.isfile(p), f"{p}: not built (target {name})"
    return p


SETS = ["controller.type=los_pid", "simulation.t_final=10"]


def without_timings(m):
    return {k: v for k, v in m.items() if "wall_seconds" not in k}


def cli_metrics(tmp_path, name):
    args = ["--plugin", plugin("los_pid_plugin"), "simulate", usvbench.data_path("scenarios/paper_straight.json"),
            "--out", tmp_path / name]
    for s in SETS:
        args += ["--set", s]
    run_cli(*args)
    return without_timings(load_json(tmp_path / name / "metrics.json"))


def test_run_cli_loads_a_plugin_and_simulates_with_it(tmp_path):
    expected = cli_metrics(tmp_path, "exe")  # the usvbench executable in a child process
    args = ["--plugin", plugin("los_pid_plugin"), "simulate", usvbench.data_path("scenarios/paper_straight.json"),
            "--out", str(tmp_path / "mod")]
    for s in SETS:
        args += ["--set", s]
    assert usvbench.run_cli(args) == 0
    got = without_timings(load_json(tmp_path / "mod" / "metrics.json"))
    assert json.dumps(got, sort_keys=True) == json.dumps(expected, sort_keys=True)
    assert got["final_ep"] < 53.9  # from e_p(0) = 53.9 m it closes in on the reference
    # Again in the same process: the plug-in loaded by the first call is not loaded twice.
    assert usvbench.run_cli(args[:2] + ["list"]) == 0
    assert "los_pid" in usvbench.list_plugins()["controllers"]


def test_load_plugin_gives_simulate_the_plugins_type(tmp_path):
    usvbench.load_plugin(plugin("los_pid_plugin"))
    usvbench.load_plugin(plugin("los_pid_plugin"))  # a second load of the same file changes nothing
    r = usvbench.simulate(usvbench.data_path("scenarios/paper_straight.json"), set=SETS)
    assert r.scenario["controller"]["type"] == "los_pid"
    assert "e_ct" in r.trajectory  # the plug-in's own diagnostic channel
    assert json.dumps(without_timings(r.metrics), sort_keys=True) == \
        json.dumps(cli_metrics(tmp_path, "exe"), sort_keys=True)


@pytest.mark.parametrize("variant, reason", [
    ("test_plugin_2", "was built against plug-in API version 1, this usvbench has version 2"),
    ("test_plugin_8", 'the controller type name "python" is reserved'),
])
def test_a_refused_plugin_is_a_value_error_naming_it(variant, reason):
    with pytest.raises(ValueError) as e:
        usvbench.load_plugin(plugin(variant))
    assert f"plug-in {plugin(variant)}: " in str(e.value) and reason in str(e.value)
    with pytest.raises(ValueError) as e:
        usvbench.run_cli(["--plugin", plugin(variant), "list"])
    assert reason in str(e.value)


def test_the_plugin_needs_the_module_symbols_made_global():
    """In a fresh process: Python loads _usvbench with RTLD_LOCAL, so the plug-in's
    references to the library do not resolve by themselves (what failed before the loader
    promoted the module); load_plugin makes them resolve."""
    import subprocess
    import sys
    code = ("import ctypes, os, sys, usvbench\n"
            "p = sys.argv[1]\n"
            "try:\n"
            "    ctypes.CDLL(p, mode=os.RTLD_NOW | os.RTLD_LOCAL)\n"
            "    print('resolved alone')\n"
            "except OSError as e:\n"
            "    print('unresolved:', 'undefined symbol' in str(e))\n"
            "usvbench.load_plugin(p)\n"
            "print('loaded:', 'los_pid' in usvbench.list_plugins()['controllers'])\n")
    out = subprocess.run([sys.executable, "-c", code, plugin("los_pid_plugin")], capture_output=True, text=True,
                         check=True, timeout=120).stdout.split("\n")
    assert out[:2] == ["unresolved: True", "loaded: True"], out


def test_a_plugin_file_rebuilt_since_it_was_loaded_is_refused(tmp_path):
    # A file loaded once, then changed on disk: loading it again used to do nothing silently.
    # In a fresh process, so that its type is not already registered by another test.
    import subprocess
    import sys
    copy = tmp_path / "liblos_copy.so"
    shutil.copyfile(plugin("los_pid_plugin"), copy)
    code = ("import sys, usvbench\n"
            "p = sys.argv[1]\n"
            "usvbench.load_plugin(p)\n"
            "usvbench.load_plugin(p)\n"  # unchanged: nothing to do
            "open(p, 'ab').write(b'\\0')\n"
            "try:\n"
            "    usvbench.load_plugin(p)\n"
            "except ValueError as e:\n"
            "    print(e)\n")
    out = subprocess.run([sys.executable, "-c", code, str(copy)], capture_output=True, text=True, check=True,
                         timeout=120).stdout
    assert "liblos_copy.so: has changed on disk since it was loaded" in out, out
