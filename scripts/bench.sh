#!/usr/bin/env bash
# The end-to-end throughput benchmark (README, Performance): studies/bench_1m.toml, 1,000,000
# cases, all analyses, on all cores, once with the default columns and once with every column
# (the same study with `columns = "all"`); the median wall time, cases/s and peak RSS of RUNS
# runs each, and the size written. The time of writing the same tables alone is measured by
# `cargo bench --bench case -- write_rows`.
#
# Usage: scripts/bench.sh [BINARY] [RUNS]
#   BINARY  default target/release/stabsweep (built when missing); target/pgo/stabsweep is the
#           profile-guided build of scripts/pgo-build.sh
#   RUNS    runs of each column set, default 5
set -euo pipefail
cd "$(dirname "$0")/.."
target=${CARGO_TARGET_DIR:-target}
bin=${1:-$target/release/stabsweep}
runs=${2:-5}
[[ $runs =~ ^[1-9][0-9]*$ ]] || { echo "bench: RUNS must be a whole number ≥ 1, not '$runs'" >&2; exit 2; }
if [[ ! -x $bin ]]; then
    if [[ $# -ge 1 ]]; then
        echo "bench: $bin is not an executable file" >&2
        exit 2
    fi
    cargo build --release --bin stabsweep
fi
[[ -x /usr/bin/time ]] || { echo "bench: needs GNU time for the peak RSS (Debian: apt-get install time)" >&2; exit 2; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source scripts/all-columns-study.sh
all_columns_study "$tmp/bench_1m_all.toml"

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

if [[ $runs == 1 ]]; then what="1 run each"; else what="$runs runs each, medians"; fi
echo "binary: $bin ($(nproc) cores), $what"
printf '%-16s %9s %12s %14s %12s\n' "columns" "wall [s]" "cases/s" "peak RSS [MiB]" "output [MB]"
for set in default all; do
    study=studies/bench_1m.toml
    [[ $set == all ]] && study=$tmp/bench_1m_all.toml
    : >"$tmp/walls"
    : >"$tmp/rss"
    for _ in $(seq "$runs"); do
        /usr/bin/time -f '%e %M' -o "$tmp/time" "$bin" run "$study" --quiet --no-summary --force --out "$tmp/out" >/dev/null
        read -r wall rss_kib <"$tmp/time"
        echo "$wall" >>"$tmp/walls"
        echo "$rss_kib" >>"$tmp/rss"
    done
    wall=$(median <"$tmp/walls")
    rss=$(median <"$tmp/rss")
    size=$(du -sb "$tmp/out" | cut -f1)
    awk -v s="$set" -v w="$wall" -v r="$rss" -v b="$size" \
        'BEGIN { printf "%-16s %9.2f %12.0f %14.1f %12.1f\n", s, w, 1e6 / w, r / 1024, b / 1e6 }'
done
