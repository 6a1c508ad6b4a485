#!/usr/bin/env bash
# The end-to-end throughput benchmark (docs/performance.md): studies/bench_1m.toml, 1,000,000
# cases, all analyses, on all cores, once with the default columns and once with every column
# (the same study with `columns = "all"`); the median wall time, cases/s and peak RSS of RUNS
# runs each, and the size written. Then the write alone, two ways:
#   in run       the share of the workers' time spent writing the part files (encoding,
#                compression, writes), from the runs' manifest.json (`write_seconds` of
#                `compute_seconds`), and the end-to-end time as a multiple of that share;
#   write alone  the wall time of writing the same table alone, median of RUNS runs with
#                `--time-write` (every case analysed into memory first, then the part files
#                written from it), and the end-to-end wall time as a multiple of it. On this
#                virtual machine the write alone is slower than the same write in a run: the
#                held table takes the memory pages the page cache would reuse, and the files'
#                pages come new from the host (docs/performance.md).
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
printf '%-8s %8s %9s %10s %9s %12s %11s %11s %10s\n' "columns" "wall [s]" "cases/s" "peak [MiB]" "output MB" "write in run" "e2e ÷ that" "write alone" "e2e ÷ that"
for set in default all; do
    study=studies/bench_1m.toml
    [[ $set == all ]] && study=$tmp/bench_1m_all.toml
    : >"$tmp/walls"
    : >"$tmp/rss"
    : >"$tmp/shares"
    : >"$tmp/writes"
    for _ in $(seq "$runs"); do
        # The last run's output is removed outside the timed run (a run into a new folder
        # deletes nothing; removing every column's 685 MB took 0.05–0.1 s).
        rm -rf "$tmp/out"
        /usr/bin/time -f '%e %M' -o "$tmp/time" "$bin" run "$study" --quiet --no-summary --force --out "$tmp/out" >/dev/null
        read -r wall rss_kib <"$tmp/time"
        echo "$wall" >>"$tmp/walls"
        echo "$rss_kib" >>"$tmp/rss"
        # manifest.json is pretty-printed, one key a line.
        awk -F': *' '/"compute_seconds"/ { c = $2 + 0 } /"write_seconds"/ { w = $2 + 0 }
            END { if (c > 0) print w / c }' "$tmp/out/manifest.json" >>"$tmp/shares"
    done
    size=$(du -sb "$tmp/out" | cut -f1)
    for _ in $(seq "$runs"); do
        rm -rf "$tmp/out"
        "$bin" run "$study" --quiet --no-summary --force --time-write --out "$tmp/out" >"$tmp/said"
        sed -n 's/^write alone: \([0-9.]*\) s.*/\1/p' "$tmp/said" >>"$tmp/writes"
    done
    [[ -s $tmp/writes ]] || { echo "bench: no 'write alone' line from $bin run --time-write" >&2; exit 1; }
    wall=$(median <"$tmp/walls")
    rss=$(median <"$tmp/rss")
    share=$(median <"$tmp/shares")
    write=$(median <"$tmp/writes")
    awk -v s="$set" -v w="$wall" -v r="$rss" -v b="$size" -v f="$share" -v x="$write" \
        'BEGIN { printf "%-8s %8.2f %9.0f %10.1f %9.1f %11.1f%% %10.2fx %9.2f s %9.2fx\n", s, w, 1e6 / w, r / 1024, b / 1e6, 100 * f, 1 / f, x, w / x }'
done
