#!/usr/bin/env bash
# Instructions per call of each hot-path kernel (core/kernels/) and of the
# libm form it replaces, counted by callgrind: scripts/kernel_instructions.cpp
# calls each form through one noinline function over inputs in the ranges of
# a paper run; the count is Ir(2N calls) - Ir(N calls), over N, and the empty
# form's count is the call overhead to subtract. Compiled with the Release
# flags that matter (-O3 -fno-math-errno).
#
# usage: scripts/kernel_instructions.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
command -v valgrind >/dev/null || { echo "kernel_instructions.sh: valgrind not installed (apt-get install -y valgrind)" >&2; exit 1; }
work="$(mktemp -d /tmp/usvbench_kernels.XXXXXX)"
trap 'rm -rf "$work"' EXIT
g++ -O3 -std=c++17 -fno-math-errno -I"$root" "$root/scripts/kernel_instructions.cpp" -o "$work/k"
ir() {  # mode, calls
  valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$work/k" 200000 "$1" "$2" >/dev/null 2>"$work/vg.log" ||
    { cat "$work/vg.log" >&2; exit 1; }
  awk '/^(summary|totals):/ {print $2; exit}' "$work/cg.out"
}
printf '| %-18s | %14s |\n' "form" "Ir per call"
printf '| %-18s | %14s |\n' "---" "---"
for m in empty fast_sincos libm_sincos cbrt_positive2 std_cbrt2 sig_pair_5_3_two sig_pair_5_3_x2 power_sig_pair_x2 std_pow_x2; do
  a=$(ir "$m" 100000)
  b=$(ir "$m" 200000)
  printf '| %-18s | %14s |\n' "$m" "$(( (b - a) / 100000 ))"
done
