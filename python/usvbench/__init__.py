"""usvbench from Python (docs/python.md).

    import usvbench
    r = usvbench.simulate(usvbench.data_path("scenarios/paper_straight.json"),
                          set={"simulation.t_final": 10})
    r.metrics["iae"], r.trajectory["x"], r.scenario["controller"]["type"]

simulate runs in this process and returns its results in memory; montecarlo, tune and
benchmark run the command line's subcommand in this process (the same code, the same files)
and return the folder's tables. While C++ runs the GIL is released and Ctrl-C stops the run
(KeyboardInterrupt, temporaries removed). Bad input raises ValueError with the CLI's message.
"""

import copy
import json
import math
import os
import tempfile
import threading

from . import _usvbench
from ._tables import read_table, read_tables

__all__ = ["simulate", "defaults", "list_plugins", "load_plugin", "montecarlo", "tune", "benchmark", "run_cli",
           "pursuit_law_cpp",
           "data_path", "read_table", "read_tables", "SimulationResult", "CommandResult", "CommandError",
           "__version__"]

__version__ = _usvbench.version.split()[-1]


def _find_data_dir():
    """The folder of scenarios/, sweeps/, tuning/: $USVBENCH_DATA_DIR, else the installed
    PREFIX/share/usvbench (this package is PREFIX/lib/python3/dist-packages/usvbench), else the
    build tree's BUILD/share/usvbench (the package is BUILD/python/usvbench)."""
    here = os.path.dirname(os.path.abspath(__file__))
    for rel in ("../../../../share/usvbench", "../../share/usvbench"):
        d = os.path.normpath(os.path.join(here, rel))
        if os.path.isdir(os.path.join(d, "scenarios")):
            return d
    return None


# The C++ core finds its data beside its executable, which here is python3: tell it where.
if not os.environ.get("USVBENCH_DATA_DIR"):
    _d = _find_data_dir()
    if _d is not None:
        os.environ["USVBENCH_DATA_DIR"] = _d


def data_path(rel):
    """The path of a shipped file, e.g. data_path("scenarios/paper_straight.json")."""
    d = os.environ.get("USVBENCH_DATA_DIR") or _find_data_dir()
    if d is None:
        raise FileNotFoundError("usvbench: no data folder found; set USVBENCH_DATA_DIR")
    return os.path.join(d, rel)


def _check_finite(value, key):
    """JSON has no NaN or infinity: a ValueError naming the key of the first such number
    (dotted path, list items as [i]), as the CLI names a bad key."""
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"{key}: must be a finite number (got {value!r})")
    if isinstance(value, dict):
        for k, v in value.items():
            _check_finite(v, f"{key}.{k}" if key else str(k))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            _check_finite(v, f"{key}[{i}]")


def _dumps(value, key=""):
    _check_finite(value, key)
    return json.dumps(value, allow_nan=False)


def _sets(set):
    """--set assignments from None, a "key=value" string, a list of them, or a dict
    {key: value} (values other than strings written as JSON)."""
    if set is None:
        return []
    if isinstance(set, str):
        return [set]
    if isinstance(set, dict):
        return [f"{k}={v if isinstance(v, str) else _dumps(v, str(k))}" for k, v in set.items()]
    return [str(s) for s in set]


class SimulationResult:
    """One run: .trajectory (column -> numpy array, the columns of trajectory.csv), .metrics
    (metrics.json as a dict), .scenario (the resolved scenario.json as a dict), .status (the
    run's status: diverged, diverged_time, diverged_reason, t_end, steps, ...)."""

    def __init__(self, metrics, scenario, trajectory, status):
        self.metrics, self.scenario, self.trajectory, self.status = metrics, scenario, trajectory, status

    def __repr__(self):
        return f"SimulationResult({len(self.trajectory.get('t', []))} samples, diverged={self.status['diverged']})"


def simulate(scenario, set=None, controller=None):
    """Runs one scenario (a path, or a dict in the scenario format of docs/scenario.md) with
    the --set overrides `set` and returns a SimulationResult; metrics bit for bit those of
    `usvbench simulate`. controller: a Python controller object (docs/python.md) run in place
    of the scenario's controller section, single-threaded. A divergence is no error: see
    .status["diverged"]."""
    if isinstance(scenario, dict):
        source, is_path = _dumps(scenario), False
    else:
        source, is_path = os.fspath(scenario), True
    metrics, resolved, cols, status = _usvbench.simulate(source, is_path, _sets(set), controller)
    return SimulationResult(json.loads(metrics), json.loads(resolved), dict(cols), status)


def pursuit_law_cpp(vessel, kp=0.5, ku=1.0, ki=0.05, kpsi=1.5, kr=3.0):
    """The pursuit law of examples/python/prototype_controller.py in C++ (python/pursuit_law.hpp),
    for simulate(..., controller=...): the same law in both languages, to measure what a
    controller written in Python costs (docs/python.md). vessel: the nominal model (m11, m22,
    m33, d11, d33)."""
    g = _usvbench.PursuitGains()
    for k in ("m11", "m22", "m33", "d11", "d33"):
        setattr(g, k, float(vessel[k]))
    g.kp, g.ku, g.ki, g.kpsi, g.kr = float(kp), float(ku), float(ki), float(kpsi), float(kr)
    return g


def defaults(set=None):
    """The fully resolved default scenario (`usvbench defaults`), as a dict."""
    return json.loads(_usvbench.defaults(_sets(set)))


def list_plugins():
    """The registered plug-ins (`usvbench list`): family -> {name: description}."""
    return _usvbench.list_plugins()


def load_plugin(path):
    """Loads a C++ plug-in (a shared object, docs/extending.md) into this process, as
    `usvbench --plugin PATH` does: its types are then usable by simulate, montecarlo, tune and
    benchmark for the rest of the process. A file loaded before (here or by run_cli's
    --plugin) is not loaded again. A refusal is a ValueError naming the plug-in and the reason."""
    _usvbench.load_plugin(os.fspath(path))


def _with_controllers(controllers, options, call):
    """Runs call() with the Python controllers `controllers` ({type name: class or callable
    making the controller from the section's keys}) registered as controller types, and
    removed again afterwards. They run single-threaded: threads is 1 (anything else is a
    ValueError)."""
    if not controllers:
        return call()
    if not isinstance(controllers, dict):
        raise ValueError("controllers: must be a dict {type name: class or callable} (got "
                         f"{type(controllers).__name__})")
    threads = options.get("threads")
    if threads is not None and (isinstance(threads, bool) or threads != 1):
        raise ValueError(f"threads: a controller written in Python runs single-threaded (got threads={threads!r}); "
                         "leave threads out or give threads=1")
    options["threads"] = 1
    added = []
    with _registering:  # the registry changes only while no other such call runs
        try:
            for name, factory in controllers.items():
                if not isinstance(name, str):
                    raise ValueError(f"controllers: a type name must be a string (got {name!r})")
                _usvbench.register_controller(name, factory)
                added.append(name)
            return call()
        finally:
            for name in added:
                _usvbench.unregister_controller(name)


_registering = threading.Lock()


class CommandError(RuntimeError):
    """A subcommand failed in another way than bad input: .exit_code (docs/cli.md), message."""

    def __init__(self, exit_code, message):
        super().__init__(f"usvbench exit {exit_code}: {message}")
        self.exit_code = exit_code


def run_cli(args):
    """Runs `usvbench ARGS...` in this process; returns the exit code (0, 3 a run diverged,
    4 stopped by --stop-after). Raises ValueError (exit 2, the CLI's message), OSError (exit 6),
    KeyboardInterrupt (Ctrl-C), CommandError (any other failure)."""
    rc, message = _usvbench.run_cli([os.fspath(a) if isinstance(a, os.PathLike) else str(a) for a in args])
    if rc == 2:
        raise ValueError(message)
    if rc == 6:
        raise OSError(message)
    if rc not in (0, 3, 4):
        raise CommandError(rc, message)
    return rc


class CommandResult:
    """A subcommand's output folder: .out, .exit_code, .tables (file name without .csv ->
    pandas DataFrame, or numpy structured array without pandas); result["runs"] is
    result.tables["runs"]."""

    def __init__(self, out, exit_code, tables):
        self.out, self.exit_code, self.tables = out, exit_code, tables

    def __getitem__(self, name):
        return self.tables[name]

    def __repr__(self):
        return f"CommandResult({self.out!r}, exit_code={self.exit_code}, tables={sorted(self.tables)})"


def _absolute_paths(j):
    """The file references of a sweep, tune or suite file made absolute (the spec is written to a
    temporary folder): the top-level `base`, `train.sweep` and `test.sweep`, every
    `tasks[i].base`. Nothing else is touched: a controller key named `base` is a value."""
    if not isinstance(j, dict):
        return j
    j = copy.deepcopy(j)

    def fix(d, key):
        if isinstance(d, dict) and isinstance(d.get(key), str) and not os.path.isabs(d[key]):
            d[key] = os.path.abspath(d[key])

    fix(j, "base")
    for part in ("train", "test"):
        fix(j.get(part), "sweep")
    if isinstance(j.get("tasks"), list):
        for t in j["tasks"]:
            fix(t, "base")
    return j


def _option_args(options):
    """Keyword arguments as options: name_x=v -> --name-x v; True -> the flag; False, None ->
    nothing; a list -> the option repeated; figures=False -> --no-figures; set -> --set."""
    args = []
    for key, value in options.items():
        if key == "figures":
            if not value:
                args.append("--no-figures")
            continue
        if key == "set":
            for s in _sets(value):
                args += ["--set", s]
            continue
        flag = "--" + key.replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            args.append(flag)
        elif isinstance(value, (list, tuple)):
            for v in value:
                args += [flag, str(v)]
        else:
            args += [flag, os.fspath(value) if isinstance(value, os.PathLike) else str(value)]
    return args


def _command(name, spec, out, options, use_pandas):
    with tempfile.TemporaryDirectory(prefix="usvbench-py-") as tmp:
        if isinstance(spec, dict):
            path = os.path.join(tmp, name + ".json")
            text = _dumps(_absolute_paths(spec))
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        else:
            path = os.fspath(spec)
        rc = run_cli([name, path, "--out", os.fspath(out)] + _option_args(options))
    return CommandResult(os.fspath(out), rc, read_tables(os.fspath(out), use_pandas))


def montecarlo(sweep, out, use_pandas=None, controllers=None, **options):
    """`usvbench montecarlo SWEEP --out OUT ...` (docs/montecarlo.md): sweep a path or a dict;
    options runs, threads, seed, keep, force, resume, shard, stop_after, figures, progress,
    replay, run, config. controllers: {type name: Python controller class or factory}, usable
    by that type name in the sweep for this call (single-threaded). Returns a CommandResult
    (tables runs, summary, paired)."""
    return _with_controllers(controllers, options, lambda: _command("montecarlo", sweep, out, options, use_pandas))


def tune(tune_file, out, use_pandas=None, controllers=None, **options):
    """`usvbench tune TUNE --out OUT ...` (docs/tuning.md): options budget, threads, seed,
    resume, set, stop_after, figures, progress; controllers as for montecarlo. Returns a
    CommandResult."""
    return _with_controllers(controllers, options, lambda: _command("tune", tune_file, out, options, use_pandas))


def benchmark(suite, out, use_pandas=None, controllers=None, **options):
    """`usvbench benchmark SUITE --out OUT ...` (the options of that subcommand); controllers as
    for montecarlo. Returns a CommandResult (tables per_draw, leaderboard, ...)."""
    return _with_controllers(controllers, options, lambda: _command("benchmark", suite, out, options, use_pandas))
