"""The Python prototype example, its C++ twin and the documented cost numbers."""

import importlib.util
import json
import os
import re
import subprocess
import sys

import numpy as np

import usvbench
from conftest import SOURCE_DIR

EXAMPLES = os.path.join(SOURCE_DIR, "examples", "python")


def load_example(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(EXAMPLES, name + ".py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_python_law_and_its_cpp_twin_give_the_same_run():
    proto = load_example("prototype_controller")
    path = usvbench.data_path("scenarios/paper_straight.json")
    sets = ["simulation.t_final=20", "simulation.output_interval=0.1"]
    vessel = usvbench.simulate(path, set=["simulation.t_final=0.01"]).scenario["vessel"]
    py = usvbench.simulate(path, set=sets, controller=proto.PursuitController(vessel))
    cpp = usvbench.simulate(path, set=sets, controller=usvbench.pursuit_law_cpp(vessel))
    for col in ("x", "y", "psi", "u", "v", "r", "tau_u", "tau_r", "e_u"):
        a, b = py.trajectory[col], cpp.trajectory[col]
        assert np.array_equal(a, b), col  # the same operations in the same order: the same bits
    assert py.metrics["iae"] == cpp.metrics["iae"]
    assert cpp.scenario["controller"]["type"] == "pursuit_cpp"
    assert np.max(py.trajectory["e_p"][py.trajectory["t"] >= 15]) < 1.0  # it tracks the line after a transient


def test_the_prototype_example_writes_its_figure(tmp_path):
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, "prototype_controller.py"), "--t-final", "5",
                        "--out", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    png = tmp_path / "prototype_vs_binn_ntsm.png"
    assert png.stat().st_size > 10000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "binn_ntsm" in p.stdout and "iae" in p.stdout


def test_the_cost_script_runs(tmp_path):
    out = tmp_path / "cost.json"
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, "controller_cost.py"), "--t-final", "0.5",
                        "--repeats", "1", "--out", str(out)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    r = json.loads(out.read_text())
    assert r["evaluations"] >= 4 * 500  # four RK4 stages per step
    assert set(r["ns_per_derivative"]) == {"pursuit_cpp", "pursuit_python", "idle_python", "binn_ntsm"}


def test_the_documented_cost_is_the_shipped_measurement():
    shipped = json.load(open(os.path.join(SOURCE_DIR, "docs", "python", "controller_cost.json")))
    doc = open(os.path.join(SOURCE_DIR, "docs", "python.md"), encoding="utf-8").read()
    for name, ns in shipped["ns_per_derivative"].items():
        assert re.search(rf"\| `{name}` \| {ns:g} \|", doc), name
    assert f"{shipped['python_over_cpp_same_law']:g} times" in doc
