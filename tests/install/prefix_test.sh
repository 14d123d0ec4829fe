#!/bin/bash
# Installs the build tree into a temporary prefix, moves the prefix, and runs
# reproduce, montecarlo and tune from it in a working directory outside both
# trees. Checks that the installed executables hold no path of the source or
# build tree and that their data come from the prefix.
# usage: prefix_test.sh SOURCE_DIR BUILD_DIR [MPIRUN...]  (MPIRUN: runs bin/usvbench-mpi too)
. "$(dirname "$0")/common.sh"
SRC=$(realpath "$1")
BUILD=$(realpath "$2")
shift 2
MPIRUN="$*"

install_prefix "$BUILD" "$TMP/p1"
# A prefix is relocatable: nothing in it may depend on where it was installed.
mv "$TMP/p1" "$TMP/prefix"
P=$TMP/prefix
D=$P/share/usvbench
expect_file "$P/bin/usvbench" "$P/lib/libusvbench.a" "$P/include/usvbench/core/data_dir.hpp" \
  "$P/include/usvbench/experiments/run/run.hpp" "$P/include/usvbench/controllers/controller.hpp" \
  "$P/lib/cmake/usvbench/usvbenchConfig.cmake" "$P/lib/cmake/usvbench/usvbenchConfigVersion.cmake" \
  "$P/lib/cmake/usvbench/usvbenchTargets.cmake" "$D/scenarios/paper_straight.json" \
  "$D/sweeps/paper_straight_mc.json" "$D/tuning/paper_straight_binn_ntsm.json" \
  "$D/analysis/plot_reproduction.py" "$D/analysis/plot_common.py"
for f in "$SRC"/scenarios/*.json "$SRC"/sweeps/*.json "$SRC"/tuning/*.json "$SRC"/analysis/*.py; do
  rel=${f#"$SRC"/}
  cmp -s "$f" "$D/$rel" || fail "$D/$rel differs from the source tree's $rel"
done
[ ! -e "$D/analysis/metrics.cpp" ] || fail "C++ sources installed in $D/analysis"
[ ! -e "$P/include/usvbench/experiments/exec/mpi" ] || fail "usvbench-mpi's headers installed without its library"

bins=("$P/bin/usvbench")
[ -x "$BUILD/usvbench-mpi" ] && bins+=("$P/bin/usvbench-mpi")
# A data path compiled in would be the tree's folder as a string of its own,
# or one of its data folders, outside the debug information (which names the
# build folder in a RelWithDebInfo build). Source file names alone may be
# there: the sanitisers keep them for their reports.
for b in "${bins[@]}"; do
  [ -x "$b" ] || fail "not executable: $b"
  strip --strip-debug -o "$TMP/stripped" "$b" || fail "strip --strip-debug $b"
  /usr/bin/python3 - "$TMP/stripped" "$SRC" "$BUILD" <<'PY' || fail "$b has a path of the source or build tree compiled in"
import sys
exe, trees = sys.argv[1], sys.argv[2:]
data = open(exe, "rb").read()
for t in trees:
    for form in (t + "\0", t + "/\0", t + "/share", t + "/scenarios", t + "/sweeps", t + "/tuning", t + "/analysis/plot"):
        if form.encode() in data:
            print(f"{exe}: contains {form!r}", file=sys.stderr)
            sys.exit(1)
PY
done

# The data are the prefix's: an edit to the installed scenario (output every
# 0.02 s instead of 0.01 s) shows in the reproduction's resolved scenario; the
# source tree's copy is untouched.
/usr/bin/python3 - "$D/scenarios/paper_straight.json" <<'PY'
import json, sys
p = sys.argv[1]
j = json.load(open(p))
assert j["simulation"]["output_interval"] == 0.01, j["simulation"]
j["simulation"]["output_interval"] = 0.02
json.dump(j, open(p, "w"), indent=2)
PY

# The runs, from a working directory outside both trees, with both trees
# hidden where that is allowed (run_without_trees, common.sh).
mkdir "$TMP/work"
cd "$TMP/work"
cat >runs.sh <<EOF
set -e
"$P/bin/usvbench" reproduce --out rep --no-figures --t-final 2 --threads 2 >rep.log 2>&1 || { cat rep.log; exit 11; }
"$P/bin/usvbench" montecarlo "$D/sweeps/paper_straight_mc.json" --runs 2 --out mc --no-figures --threads 2 \
  >mc.log 2>&1 || { cat mc.log; exit 12; }
"$P/bin/usvbench" tune "$D/tuning/paper_straight_binn_ntsm.json" --budget 2 --set simulation.t_final=2 \
  --out tune --no-figures --threads 2 >tune.log 2>&1 || { cat tune.log; exit 13; }
# The plotting scripts: the prefix's analysis/*.py, started as /usr/bin/python3 SCRIPT.
"$P/bin/usvbench" figures mc >fig.log 2>&1 || { cat fig.log; exit 14; }
EOF
run_without_trees runs.sh "$SRC" "$BUILD"

expect_file rep/claims.json
interval() { /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["simulation"]["output_interval"])' "$1"; }
[ "$(interval rep/runs/straight/binn_ntsm/scenario.json)" = 0.02 ] || fail "reproduce did not read the prefix's scenarios/"
[ "$(interval rep/runs/circle/binn_ntsm/scenario.json)" = 0.01 ] || fail "reproduce's circle run has another interval"

expect_file mc/runs.csv mc/summary.json mc/figures/*.png
configs=$(/usr/bin/python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["configurations"]))' \
  "$D/sweeps/paper_straight_mc.json")
rows=$(($(wc -l <mc/runs.csv) - 1))
[ "$rows" -eq $((2 * configs)) ] || fail "montecarlo: $rows rows in runs.csv, expected 2 runs x $configs configurations"

expect_file tune/history.csv tune/best.json
# docs/tuning.md: the start evaluation comes on top of the budget.
evals=$(($(wc -l <tune/history.csv) - 1))
[ "$evals" -eq 3 ] || fail "tune: $evals rows in history.csv, expected the start and the budget 2"

# usvbench-mpi from the prefix, on two ranks: the same runs.csv as one process.
if [ -n "$MPIRUN" ]; then
  $MPIRUN -n 2 "$P/bin/usvbench-mpi" montecarlo "$D/sweeps/paper_straight_mc.json" --runs 2 --out mpi \
    --no-figures --threads 1 >mpi.log 2>&1 || { cat mpi.log >&2; fail "usvbench-mpi from the prefix"; }
  cmp mpi/runs.csv mc/runs.csv || fail "usvbench-mpi's runs.csv differs from usvbench's"
fi

# The environment override wins, and a folder without scenarios/ is bad input naming it.
rc=0
USVBENCH_DATA_DIR="$TMP/work" "$P/bin/usvbench" reproduce --out bad --no-figures --t-final 1 >bad.log 2>&1 || rc=$?
[ "$rc" -eq 2 ] || { cat bad.log >&2; fail "USVBENCH_DATA_DIR without scenarios/: exit $rc, expected 2"; }
grep -q "USVBENCH_DATA_DIR" bad.log || fail "the message does not name USVBENCH_DATA_DIR: $(cat bad.log)"
[ ! -e bad ] || fail "a bad USVBENCH_DATA_DIR left an output folder"
# Also for a command that needs the data folder only for its figures, at the end.
rc=0
USVBENCH_DATA_DIR="$TMP/work" "$P/bin/usvbench" montecarlo "$D/sweeps/paper_straight_mc.json" --runs 1 \
  --out bad >bad.log 2>&1 || rc=$?
[ "$rc" -eq 2 ] && [ ! -e bad ] || { cat bad.log >&2; fail "montecarlo, bad USVBENCH_DATA_DIR: exit $rc, or left bad/"; }

# An executable copied away from its data: the results are complete, and the
# figures' warning names the folders it looked in and USVBENCH_DATA_DIR.
mkdir lone
cp "$P/bin/usvbench" lone/
lone/usvbench montecarlo "$D/sweeps/paper_straight_mc.json" --runs 1 --out alone --threads 2 >alone.log 2>&1 ||
  { cat alone.log >&2; fail "montecarlo by a lone executable"; }
expect_file alone/runs.csv alone/summary.json alone/report.md
grep -q "figures not drawn: cannot find the usvbench data folder.*USVBENCH_DATA_DIR" alone.log ||
  fail "a lone executable's figures: $(cat alone.log)"
echo "prefix_test: OK ($(du -sk "$P" | cut -f1) KiB installed)"
