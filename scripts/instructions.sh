#!/usr/bin/env bash
# Instructions per closed-loop derivative (plant + controller + observer, plus
# the RK4 vector updates amortised over its 4 stages), counted by valgrind's
# callgrind: the stable cost figure on a shared machine, where times are noisy.
# binn_ntsm.binn/ndob (closed-loop length 12, ndob with its own defaults)
# shows the cost of a length other than neso's 16 and 18.
#
# Method: `usvbench simulate` paper_straight (RK4, dt 1e-3) at two horizons,
# T1 and T2 (default 2 s and 4 s, output every 1 s so that file output adds
# almost nothing), under callgrind; the difference of total instructions (Ir)
# is divided by the derivatives in the extra horizon, 4 per RK4 step x
# (T2 - T1) / dt. Start-up, parsing and file writing cancel in the difference.
#
# usage: scripts/instructions.sh [BUILD_DIR] [T1] [T2] [KEY=VALUE ...]
#   BUILD_DIR  default build (a Release build: the counts depend on the compiler flags)
#   KEY=VALUE  --set overrides applied to every configuration, e.g. to count a
#              feature: current.type=constant current.speed=0.5 (each word one
#              override; no spaces inside a value)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
t1="${2:-2}"
t2="${3:-4}"
extra=("${@:4}")
dt="1e-3"
bin="$build/usvbench"
[ -x "$bin" ] || { echo "instructions.sh: no $bin (build first)" >&2; exit 1; }
command -v valgrind >/dev/null || { echo "instructions.sh: valgrind not installed (apt-get install -y valgrind)" >&2; exit 1; }
py=/usr/bin/python3

work="$(mktemp -d /tmp/usvbench_instr.XXXXXX)"
trap 'rm -rf "$work"' EXIT

base="$root/scenarios/paper_straight.json"
# ntsm with the paper's gains (a --set controller.type=ntsm would reset them to ntsm's defaults).
"$py" - "$base" "$work/ntsm.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["controller"]["type"] = "ntsm"
j["controller"]["derivatives"] = "exact"
json.dump(j, open(sys.argv[2], "w"))
PY

# label | scenario file | overrides (space-separated --set values)
configs=(
  "binn_ntsm.binn/neso|$base|"
  "binn_ntsm.filtered/neso|$base|controller.derivatives=filtered"
  "ntsm.exact/neso|$work/ntsm.json|"
  "smc/neso|$base|controller.type=smc"
  "binn_ntsm.binn/ndob|$base|observer.type=ndob"
)

total_ir() {  # scenario, horizon, overrides...
  local scen="$1" horizon="$2"; shift 2
  local sets=(--set "simulation.t_final=$horizon" --set "simulation.dt=$dt" --set simulation.integrator=rk4
              --set simulation.output_interval=1)
  for s in "$@" "${extra[@]}"; do sets+=(--set "$s"); done
  local out="$work/cg.$RANDOM.out"
  CI=1 valgrind --tool=callgrind --callgrind-out-file="$out" "$bin" simulate "$scen" --out "$work/run" "${sets[@]}" \
    >/dev/null 2>"$work/valgrind.log" || { cat "$work/valgrind.log" >&2; exit 1; }
  awk '/^(summary|totals):/ {print $2; exit}' "$out"
}

steps=$("$py" -c "print(round(($t2 - $t1) / $dt))")
derivs=$((4 * steps))
printf '# paper_straight, RK4 dt %s, Ir(%s s) vs Ir(%s s): %s extra steps, %s derivatives\n' "$dt" "$t1" "$t2" "$steps" "$derivs"
[ ${#extra[@]} -eq 0 ] || printf '# with --set %s\n' "${extra[*]}"
printf '| %-26s | %14s | %14s | %18s |\n' "controller/observer" "Ir ($t1 s)" "Ir ($t2 s)" "Ir per derivative"
printf '| %-26s | %14s | %14s | %18s |\n' "---" "---" "---" "---"
for c in "${configs[@]}"; do
  IFS='|' read -r label scen sets <<<"$c"
  # shellcheck disable=SC2086
  a=$(total_ir "$scen" "$t1" $sets)
  # shellcheck disable=SC2086
  b=$(total_ir "$scen" "$t2" $sets)
  per=$("$py" -c "print(f'{($b - $a) / $derivs:.0f}')")
  printf '| %-26s | %14s | %14s | %18s |\n' "$label" "$a" "$b" "$per"
done
