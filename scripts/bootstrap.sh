#!/usr/bin/env bash
# Installs everything usvbench needs on a fresh Debian 12 machine (all from
# Debian's archive). Safe to run again: it only installs what is missing.
set -euo pipefail
packages=(build-essential cmake libeigen3-dev nlohmann-json3-dev libnlopt-cxx-dev libbenchmark-dev
          libgtest-dev libcli11-dev python3-matplotlib python3-numpy
          clang-14 libfuzzer-14-dev libomp-14-dev)  # the last three: scripts/fuzz.sh
# Open MPI for usvbench-mpi (Monte Carlo and tuning over the ranks of an MPI job).
packages+=(libopenmpi-dev openmpi-bin)
# valgrind for scripts/instructions.sh (instructions per closed-loop derivative, callgrind).
packages+=(valgrind)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "bootstrap: all dependencies present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "bootstrap: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
