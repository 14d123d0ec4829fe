# Shared by the install tests (sourced): a private temporary folder removed on
# every exit path and on signals, a failure helper, and an install into a prefix.
set -euo pipefail

TMP=$(mktemp -d "${TMPDIR:-/tmp}/usvbench-install-test.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# install_prefix BUILD_DIR PREFIX: cmake --install, quiet unless it fails.
install_prefix() {
  if ! cmake --install "$1" --prefix "$2" >"$TMP/install.log" 2>&1; then
    cat "$TMP/install.log" >&2
    fail "cmake --install $1 --prefix $2"
  fi
}

# expect_file PATH...: every path exists and is not empty.
expect_file() {
  for f in "$@"; do [ -s "$f" ] || fail "missing or empty: $f"; done
}

# run_without_trees SCRIPT TREE...: runs `bash SCRIPT` in the current folder.
# Where a private mount namespace is allowed (root, CAP_SYS_ADMIN), every TREE
# is covered by an empty file system for it, so nothing of the trees can be
# read; otherwise the trees stay visible, and it says so. Fails on a non-zero exit.
run_without_trees() {
  local script=$1 rc=0 hide
  shift
  # Deeper path first: covering a tree also hides a tree inside it.
  mapfile -t hide < <(printf '%s\n' "$@" | awk '{print length, $0}' | sort -rn | cut -d' ' -f2-)
  if unshare -m --propagation private sh -c 'mount -t tmpfs tmpfs "$1"' _ "$PWD" 2>/dev/null; then
    unshare -m --propagation private bash -c 'for d in "${@:2}"; do mount -t tmpfs tmpfs "$d" || exit 10; done
      exec bash "$1"' _ "$script" "${hide[@]}" || rc=$?
    [ "$rc" -eq 0 ] || fail "$script with ${hide[*]} hidden: exit $rc"
    echo "$(basename "$0"): ran $(basename "$script") with ${hide[*]} hidden"
  else
    echo "$(basename "$0"): no private mount namespace here; ${hide[*]} stay visible"
    bash "$script" || rc=$?
    [ "$rc" -eq 0 ] || fail "$script: exit $rc"
  fi
}
