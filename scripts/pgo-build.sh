#!/usr/bin/env bash
# Profile-guided release build of stabsweep → target/pgo/stabsweep (docs/performance.md).
#
# 1. stabsweep's own crates are built instrumented (the dependencies are not rebuilt: see
#    scripts/pgo-rustc), 2. the instrumented binary runs shipped studies (bench_1m with the
#    default and with all columns, and the three small studies with their summaries), 3. their
#    counts are merged by LLVM's llvm-profdata (rustup's llvm-tools, added when missing), and
#    4. stabsweep is built again, optimised with them. The results are the same bit for bit
#    (the compiler lays out and inlines the code differently, the arithmetic is the same);
#    the time a case takes is shorter. About 5 minutes with a warm release build, plus the
#    release build itself (20 minutes on two cores) on a fresh machine.
#
# Afterwards stabsweep's artefacts in target/release are removed, so that the next
# `cargo build --release` builds the ordinary binary again.
#
# Usage: scripts/pgo-build.sh [--native]
#   --native  also compile stabsweep's own code for this machine's processor (-C target-cpu=native:
#             AVX2 and FMA instructions where it has them; Rust does not fuse a·b + c on its own,
#             so the results stay the same). The binary then runs only on processors like this one.
set -euo pipefail
native=
case ${1:-} in
    "") ;;
    --native) native="-Ctarget-cpu=native" ;;
    *)
        echo "usage: scripts/pgo-build.sh [--native]" >&2
        exit 2
        ;;
esac
cd "$(dirname "$0")/.."
target=${CARGO_TARGET_DIR:-target}
mkdir -p "$target/pgo"
out=$(cd "$target/pgo" && pwd)

find_profdata() {
    find "$(rustc --print sysroot)/lib/rustlib" -name llvm-profdata -type f 2>/dev/null | head -n 1
}
profdata=$(find_profdata)
if [[ -z $profdata ]]; then
    echo "pgo-build: adding rustup's llvm-tools (for llvm-profdata)" >&2
    rustup component add llvm-tools
    profdata=$(find_profdata)
fi
[[ -n $profdata ]] || { echo "pgo-build: llvm-profdata not found after 'rustup component add llvm-tools'" >&2; exit 1; }

[[ -z ${RUSTC_WRAPPER:-} ]] || echo "pgo-build: RUSTC_WRAPPER=$RUSTC_WRAPPER is replaced for this build" >&2
export RUSTC_WRAPPER=$PWD/scripts/pgo-rustc
# Never leave an instrumented (or half-built) stabsweep in target/release.
trap 'cargo clean --release -p stabsweep --quiet' EXIT

echo "pgo-build: 1/4 instrumented build" >&2
rm -rf "$out/profiles" "$out/training"
cargo clean --release -p stabsweep --quiet
STABSWEEP_PGO_FLAGS="-Cprofile-generate=$out/profiles $native" cargo build --release --bin stabsweep
bin=$target/release/stabsweep

echo "pgo-build: 2/4 training runs" >&2
mkdir -p "$out/training"
all_columns=$out/training/bench_1m_all.toml
source scripts/all-columns-study.sh
all_columns_study "$all_columns"
"$bin" run studies/bench_1m.toml --quiet --no-summary --out "$out/training/bench_1m"
"$bin" run "$all_columns" --quiet --no-summary --shard 0/4 --out "$out/training/bench_1m_all"
for study in tail_sizing lateral_map envelope; do
    "$bin" run "studies/$study.toml" --quiet --out "$out/training/$study" >/dev/null
done
rm -rf "$out/training"

echo "pgo-build: 3/4 merging the profiles" >&2
"$profdata" merge -o "$out/stabsweep.profdata" "$out/profiles"
rm -rf "$out/profiles"

echo "pgo-build: 4/4 optimised build" >&2
cargo clean --release -p stabsweep --quiet
STABSWEEP_PGO_FLAGS="-Cprofile-use=$out/stabsweep.profdata $native" cargo build --release --bin stabsweep
cp "$bin" "$out/stabsweep.tmp"
mv "$out/stabsweep.tmp" "$out/stabsweep"
echo "pgo-build: $out/stabsweep" >&2
