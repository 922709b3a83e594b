#!/usr/bin/env bash
# The project's test command (README): sets up what the tests need on a fresh machine, then
# runs the whole suite in release mode (a debug build of the later neural stages is ~50×
# slower). Needs: a Rust toolchain and access to crates.io.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo build --release --locked --all-targets
cargo test --release --locked "$@"
