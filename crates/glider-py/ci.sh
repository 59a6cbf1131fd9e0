#!/usr/bin/env bash
# The Python package's CI step: a fresh virtual environment, the package installed by pip the
# way a user installs it (`pip install crates/glider-py`: maturin from the package index as the
# PEP 517 build backend, a release build), then pytest on crates/glider-py/tests.
#
# The Rust build reuses the workspace's target directory (CARGO_TARGET_DIR, default
# <workspace>/target), so a second run rebuilds nothing. The tests compare with the `glider`
# binary that `cargo test --workspace` builds (target/debug/glider), when it is there.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
python="${PYTHON:-python3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

"$python" --version
"$python" -m venv "$work/venv"
py="$work/venv/bin/python"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
export PIP_DISABLE_PIP_VERSION_CHECK=1
"$py" -m pip install --quiet "$here" pytest numpy pandas "dask[distributed]"
if [[ -z "${GLIDER_BIN:-}" ]]; then
    for bin in "$CARGO_TARGET_DIR/debug/glider" "$CARGO_TARGET_DIR/release/glider"; do
        if [[ -x "$bin" ]]; then
            export GLIDER_BIN="$bin"
            break
        fi
    done
fi
echo "glider binary for comparisons: ${GLIDER_BIN:-none (those tests use fixtures or are skipped)}"
cd "$here/tests"
"$py" -m pytest -q -p no:cacheprovider .
