#!/usr/bin/env bash
# The full suite beyond `cargo test` (CI runs it after `cargo test`; README, Testing): it needs
# root and installs packages. It does not run the Rust tests. It builds what `cargo test`
# builds, without running it (`cargo test --no-run`: the debug binary among it, with the
# tests' features; after `cargo test` nothing is compiled), then runs that binary through
# the benchmark scripts once, checks that the other scripts parse, and runs what notebook
# users rely on (ci/python.sh: pinned environment, both notebooks executed, pytest), Spark as
# a reader of the results (ci/spark.sh: pyspark in its own environment, the machine's Java)
# and the sharded run on a real Slurm (ci/slurm.sh: installs and starts Slurm and munge for
# localhost).
#
# Not `cargo build`: the dev-dependencies turn on features of shared crates (divan adds
# clap's `env` and `wrap_help`), so a plain `cargo build` after `cargo test` would compile
# clap and stabsweep again, and the next `cargo test` once more.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --no-run
BIN="${CARGO_TARGET_DIR:-target}/debug/stabsweep"
# The documented benchmark command works (one run of each column set, 30 s; a debug build's
# timings mean nothing), so does the comparison of builds (on a small study), and the
# profile-guided build script parses.
bash scripts/bench.sh "$BIN" 1
bash scripts/compare.sh -n 1 -s studies/tail_sizing.toml "$BIN" "$BIN"
for script in scripts/pgo-build.sh scripts/pgo-rustc scripts/all-columns-study.sh scripts/compare.sh; do bash -n "$script"; done
STABSWEEP_BIN="$BIN" bash ci/python.sh
STABSWEEP_BIN="$BIN" bash ci/spark.sh
STABSWEEP_BIN="$BIN" bash ci/slurm.sh
