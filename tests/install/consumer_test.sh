#!/bin/bash
# Builds tests/install/consumer, a project of its own, against a temporary
# prefix alone (find_package(usvbench) + usvbench::usvbench), runs it, and
# compares its in-memory metrics with the installed `usvbench simulate` byte for
# byte (but the wall-clock times). The consumer is copied out of the tree and
# configured, built and run with the source and build trees hidden where that
# is allowed (run_without_trees, common.sh). The version file must accept 0.1
# and refuse 1.0 (SameMajorVersion).
# usage: consumer_test.sh SOURCE_DIR BUILD_DIR [CMAKE_ARG...]  (the args go to the consumer's configure)
. "$(dirname "$0")/common.sh"
SRC=$(realpath "$1")
BUILD=$(realpath "$2")
shift 2

P=$TMP/prefix
install_prefix "$BUILD" "$P"
cp -r "$SRC/tests/install/consumer" "$TMP/consumer"
cargs=(-DCMAKE_PREFIX_PATH="$P" "$@")
args=$(printf ' %q' "${cargs[@]}")  # the same, quoted for runs.sh

if cmake -S "$TMP/consumer" -B "$TMP/v1" "${cargs[@]}" -DUSV_REQUIRE_VERSION=1.0 >"$TMP/v1.log" 2>&1; then
  fail "find_package(usvbench 1.0) accepted the 0.x package"
fi
grep -q "compatible with requested version \"1.0\"" "$TMP/v1.log" || { cat "$TMP/v1.log" >&2; fail "1.0 refused for another reason"; }

mkdir "$TMP/work"
cd "$TMP/work"
cat >runs.sh <<EOF
cmake -S "$TMP/consumer" -B "$TMP/c" $args >configure.log 2>&1 || { cat configure.log; exit 11; }
cmake --build "$TMP/c" -j2 >build.log 2>&1 || { cat build.log; exit 12; }
"$TMP/c/consumer" run paper_straight 3 >consumer.json || exit 13
"$P/bin/usvbench" simulate "$P/share/usvbench/scenarios/paper_straight.json" --set simulation.t_final=3 \\
  --out sim >sim.log 2>&1 || { cat sim.log; exit 14; }
# A program outside the prefix finds the data through USVBENCH_DATA_DIR, and
# without it fails naming the variable.
USVBENCH_DATA_DIR="$P/share/usvbench" "$TMP/c/consumer" data-dir >data_dir.txt || exit 15
rc=0
"$TMP/c/consumer" data-dir >none.log 2>&1 || rc=\$?
[ "\$rc" -ne 0 ] && grep -q USVBENCH_DATA_DIR none.log || { echo "no data folder: exit \$rc"; cat none.log; exit 16; }
EOF
run_without_trees runs.sh "$SRC" "$BUILD"

# Every path the consumer compiled and linked with is the prefix's or the system's.
! grep -rq -F "$SRC/" "$TMP/c/CMakeCache.txt" "$TMP/c/CMakeFiles" || fail "the consumer saw the source tree"
# Every metric byte for byte, but the wall-clock times.
grep -v '"wall_seconds' consumer.json >consumer.cmp
grep -v '"wall_seconds' sim/metrics.json >sim.cmp
[ "$(wc -l <sim.cmp)" -ge 30 ] || fail "sim/metrics.json has too few lines: $(cat sim/metrics.json)"
cmp consumer.cmp sim.cmp || fail "the consumer's metrics differ from usvbench simulate's metrics.json"
[ "$(cat data_dir.txt)" = "$(realpath "$P/share/usvbench")" ] || fail "data_dir() is '$(cat data_dir.txt)'"
echo "consumer_test: OK"
