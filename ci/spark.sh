#!/usr/bin/env bash
# Spark's side of CI: that Spark reads a hive-partitioned result folder as it is (every row,
# the counts by status of the manifest, the partition column typed from the folder names, the
# columns' types) and skips row groups by the float columns' statistics (a filter on the CG
# position scans half the rows). pyspark in its own environment (688 MB, outside the clone,
# reused while ci/requirements-spark.txt is unchanged); the machine's Java.
#
#   STABSWEEP_BIN          the stabsweep binary (default: ${CARGO_TARGET_DIR:-target}/debug/stabsweep)
#   STABSWEEP_SPARK_VENV   the environment (default: ~/.cache/stabsweep-spark-venv)
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
VENV=${STABSWEEP_SPARK_VENV:-$HOME/.cache/stabsweep-spark-venv}
REQ=$ROOT/ci/requirements-spark.txt
fail() { echo "FAIL: spark: $*"; exit 1; }
t0=$SECONDS

if ! command -v java >/dev/null; then
    echo "spark: no java; installing a JRE"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends openjdk-17-jre-headless >/dev/null \
        || fail "cannot install openjdk-17-jre-headless (Spark needs Java 17)"
fi
source ci/venv.sh
pinned_venv "$VENV" "$REQ"
"$VENV/bin/python" -c 'import pyspark' || fail "the environment $VENV lacks pyspark"
echo "spark: environment ready after $((SECONDS - t0)) s ($(java -version 2>&1 | head -1))"

BIN=${STABSWEEP_BIN:-${CARGO_TARGET_DIR:-$ROOT/target}/debug/stabsweep}
case $BIN in /*) ;; *) BIN=$ROOT/$BIN ;; esac
[ -x "$BIN" ] || fail "no binary at $BIN"
WORK=$(mktemp -d /tmp/stabsweep-spark.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
# 8 CG positions × 2 altitudes × 128 speeds in two chunks of 1,024 cases (CG 0.10–0.25 and
# 0.30–0.45), each written into both altitude folders: four files, one row group each.
cat > "$WORK/spark.toml" <<TOML
[study]
name = "spark_check"
aircraft = "$ROOT/studies/aircraft/a300.toml"
partition_by = "flight.altitude"
chunk_size = 1024

[[axis]]
path = "cg.x_over_mac"
linspace = [0.1, 0.45, 8]

[[axis]]
path = "flight.altitude"
values = [0.0, 3000.0]

[[axis]]
path = "flight.speed"
linspace = [90.0, 230.0, 128]
TOML
"$BIN" run "$WORK/spark.toml" --out "$WORK/out" --quiet --no-summary > "$WORK/run.log" 2>&1 \
    || { cat "$WORK/run.log"; fail "stabsweep run"; }
SPARK_LOCAL_IP=127.0.0.1 "$VENV/bin/python" tests/spark/check_spark.py "$WORK/out" 2> "$WORK/spark.err" \
    || { grep -v WARN "$WORK/spark.err" | tail -40; fail "tests/spark/check_spark.py"; }
echo "PASS: spark: reads the partitioned results and skips row groups, in $((SECONDS - t0)) s"
