#!/usr/bin/env bash
# Installs what usvbench needs on a fresh Debian 12 machine (all from Debian's
# archive). Safe to run again: it only installs what is missing.
#
#   bash scripts/bootstrap.sh          what `usvbench` itself needs: compiler, CMake, the
#                                      libraries of the usvbench target, matplotlib for figures
#   bash scripts/bootstrap.sh --test   also the test suite's extras: fuzzing (clang, libFuzzer),
#                                      Open MPI (usvbench-mpi and its tests), valgrind
#                                      (instruction counts)
set -euo pipefail

# The usvbench target and its figures. libbenchmark-dev and libgtest-dev are small and
# configure asks for them by default (`usvbench bench`, the test targets).
packages=(build-essential cmake ninja-build libeigen3-dev nlohmann-json3-dev libnlopt-cxx-dev libcli11-dev
          libbenchmark-dev libgtest-dev python3-matplotlib python3-numpy)

# With --test: one line per purpose; add a package to the line it serves.
test_packages=(
  clang-14 libfuzzer-14-dev libomp-14-dev  # scripts/fuzz.sh: the libFuzzer harnesses of fuzz/
  libopenmpi-dev openmpi-bin               # usvbench-mpi and the MPI tests under mpirun
  valgrind                                 # callgrind: scripts/instructions.sh, claim C10 of `usvbench bench`
  file                                     # cpack -G DEB (tests/install/deb_test.sh): CPack reads the binaries' type
  pybind11-dev python3-pybind11 python3-dev python3-pytest python3-numpy python3-pandas  # the Python module (python/), its tests
)

usage() { echo "usage: bash scripts/bootstrap.sh [--test]" >&2; exit 2; }
case "${1-}" in
  "") ;;
  --test) packages+=("${test_packages[@]}") ;;
  *) usage ;;
esac
[ $# -le 1 ] || usage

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
