"""Controllers written in Python in montecarlo and tune: registered under a type name for
the call (controllers={name: factory}), run single-threaded. Ground: the pursuit law of
examples/python/prototype_controller.py and its C++ twin (usvbench.pursuit_law_cpp,
python/pursuit_law.hpp, operation for operation; registered as "pursuit_cpp", the type name
its resolved section carries) give the same bits in every table, so the Python law runs
through the harness exactly as a C++ law would."""

import importlib.util
import json
import os

import pytest

import usvbench
from conftest import SOURCE_DIR, load_json


def prototype():
    path = os.path.join(SOURCE_DIR, "examples", "python", "prototype_controller.py")
    spec = importlib.util.spec_from_file_location("prototype_controller", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


VESSEL = usvbench.defaults()["vessel"]
PURSUIT = prototype().PursuitController
FACTORIES = {"pursuit_py": lambda **gains: PURSUIT(VESSEL, **gains),
             "pursuit_cpp": lambda **gains: usvbench.pursuit_law_cpp(VESSEL, **gains)}


def base(controller_type):
    s = load_json(usvbench.data_path("scenarios/paper_straight.json"))
    s["simulation"].update({"t_final": 2, "output_interval": 0.1})
    s["vessel"] = VESSEL  # the controllers' nominal model is the plant's (no model error below)
    s["controller"] = {"type": controller_type, "kp": 0.5, "kpsi": 1.5}  # a tuned key must be in the section
    return s


def sweep(*types, runs=3):
    sw = load_json(usvbench.data_path("sweeps/paper_straight_mc.json"))
    sw["variables"] = [v for v in sw["variables"] if not v["key"].startswith("model_error.")]
    sw.update({"base": base(types[0]), "runs": runs,
               "configurations": [{"name": t, "controller": {"type": t, "kp": 0.4}} for t in types]})
    return sw


def metric_columns(runs):
    return [c for c in runs.columns if c not in ("run", "config", "seed", "status") and "wall" not in c
            and "seconds" not in c]


def test_montecarlo_runs_a_python_controller_as_its_cpp_twin(tmp_path):
    r = usvbench.montecarlo(sweep("pursuit_py", "pursuit_cpp"), tmp_path / "mc", controllers=FACTORIES,
                            figures=False)
    assert r.exit_code == 0
    runs = r["runs"]
    py, cpp = runs[runs["config"] == "pursuit_py"], runs[runs["config"] == "pursuit_cpp"]
    assert len(py) == len(cpp) == 3
    cols = metric_columns(runs)
    assert "iae" in cols
    for c in cols:
        assert py[c].to_numpy().tobytes() == cpp[c].to_numpy().tobytes(), c
    # The types exist for the call only.
    assert "pursuit_py" not in usvbench.list_plugins()["controllers"]
    with pytest.raises(ValueError, match='unknown controller "pursuit_py"'):
        usvbench.montecarlo(sweep("pursuit_py"), tmp_path / "again", figures=False)


def tune_file(tmp_path, controller_type):
    t = load_json(usvbench.data_path("tuning/paper_straight_binn_ntsm.json"))
    sw = tmp_path / f"sweep_{controller_type}.json"
    sw.write_text(json.dumps(sweep(controller_type, runs=2)))
    t.update({"base": base(controller_type), "test": {"sweep": str(sw), "seed": 11, "draws": 2},
              "parameters": [{"key": "controller.kp", "low": 0.1, "high": 2.0, "scale": "log"},
                             {"key": "controller.kpsi", "low": 0.5, "high": 5.0, "scale": "log"}]})
    return t


def test_tune_tunes_a_python_controller_as_its_cpp_twin(tmp_path):
    a = usvbench.tune(tune_file(tmp_path, "pursuit_py"), tmp_path / "py", budget=4, controllers=FACTORIES,
                      figures=False)
    b = usvbench.tune(tune_file(tmp_path, "pursuit_cpp"), tmp_path / "cpp", budget=4, controllers=FACTORIES,
                      figures=False)
    assert a.exit_code == b.exit_code == 0
    assert sorted(a.tables) == sorted(b.tables) and a.tables
    for name, x in a.tables.items():
        y = b.tables[name]
        for c in x.columns:
            if x[c].dtype.kind == "f" and "wall" not in c and "seconds" not in c:
                assert x[c].to_numpy().tobytes() == y[c].to_numpy().tobytes(), f"{name}.{c}"
    best_py, best_cpp = load_json(tmp_path / "py" / "best.json"), load_json(tmp_path / "cpp" / "best.json")
    assert json.dumps(best_py.get("parameters"), sort_keys=True) == json.dumps(best_cpp.get("parameters"),
                                                                              sort_keys=True)


def test_threads_above_one_with_a_python_controller_is_a_value_error(tmp_path):
    for call in (lambda: usvbench.montecarlo(sweep("pursuit_py"), tmp_path / "mc", controllers=FACTORIES,
                                             threads=2, figures=False),
                 lambda: usvbench.tune(tune_file(tmp_path, "pursuit_py"), tmp_path / "tune", budget=2,
                                       controllers=FACTORIES, threads=0, figures=False)):
        with pytest.raises(ValueError, match="threads: a controller written in Python runs single-threaded"):
            call()
    assert not (tmp_path / "mc").exists() and not (tmp_path / "tune").exists()


def test_a_registered_name_is_refused_naming_it(tmp_path):
    with pytest.raises(ValueError, match='controller type "python" .*reserved'):
        usvbench.montecarlo(sweep("python"), tmp_path / "a", controllers={"python": FACTORIES["pursuit_py"]})
    with pytest.raises(ValueError, match='duplicate controller type "smc" \\(already registered by built-in\\)'):
        usvbench.montecarlo(sweep("smc"), tmp_path / "b", controllers={"smc": FACTORIES["pursuit_py"]})
    # A factory that refuses the section's keys: exit 2 naming the key path and the factory.
    with pytest.raises(ValueError, match=r"^controller: .*<lambda>\(\.\.\.\) refused the parameters \{.*\}: "
                                         r"TypeError: .*unexpected keyword argument 'nonsense'$"):
        usvbench.montecarlo(sweep("pursuit_py"), tmp_path / "c",
                            controllers={"pursuit_py": lambda **k: PURSUIT(VESSEL, nonsense=1, **k)}, figures=False)


def test_benchmark_runs_a_python_controller_as_its_cpp_twin(tmp_path):
    su = load_json(usvbench.data_path("suites/paper.json"))
    su["tasks"] = [t for t in su["tasks"] if t["name"] == "straight"]
    su["tasks"][0]["base"] = usvbench.data_path("scenarios/paper_straight.json")
    params = tune_file(tmp_path, "pursuit_py")["parameters"]
    su["proposed"] = "pursuit_py"
    su["controllers"] = [{"name": t, "type": t, "controller": {"kp": 0.5, "kpsi": 1.5}, "parameters": params}
                         for t in ("pursuit_py", "pursuit_cpp")]
    su["profiles"]["quick"] = {"budget": 2, "tuning_seeds": 1, "train_draws": 1, "heldout": 8, "horizon_scale": 0.02}
    r = usvbench.benchmark(su, tmp_path / "bench", controllers=FACTORIES, figures=False)
    assert r.exit_code == 0
    draws = r["per_draw"]
    py, cpp = draws[draws["controller"] == "pursuit_py"], draws[draws["controller"] == "pursuit_cpp"]
    assert len(py) == len(cpp) > 0
    for c in draws.columns:
        if draws[c].dtype.kind == "f" and "wall" not in c and "seconds" not in c:
            assert py[c].to_numpy().tobytes() == cpp[c].to_numpy().tobytes(), c
