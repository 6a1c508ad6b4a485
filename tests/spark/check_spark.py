"""Spark reads a stabsweep result folder as it is (ci/spark.sh): every row, the manifest's
counts by status, the partition column from the folder names, the columns' types, and a filter
on a float column that skips row groups by their statistics.

Usage: check_spark.py OUT_DIR (a run of the study ci/spark.sh writes)."""

import json
import sys
from pathlib import Path

from pyspark.sql import SparkSession, functions as F

out = Path(sys.argv[1])
manifest = json.loads((out / "manifest.json").read_text())
spark = (
    SparkSession.builder.master("local[2]")
    .config("spark.ui.enabled", "false")
    .config("spark.ui.showConsoleProgress", "false")
    .config("spark.sql.shuffle.partitions", "2")
    # The plan's scan node and its row count are read after the query (no adaptive rewrite).
    .config("spark.sql.adaptive.enabled", "false")
    .getOrCreate()
)
spark.sparkContext.setLogLevel("ERROR")
failures = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


df = spark.read.parquet(str(out / "results"))
types = dict(df.dtypes)
check(df.count() == manifest["cases"], f"{manifest['cases']} rows")
by_status = {r["status"]: r["count"] for r in df.groupBy("status").count().collect()}
check(by_status == manifest["by_status"], f"counts by status {by_status}")
check(types.get("flight_altitude") == "int", f"partition column flight_altitude: {types.get('flight_altitude')}")
altitudes = sorted(r[0] for r in df.select("flight_altitude").distinct().collect())
check(altitudes == [0, 3000], f"altitudes {altitudes}")
check(types.get("cg_x_over_mac") == "double" and types.get("sp_omega0") == "double", "float columns are double")
check(types.get("sp_level") == "smallint", f"levels (UInt8) as smallint: {types.get('sp_level')}")
check(types.get("case_id") == "decimal(20,0)", f"case_id (UInt64) as decimal(20,0): {types.get('case_id')}")
ids = df.agg(F.min("case_id"), F.max("case_id"), F.countDistinct("case_id")).first()
check((int(ids[0]), int(ids[1]), ids[2]) == (0, manifest["cases"] - 1, manifest["cases"]), f"case ids {ids}")

# The CG position's bounds let Spark skip the second chunk's files: half the rows scanned.
q = df.filter(F.col("cg_x_over_mac") < 0.12).agg(F.count("*"))
kept = q.collect()[0][0]  # collect runs this plan itself (first() would add a limit)
check(kept == 256, f"{kept} rows at the first CG position")
leaves = q._jdf.queryExecution().executedPlan().collectLeaves()
scanned = [
    leaves.apply(i).metrics().apply("numOutputRows").value()
    for i in range(leaves.size())
    if leaves.apply(i).metrics().contains("numOutputRows")
]
check(scanned == [manifest["cases"] // 2], f"rows scanned by the filter {scanned} (of {manifest['cases']})")
spark.stop()
sys.exit(1 if failures else 0)
