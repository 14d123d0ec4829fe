#!/usr/bin/env bash
# Interleaved A/B timing of one `usvbench bench` benchmark: runs A and B
# alternately N times each (A first on odd rounds, B first on even ones, so
# that a slow phase of a shared machine hits both alike) and prints each run's
# CPU time, then the median of each and the ratio B/A, with the load average
# before and after.
#
# usage: scripts/ab_time.sh A_USVBENCH B_USVBENCH [N] [FILTER]
#   N       runs of each (default 15)
#   FILTER  a `usvbench bench --filter` regex matching one benchmark
#           (default '^run/paper_straight/rk4$')
set -euo pipefail

a="${1:?usage: ab_time.sh A_USVBENCH B_USVBENCH [N] [FILTER]}"
b="${2:?usage: ab_time.sh A_USVBENCH B_USVBENCH [N] [FILTER]}"
n="${3:-15}"
filter="${4:-^run/paper_straight/rk4\$}"
for bin in "$a" "$b"; do [ -x "$bin" ] || { echo "ab_time.sh: $bin is not executable" >&2; exit 2; }; done

work="$(mktemp -d /tmp/usvbench_ab.XXXXXX)"
trap 'rm -rf "$work"' EXIT INT TERM

one() {  # binary, label: appends the benchmark's CPU ns to $work/label
  rm -rf "$work/out"
  "$1" bench --out "$work/out" --filter "$filter" --no-figures >/dev/null 2>"$work/err" ||
    { cat "$work/err" >&2; exit 1; }
  awk -F, 'NR == 2 {print $6}' "$work/out/timing.csv" >>"$work/$2"
}

echo "# load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((i = 1; i <= n; ++i)); do
  if ((i % 2)); then one "$a" A; one "$b" B; else one "$b" B; one "$a" A; fi
done
echo "# load after:  $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$work/A" "$work/B" <<'PY'
import statistics, sys
a = [float(v) / 1e6 for v in open(sys.argv[1])]
b = [float(v) / 1e6 for v in open(sys.argv[2])]
print("A ms:", " ".join(f"{v:.1f}" for v in a))
print("B ms:", " ".join(f"{v:.1f}" for v in b))
ma, mb = statistics.median(a), statistics.median(b)
print(f"median A {ma:.2f} ms, B {mb:.2f} ms, B/A {mb / ma:.3f} ({len(a)} runs each)")
PY
