#!/bin/bash
# Builds examples/out_of_tree_controller against a temporary prefix alone (the
# source and build trees hidden where that is allowed, run_without_trees) and
# runs its controller los_pid both ways: as a plug-in of the installed
# usvbench (--plugin: simulate, montecarlo, tune, check-plugin and a benchmark
# suite with los_pid against binn_ntsm, quick profile) and as a program of its own, whose simulate must give
# the plug-in's metrics byte for byte (but the wall-clock times).
# usage: example_test.sh SOURCE_DIR BUILD_DIR [CMAKE_ARG...]
. "$(dirname "$0")/common.sh"
SRC=$(realpath "$1")
BUILD=$(realpath "$2")
shift 2

P=$TMP/prefix
D=$P/share/usvbench
install_prefix "$BUILD" "$P"
expect_file "$P/include/usvbench/cli/plugin_api.hpp" "$P/include/usvbench/cli/entry.hpp" \
  "$P/include/usvbench/experiments/run/conformance.hpp"
cp -r "$SRC/examples/out_of_tree_controller" "$TMP/example"
cargs=(-DCMAKE_PREFIX_PATH="$P" "$@")
args=$(printf ' %q' "${cargs[@]}")
SO=$TMP/b/liblos_pid_plugin.so

# The inputs: the installed sweep and tuning file with los_pid as their controller.
/usr/bin/python3 - "$D" "$TMP" <<'PY'
import json, sys
d, tmp = sys.argv[1], sys.argv[2]
base = json.load(open(f"{d}/scenarios/paper_straight.json"))
base["controller"] = {"type": "los_pid"}
base["simulation"]["t_final"] = 5
json.dump(base, open(f"{tmp}/los_straight.json", "w"), indent=2)
sw = json.load(open(f"{d}/sweeps/paper_straight_mc.json"))
sw["base"] = f"{tmp}/los_straight.json"
sw["configurations"] = [{"name": "los_pid", "controller": {"type": "los_pid"}},
                        {"name": "binn_ntsm", "controller": json.load(open(f"{d}/scenarios/paper_straight.json"))["controller"]}]
json.dump(sw, open(f"{tmp}/los_mc.json", "w"), indent=2)
tu = json.load(open(f"{d}/tuning/paper_straight_binn_ntsm.json"))
tu["base"] = f"{tmp}/los_straight.json"
tu["parameters"] = [{"key": "controller.kp_psi", "low": 0.05, "high": 1.0, "scale": "log"},
                    {"key": "controller.lookahead", "low": 5, "high": 100, "scale": "log"}]
tu["test"]["sweep"] = f"{tmp}/los_mc.json"
json.dump(tu, open(f"{tmp}/los_tune.json", "w"), indent=2)
# The installed suite cut to its straight task, los_pid (proposed) against binn_ntsm, at the
# smallest sizes whose design check passes: F = 2 comparisons, 4 / 2^8 < 0.05 with 8 draws.
su = json.load(open(f"{d}/suites/paper.json"))
su["tasks"] = [t for t in su["tasks"] if t["name"] == "straight"]
su["tasks"][0]["base"] = f"{d}/scenarios/paper_straight.json"
su["proposed"] = "los_pid"
su["controllers"] = [{"name": "los_pid", "type": "los_pid", "parameters": tu["parameters"]},
                     next(c for c in su["controllers"] if c["name"] == "binn_ntsm")]
su["profiles"]["quick"] = {"budget": 2, "tuning_seeds": 1, "train_draws": 1, "heldout": 8, "horizon_scale": 0.05}
json.dump(su, open(f"{tmp}/los_suite.json", "w"), indent=2)
PY

mkdir "$TMP/work"
cd "$TMP/work"
cat >runs.sh <<EOF
cmake -S "$TMP/example" -B "$TMP/b" $args >configure.log 2>&1 || { cat configure.log; exit 11; }
cmake --build "$TMP/b" -j2 >build.log 2>&1 || { cat build.log; exit 12; }
U="$P/bin/usvbench --plugin $SO"
\$U list >list.txt || exit 13
"$P/bin/usvbench" check-plugin "$SO" >check.txt 2>&1 || { cat check.txt; exit 14; }
\$U simulate "$TMP/los_straight.json" --set simulation.t_final=100 --out sim >sim.log 2>&1 || { cat sim.log; exit 15; }
USVBENCH_DATA_DIR="$D" "$TMP/b/los_usvbench" simulate "$TMP/los_straight.json" --set simulation.t_final=100 \
  --out own >own.log 2>&1 || { cat own.log; exit 16; }
\$U montecarlo "$TMP/los_mc.json" --runs 2 --out mc --no-figures --threads 2 >mc.log 2>&1 || { cat mc.log; exit 17; }
\$U tune "$TMP/los_tune.json" --budget 3 --out tune --no-figures --threads 2 >tune.log 2>&1 || { cat tune.log; exit 18; }
\$U benchmark "$TMP/los_suite.json" --profile quick --out bench --no-figures --threads 2 >bench.log 2>&1 ||
  { cat bench.log; exit 19; }
EOF
run_without_trees runs.sh "$SRC" "$BUILD"

! grep -rq -F "$SRC/" "$TMP/b/CMakeCache.txt" "$TMP/b/CMakeFiles" || fail "the example saw the source tree"
grep -q "los_pid .*\[from plug-in $SO\]" list.txt || fail "usvbench list does not show los_pid from the plug-in: $(cat list.txt)"
grep -q "6 of 6 checks passed" check.txt || fail "check-plugin: $(cat check.txt)"
grep -v '"wall_seconds' sim/metrics.json >sim.cmp
grep -v '"wall_seconds' own/metrics.json >own.cmp
cmp sim.cmp own.cmp || fail "the own program's metrics differ from the plug-in's"
cmp sim/trajectory.csv own/trajectory.csv || fail "the own program's trajectory differs from the plug-in's"
expect_file mc/runs.csv mc/summary.json tune/best.json
# Tracking: final position error below 1 m (from e_p(0) = 53.9 m; tests/plugin_cli_test.cpp
# bounds the cross-track error against the linearised LOS loop).
/usr/bin/python3 - sim/metrics.json <<'PY' || fail "los_pid does not track"
import json, sys
m = json.load(open(sys.argv[1]))
v = m["metrics"]["final_ep"] if "metrics" in m else m["final_ep"]
print(f"los_pid final_ep = {v} m")
sys.exit(0 if v < 1.0 else 1)
PY
grep -q "los_pid" mc/runs.csv || fail "mc/runs.csv has no los_pid row"
expect_file bench/design.json bench/leaderboard.csv
grep -q "los_pid" bench/leaderboard.csv || fail "bench/leaderboard.csv has no los_pid row: $(cat bench/leaderboard.csv)"
echo "benchmark: $(head -3 bench/leaderboard.csv | tr '\n' ' ')"
echo "example_test: OK"
