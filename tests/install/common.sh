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
