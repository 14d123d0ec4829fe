#!/bin/bash
# cpack -G DEB, then unpacks the packages into a temporary root (dpkg-deb -x)
# and runs ROOT/usr/bin/usvbench reproduce from there (and, when the Python
# module is built, imports it from ROOT/usr/lib/python3/dist-packages and
# compares its simulate with the package's CLI bit for bit), with the source and
# build trees hidden where that is allowed (run_without_trees, common.sh). Every shared library the
# executables load must come from a package in their Depends.
# usage: deb_test.sh SOURCE_DIR BUILD_DIR
. "$(dirname "$0")/common.sh"
SRC=$(realpath "$1")
BUILD=$(realpath "$2")

(cd "$TMP" && cpack --config "$BUILD/CPackConfig.cmake" -G DEB -B "$TMP/pkg") >"$TMP/cpack.log" 2>&1 ||
  { cat "$TMP/cpack.log" >&2; fail "cpack -G DEB"; }
debs=("$TMP"/pkg/usvbench_*.deb)
[ -f "${debs[0]}" ] || fail "no usvbench_*.deb in $TMP/pkg: $(ls "$TMP/pkg")"
expect_file "$TMP"/pkg/usvbench-dev_*.deb
ROOT=$TMP/root
for d in "$TMP"/pkg/*.deb; do dpkg-deb -x "$d" "$ROOT"; done
expect_file "$ROOT/usr/bin/usvbench" "$ROOT/usr/share/usvbench/scenarios/paper_straight.json" \
  "$ROOT/usr/lib/libusvbench.a" "$ROOT/usr/lib/cmake/usvbench/usvbenchConfig.cmake"

# needed_packages BINARY: the Debian packages of its NEEDED libraries.
needed_packages() {
  local lib path
  for lib in $(readelf -d "$1" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    path=$(ldconfig -p | awk -v l="$lib" '$1 == l && /x86-64/ {print $NF; exit}')
    [ -n "$path" ] || fail "$1 needs $lib, which ldconfig does not know"
    dpkg -S "$(realpath "$path")" 2>/dev/null | head -1 | cut -d: -f1 ||
      dpkg -S "$path" | head -1 | cut -d: -f1
  done
}
check_depends() {  # check_depends DEB BINARY
  local depends
  depends=$(dpkg-deb -f "$1" Depends)
  for pkg in $(needed_packages "$2"); do
    echo "$depends" | tr ',' '\n' | sed 's/ *(.*//; s/^ *//' | grep -qx "$pkg" ||
      fail "$(basename "$1"): $2 needs a library of $pkg, not in Depends: $depends"
  done
}
check_depends "${debs[0]}" "$ROOT/usr/bin/usvbench"
if [ -x "$BUILD/usvbench-mpi" ]; then
  mpideb=("$TMP"/pkg/usvbench-mpi_*.deb)
  [ -f "${mpideb[0]}" ] || fail "usvbench-mpi is built but not packaged"
  check_depends "${mpideb[0]}" "$ROOT/usr/bin/usvbench-mpi"
fi

PYDIR=$ROOT/usr/lib/python3/dist-packages
HAVE_PY=0
if ls "$BUILD"/python/usvbench/_usvbench*.so >/dev/null 2>&1; then
  HAVE_PY=1
  pydeb=("$TMP"/pkg/python3-usvbench_*.deb)
  [ -f "${pydeb[0]}" ] || fail "the Python module is built but not packaged: $(ls "$TMP/pkg")"
  expect_file "$PYDIR/usvbench/__init__.py" "$PYDIR/usvbench/_tables.py"
  ls "$PYDIR"/usvbench/_usvbench*.so >/dev/null 2>&1 || fail "no _usvbench*.so in $PYDIR/usvbench"
  check_depends "${pydeb[0]}" "$(ls "$PYDIR"/usvbench/_usvbench*.so | head -1)"
fi

mkdir "$TMP/work"
cd "$TMP/work"
cat >runs.sh <<EOF
"$ROOT/usr/bin/usvbench" reproduce --out rep --no-figures --t-final 2 --threads 2 >rep.log 2>&1 || { cat rep.log; exit 11; }
if [ $HAVE_PY = 1 ]; then
  "$ROOT/usr/bin/usvbench" simulate "$ROOT/usr/share/usvbench/scenarios/paper_straight.json" \\
    --set simulation.t_final=3 --out cli >cli.log 2>&1 || { cat cli.log; exit 12; }
  env -u USVBENCH_DATA_DIR PYTHONPATH="$PYDIR" /usr/bin/python3 -c '
import json, usvbench
print(usvbench.__file__)
r = usvbench.simulate(usvbench.data_path("scenarios/paper_straight.json"), set={"simulation.t_final": 3})
json.dump(r.metrics, open("py_metrics.json", "w"))' >py.log 2>&1 || { cat py.log; exit 13; }
fi
EOF
run_without_trees runs.sh "$SRC" "$BUILD"
expect_file rep/claims.json rep/runs/straight/binn_ntsm/metrics.json
if [ $HAVE_PY = 1 ]; then
  grep -qx "$PYDIR/usvbench/__init__.py" py.log || fail "usvbench was not imported from $PYDIR: $(cat py.log)"
  /usr/bin/python3 - cli/metrics.json py_metrics.json <<'PY' || fail "the packaged module's metrics differ from the packaged CLI's"
import json, sys
cli, py = (json.load(open(p)) for p in sys.argv[1:3])
for m in (cli, py):
    for k in ("wall_seconds", "wall_seconds_per_simulated_second"):
        m.pop(k)
# Shortest round-trip text of every float on both sides: equal text is equal bits.
sys.exit(0 if json.dumps(cli, sort_keys=True) == json.dumps(py, sort_keys=True) else 1)
PY
  echo "deb_test: the packaged Python module gives the packaged CLI's metrics"
fi
echo "deb_test: OK; packages (KiB): $(cd "$TMP/pkg" && du -k ./*.deb | sed 's|\./||' | tr '\t\n' '  ')"
