#!/usr/bin/env bash
# The whole test suite (README's test command): the Rust tests, then what notebook users rely
# on (ci/python.sh: pinned environment, both notebooks executed, pytest) and the sharded run
# on a real Slurm (ci/slurm.sh: installs and starts Slurm and munge for localhost); Spark as a
# reader of the results (ci/spark.sh: pyspark in its own environment, the machine's Java).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test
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
