"""`import usvbench` from an installed prefix: cmake --install into a temporary
prefix, then the module from PREFIX/lib/python3/dist-packages, run from another
working directory with no USVBENCH_DATA_DIR, gives the metrics of PREFIX/bin/usvbench
bit for bit."""

import json
import os
import shutil
import subprocess
import sys

import pytest

BUILD = os.environ.get("USVBENCH_TEST_BUILD_DIR")


@pytest.mark.skipif(not BUILD or not shutil.which("cmake"), reason="needs the build folder (ctest sets it)")
def test_the_installed_module_matches_the_installed_cli(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", BUILD, "--prefix", str(prefix)], check=True, capture_output=True)
    pkg = prefix / "lib" / "python3" / "dist-packages" / "usvbench"
    assert (pkg / "__init__.py").is_file() and any(n.startswith("_usvbench") for n in os.listdir(pkg))
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("USVBENCH_DATA_DIR", "PYTHONPATH")}
    env["PYTHONPATH"] = str(prefix / "lib" / "python3" / "dist-packages")
    sets = ["simulation.t_final=2"]
    scen = prefix / "share" / "usvbench" / "scenarios" / "paper_straight.json"
    subprocess.run([str(prefix / "bin" / "usvbench"), "simulate", str(scen), "--out", "cli", "--set", sets[0]],
                   cwd=work, env=env, check=True, capture_output=True)
    code = ("import json, usvbench; r = usvbench.simulate(usvbench.data_path('scenarios/paper_straight.json'), "
            f"set={sets!r}); print(usvbench.__file__); print(json.dumps(r.metrics))")
    p = subprocess.run([sys.executable, "-c", code], cwd=work, env=env, capture_output=True, text=True, check=True)
    where, metrics = p.stdout.splitlines()
    assert where.startswith(str(pkg))
    py = json.loads(metrics)
    cli = json.load(open(work / "cli" / "metrics.json"))
    for k in ("wall_seconds", "wall_seconds_per_simulated_second"):
        py.pop(k), cli.pop(k)
    assert json.dumps(py, sort_keys=True) == json.dumps(cli, sort_keys=True)  # shortest round-trip text: the bits
