#!/bin/bash
# Builds tests/install/consumer, a project of its own, against a temporary
# prefix alone (find_package(usvbench) + usvbench::usvbench), runs it, and
# compares its in-memory metrics with the installed `usvbench simulate` byte for
# byte (but the wall-clock times). The version file must accept 0.1 and refuse 1.0 (SameMajorVersion).
# usage: consumer_test.sh SOURCE_DIR BUILD_DIR [CMAKE_ARG...]  (the args go to the consumer's configure)
. "$(dirname "$0")/common.sh"
SRC=$(realpath "$1")
BUILD=$(realpath "$2")
shift 2

P=$TMP/prefix
install_prefix "$BUILD" "$P"
configure() {  # configure BINARY_DIR LOG [ARG...]
  local bin=$1 log=$2
  shift 2
  cmake -S "$SRC/tests/install/consumer" -B "$bin" -DCMAKE_PREFIX_PATH="$P" "$@" >"$log" 2>&1
}

if configure "$TMP/v1" "$TMP/v1.log" -DUSV_REQUIRE_VERSION=1.0 "$@"; then
  fail "find_package(usvbench 1.0) accepted the 0.x package"
fi
grep -q "compatible with requested version \"1.0\"" "$TMP/v1.log" || { cat "$TMP/v1.log" >&2; fail "1.0 refused for another reason"; }

configure "$TMP/c" "$TMP/c.log" "$@" || { cat "$TMP/c.log" >&2; fail "configure the consumer"; }
# Every path the consumer compiles and links with is the prefix's or the system's.
! grep -rq -F "$SRC/core" "$TMP/c/CMakeCache.txt" "$TMP/c/CMakeFiles" || fail "the consumer sees the source tree"
cmake --build "$TMP/c" -j2 >"$TMP/build.log" 2>&1 || { cat "$TMP/build.log" >&2; fail "build the consumer"; }

mkdir "$TMP/work"
cd "$TMP/work"
"$TMP/c/consumer" run paper_straight 3 >consumer.json || fail "consumer run"
"$P/bin/usvbench" simulate "$P/share/usvbench/scenarios/paper_straight.json" --set simulation.t_final=3 \
  --out sim >sim.log 2>&1 || { cat sim.log >&2; fail "usvbench simulate"; }
expect_file consumer.json
# Every metric byte for byte, but the wall-clock times.
grep -v '"wall_seconds' consumer.json >consumer.cmp
grep -v '"wall_seconds' sim/metrics.json >sim.cmp
[ "$(wc -l <sim.cmp)" -ge 30 ] || fail "sim/metrics.json has too few lines: $(cat sim/metrics.json)"
cmp consumer.cmp sim.cmp || fail "the consumer's metrics differ from usvbench simulate's metrics.json"

# A program outside the prefix finds the data through USVBENCH_DATA_DIR.
got=$(USVBENCH_DATA_DIR="$P/share/usvbench" "$TMP/c/consumer" data-dir)
[ "$got" = "$(realpath "$P/share/usvbench")" ] || fail "data_dir() is '$got'"
rc=0
"$TMP/c/consumer" data-dir >none.log 2>&1 || rc=$?
[ "$rc" -ne 0 ] && grep -q "USVBENCH_DATA_DIR" none.log || fail "no data folder: exit $rc, $(cat none.log)"
echo "consumer_test: OK"
