#!/usr/bin/env bash
# Times one of the README's two set-up commands from a fresh clone of HEAD and writes what it
# measured as JSON (docs/performance/build_first.json and build_second.json are its output;
# docs/performance.md quotes them and tests/build_times_doc_test.cpp checks the quotes).
#
# usage: scripts/build_time.sh first|second OUT.json [REV]
#   REV  a commit to time instead of HEAD (its own README's command is run)
#
# The command is read from README.md (the indented line that starts with
# `bash scripts/bootstrap.sh`, the first or the second one) and run in a clone made with
# `git clone` of this repository's HEAD in a temporary folder, with ccache off. Each part
# between `&&` is timed on its own; the build's steps come from Ninja's log (.ninja_log:
# start and end of every compile or link step). The load average before and after is
# recorded: on a shared machine the wall times depend on it. The clone is removed at the end,
# also on failure or a signal.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
which="${1-}"
out="${2-}"
rev="${3-HEAD}"
case "$which" in
  first) index=0 ;;
  second) index=1 ;;
  *) echo "usage: scripts/build_time.sh first|second OUT.json [REV]" >&2; exit 2 ;;
esac
[ -n "$out" ] || { echo "usage: scripts/build_time.sh first|second OUT.json [REV]" >&2; exit 2; }
out_dir="$(cd "$(dirname "$out")" 2>/dev/null && pwd)" ||
  { echo "$(basename "$0"): the folder of $out does not exist" >&2; exit 2; }
out="$out_dir/$(basename "$out")"
[ ! -d "$out" ] || { echo "$(basename "$0"): $out is a folder; give a file name" >&2; exit 2; }
py=/usr/bin/python3

work="$(mktemp -d /tmp/usvbench_build_time.XXXXXX)"
trap 'rm -rf "$work"' EXIT
trap 'exit 130' INT TERM
git clone -q "$root" "$work/clone"
commit="$(git -C "$work/clone" rev-parse --verify --end-of-options "$rev^{commit}")" ||
  { echo "build_time.sh: $rev is not a commit of this repository" >&2; exit 2; }
git -C "$work/clone" checkout -q --detach "$commit"

mapfile -t commands < <(grep -E '^    bash scripts/bootstrap\.sh' "$work/clone/README.md" | sed 's/^    //')
[ "${#commands[@]}" -eq 2 ] || { echo "build_time.sh: README.md does not hold exactly two set-up commands" >&2; exit 1; }
command="${commands[$index]}"

# The parts of the command, split at ` && ` (none of them holds one inside).
parts="$work/parts.tsv"
: > "$parts"
load_before="$(cut -d' ' -f1 /proc/loadavg)"
rest="$command"
while [ -n "$rest" ]; do
  part="${rest%% && *}"
  if [ "$part" = "$rest" ]; then rest=""; else rest="${rest#* && }"; fi
  t0=$(date +%s%N)
  # A part is a fixed word list from README.md, run without a shell's expansion of user input.
  read -r -a words <<< "$part"
  (cd "$work/clone" && CCACHE_DISABLE=1 CI=true "${words[@]}" > "$work/part.log" 2>&1) || {
    echo "build_time.sh: \`$part\` failed; its last lines:" >&2
    tail -20 "$work/part.log" >&2
    exit 1
  }
  t1=$(date +%s%N)
  printf '%s\t%s\n' "$part" "$(( (t1 - t0) / 1000000 ))" >> "$parts"  # milliseconds
  # What the bootstrap installed: nothing on a machine that has the packages already.
  case "$part" in bash\ scripts/bootstrap.sh*) sed -n 's/^bootstrap: installing //p' "$work/part.log" > "$work/installed" ;; esac
done
load_after="$(cut -d' ' -f1 /proc/loadavg)"

"$py" - "$work/clone/build/.ninja_log" "$parts" "$out" "$which" "$command" "$commit" "$load_before" "$load_after" \
  "$work/installed" <<'PY'
import json, os, subprocess, sys
log, parts_file, out, which, command, commit, lb, la, installed_file = sys.argv[1:]
installed = open(installed_file).read().split() if os.path.exists(installed_file) else []
steps = {}
with open(log) as f:
    for line in f:
        if line.startswith("#"):
            continue
        start, end, _, target, _ = line.rstrip("\n").split("\t")
        steps[target] = (int(end) - int(start)) / 1000.0  # the last entry of a target counts
parts = []
with open(parts_file) as f:
    for line in f:
        text, ms = line.rstrip("\n").split("\t")
        parts.append({"command": text, "seconds": round(int(ms) / 1000.0, 1)})
gcc = subprocess.run(["g++", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
result = {
    "command": which,
    "readme_command": command,
    "commit": commit,
    "cores": os.cpu_count(),
    "compiler": gcc,
    "load_average_before": float(lb),
    "load_average_after": float(la),
    "bootstrap_installed": installed,
    "parts": parts,
    "total_seconds": round(sum(p["seconds"] for p in parts), 1),
    "build_steps": len(steps),
    "build_step_seconds_sum": round(sum(steps.values()), 1),
    "slowest_steps": [{"target": t, "seconds": s} for t, s in sorted(steps.items(), key=lambda kv: -kv[1])[:15]],
}
tmp = out + ".tmp"
with open(tmp, "w") as f:
    json.dump(result, f, indent=2)
    f.write("\n")
os.replace(tmp, out)
print(json.dumps({k: result[k] for k in ("total_seconds", "parts", "build_step_seconds_sum")}, indent=2))
PY
