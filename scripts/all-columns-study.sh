#!/usr/bin/env bash
# all_columns_study OUT: writes to OUT studies/bench_1m.toml with `columns = "all"` (and its
# aircraft file by absolute path, so that OUT may lie anywhere). Sourced by scripts/bench.sh and
# scripts/pgo-build.sh from the repository's root.
all_columns_study() {
    sed -e 's/^name = "bench_1m"/name = "bench_1m_all"\ncolumns = "all"/' \
        -e 's#^aircraft = "aircraft/#aircraft = "'"$PWD"'/studies/aircraft/#' studies/bench_1m.toml >"$1"
    grep -q '^columns = "all"' "$1" || { echo "could not derive the all-columns study $1 from studies/bench_1m.toml" >&2; return 1; }
}
