#!/usr/bin/env bash
# The project's test command (README): sets up what the tests need on a fresh machine, then
# checks formatting and clippy, then runs the whole suite in release mode (a debug build of
# the later neural stages is ~50x slower). Needs: a Rust toolchain, Python 3 with venv, and
# access to crates.io and PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."

# usd-core validates our USD output (tools/validate_usd.py); it ships no usdchecker binary.
USD_CORE_VERSION=26.11
if ! .venv/bin/python -c "import pxr.UsdSkel" 2>/dev/null; then
  python3 -m venv .venv
  .venv/bin/pip install --quiet --disable-pip-version-check "usd-core==${USD_CORE_VERSION}"
fi
export CHOREO_PYTHON="$PWD/.venv/bin/python"

# Headless Chromium renders the HTML preview in tests (Debian's package; as root, or via sudo).
if ! command -v chromium >/dev/null; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq && $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi
export CHOREO_CHROMIUM="$(command -v chromium)"

# Formatting and lints first: they fail in seconds, and clippy also type-checks `lab/`, which
# nothing else builds.
cargo fmt --all --check
cargo clippy --release --locked --workspace --all-targets -- -D warnings
cargo build --release --locked --all-targets
cargo test --release --locked "$@"
