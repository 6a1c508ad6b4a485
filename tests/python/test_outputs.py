"""What notebook users rely on when they read stabsweep's Parquet output from Python."""

import json
import math
import subprocess
import tomllib

import duckdb
import pandas as pd
import polars as pl
import pyarrow as pa
import pyarrow.dataset as ds
import pyarrow.parquet as pq
import pytest

from conftest import AIRCRAFT, BIN, ROOT

STATUSES = {"ok", "no_trim", "unstable", "out_of_range", "error"}
SCHEMA = json.loads((ROOT / "schemas" / "results.json").read_text())
SCHEMA_COLUMNS = {c["name"]: c for c in SCHEMA["columns"]}


def glob(run) -> str:
    return (run.results / "**" / "*.parquet").as_posix()


def axis_columns(run) -> list[str]:
    return [a["path"].replace(".", "_") for a in tomllib.loads(run.text)["axis"]]


# --- pyarrow: field and file metadata -------------------------------------------------------


def test_every_column_has_unit_and_description(run):
    axes = set(axis_columns(run))
    for f in run.files():
        schema = pq.read_schema(f)
        assert len(schema) > 10
        for field in schema:
            meta = field.metadata or {}
            assert b"unit" in meta, (f, field.name)
            assert meta.get(b"description", b"").strip(), (f, field.name)
            assert b"equation" in meta, (f, field.name)
            if field.name in SCHEMA_COLUMNS:
                # The unit is the one schemas/results.json documents.
                assert meta[b"unit"].decode() == SCHEMA_COLUMNS[field.name]["unit"], field.name
            else:
                assert field.name in axes, f"{field.name} is neither a documented column nor an axis"


def test_file_metadata_names_the_study(run):
    m = run.manifest
    for f in run.files():
        kv = {k.decode(): v.decode() for k, v in pq.read_metadata(f).metadata.items()}
        assert kv["stabsweep.study"] == m["study"]
        assert kv["stabsweep.study_hash"] == m["study_hash"]
        assert kv["stabsweep.schema_version"] == m["schema_version"] == SCHEMA["schema_version"]
        assert kv["stabsweep.lateral_convention"] == "half_span"
        assert kv["stabsweep.version"] == m["tool_version"]
        assert kv["stabsweep.aircraft"] == m["aircraft"]
        # The same key-value metadata reaches the Arrow schema pyarrow hands out.
        assert pq.read_schema(f).metadata[b"stabsweep.study"].decode() == m["study"]


def test_pyarrow_reads_the_float_statistics_and_skips_row_groups(run):
    # The footers declare the type-defined order for float columns: with the IEEE 754 total
    # order the parquet crate declares, pyarrow 26 drops every float min and max.
    import pyarrow.compute as pc

    doubles = row_groups = 0
    for f in run.files():
        pf = pq.ParquetFile(f)
        for g in range(pf.metadata.num_row_groups):
            row_groups += 1
            table = pf.read_row_group(g)
            meta = pf.metadata.row_group(g)
            for c in range(meta.num_columns):
                chunk = meta.column(c)
                if chunk.physical_type != "DOUBLE":
                    continue
                doubles += 1
                values = table.column(chunk.path_in_schema)
                numbers = pc.filter(values, pc.invert(pc.is_nan(values))).drop_null()
                s = chunk.statistics
                assert s is not None and s.null_count == values.null_count, (f, chunk.path_in_schema)
                # Min and max wherever a value besides NaN is, and bounds of those values.
                assert s.has_min_max == (len(numbers) > 0), (f, g, chunk.path_in_schema)
                if s.has_min_max:
                    lo, hi = pc.min_max(numbers).values()
                    assert s.min == lo.as_py() and s.max == hi.as_py(), (f, g, chunk.path_in_schema)
    assert doubles >= 40 * row_groups > 0  # the default columns have 46 float columns
    # A filter outside every speed skips every row group by their statistics alone.
    d = ds.dataset(run.results, format="parquet", partitioning="hive")
    groups = lambda expr: sum(len(frag.split_by_row_group(filter=expr)) for frag in d.get_fragments())
    assert groups(ds.field("speed") > 0.0) == row_groups
    assert groups(ds.field("speed") > 1e6) == 0


def test_manifest_lists_every_file_with_its_rows(run):
    listed = {e["path"]: e["rows"] for e in run.manifest["files"]}
    found = {f.relative_to(run.out).as_posix(): pq.read_metadata(f).num_rows for f in run.files()}
    assert listed == found
    assert sum(found.values()) == run.manifest["cases"]
    assert sum(run.manifest["by_status"].values()) == run.manifest["cases"]


def test_column_names_unique_ignoring_case(run):
    for f in run.files():
        names = pq.read_schema(f).names
        if run.partition_column:
            assert run.partition_column not in names  # only in the folder name
            names = names + [run.partition_column]
        lower = [n.lower() for n in names]
        assert len(set(lower)) == len(lower), sorted(n for n in lower if lower.count(n) > 1)
    lower = [c.lower() for c in SCHEMA_COLUMNS]
    assert len(set(lower)) == len(lower)


def test_statuses(run):
    t = ds.dataset(run.results, format="parquet", partitioning="hive").to_table(columns=["status", "status_reason"])
    statuses = set(t.column("status").to_pylist())
    assert statuses <= STATUSES
    by = pd.Series(t.column("status").to_pylist()).value_counts().to_dict()
    assert by == run.manifest["by_status"]


# --- the readers: polars, pandas, DuckDB -----------------------------------------------------


def test_polars_reads_the_dataset(run):
    lf = pl.scan_parquet(glob(run), hive_partitioning=True)
    df = lf.filter(~pl.col("status").is_in(["error", "out_of_range"])).collect()
    assert df.height == sum(n for s, n in run.manifest["by_status"].items() if s not in ("error", "out_of_range"))
    assert lf.select(pl.len()).collect().item() == run.manifest["cases"]
    assert df["case_id"].dtype == pl.UInt64
    assert df["level_overall"].dtype == pl.UInt8
    assert df["flight_speed"].dtype == pl.Float64
    p = run.partition_column
    if p:
        dt = df[p].dtype
        assert dt.is_numeric(), dt
        # Integer-valued folder values are inferred as integers, others as floats; the values
        # are the axis values either way (equal to the `altitude` column of each row).
        frac = run.key == "by_fraction"
        assert dt.is_float() if frac else dt.is_integer(), dt
        assert (df[p].cast(pl.Float64) == df["altitude"]).all()
        # An explicit hive schema gives the axis' own Float64 type.
        typed = pl.scan_parquet(glob(run), hive_partitioning=True, hive_schema={p: pl.Float64}).collect()
        assert typed[p].dtype == pl.Float64
        assert (typed[p] == typed["altitude"]).all()


def test_pandas_reads_the_dataset(run):
    df = pd.read_parquet(run.results)
    assert len(df) == run.manifest["cases"]
    assert str(df["case_id"].dtype) == "uint64"
    assert str(df["flight_speed"].dtype) == "float64"
    p = run.partition_column
    if p:
        # pyarrow hands partition columns to pandas as a categorical of the inferred type:
        # integers for integer-valued folders; fractional values stay strings (pyarrow infers
        # int32 or string only) ...
        cats = df[p].dtype.categories
        if run.key == "by_fraction":
            assert not pd.api.types.is_numeric_dtype(cats.dtype), cats.dtype
        else:
            assert pd.api.types.is_integer_dtype(cats.dtype), cats.dtype
        assert (df[p].astype(str).astype("float64") == df["altitude"]).all()
        # ... or as float64 with an explicit partitioning schema.
        part = ds.partitioning(pa.schema([(p, pa.float64())]), flavor="hive")
        typed = pd.read_parquet(run.results, partitioning=part)
        assert str(typed[p].dtype) == "float64"
        assert (typed[p] == typed["altitude"]).all()
    else:
        assert not any(isinstance(t, pd.CategoricalDtype) for t in df.dtypes)


def test_duckdb_reads_the_dataset(run):
    con = duckdb.connect()
    rel = con.sql(f"SELECT * FROM read_parquet('{glob(run)}', hive_partitioning = true)")
    types = dict(zip(rel.columns, [str(t) for t in rel.types]))
    assert types["case_id"] == "UBIGINT"
    assert types["flight_speed"] == "DOUBLE"
    assert types["level_overall"] == "UTINYINT"
    n = con.sql(f"SELECT count(*) AS n FROM read_parquet('{glob(run)}', hive_partitioning = true)").df()["n"][0]
    assert n == run.manifest["cases"]
    p = run.partition_column
    if p:
        # DuckDB infers BIGINT for integer-valued folders and VARCHAR for fractional ones
        # (it does not infer DOUBLE): give `hive_types` to read the axis as the DOUBLE it is.
        want = {"VARCHAR", "DOUBLE"} if run.key == "by_fraction" else {"BIGINT"}
        assert types[p] in want, types[p]
        bad = con.sql(
            f"SELECT count(*) AS n FROM read_parquet('{glob(run)}', hive_partitioning = true, "
            f"hive_types = {{'{p}': DOUBLE}}) WHERE {p} <> altitude"
        ).df()["n"][0]
        assert bad == 0
        per = con.sql(
            f"SELECT {p}, count(*) AS n FROM read_parquet('{glob(run)}', hive_partitioning = true) GROUP BY ALL"
        ).df()
        assert per["n"].sum() == run.manifest["cases"]


def test_readers_agree(run):
    cols = ["case_id", "status", "static_margin", "cn_beta", "dr_level"]
    a = pl.scan_parquet(glob(run), hive_partitioning=True).select(cols).sort("case_id").collect()
    b = pl.from_pandas(pd.read_parquet(run.results, columns=cols).sort_values("case_id").reset_index(drop=True))
    c = pl.from_pandas(
        duckdb.connect().sql(f"SELECT {', '.join(cols)} FROM read_parquet('{glob(run)}') ORDER BY case_id").df()
    )
    for other in (b, c):
        for name in cols:
            x, y = a[name], other[name]
            assert x.cast(pl.Float64, strict=False).eq_missing(y.cast(pl.Float64, strict=False)).all() if name != "status" else (x == y).all(), name
    assert a["case_id"].to_list() == list(range(run.manifest["cases"]))


# --- values equal `stabsweep analyze --json` -------------------------------------------------


def analyze(sets: list[str]) -> dict:
    cmd = [str(BIN), "analyze", str(AIRCRAFT), "--json"]
    for s in sets:
        cmd += ["--set", s]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def same(a, b) -> bool:
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, float) and math.isnan(a):
        return isinstance(b, float) and math.isnan(b)
    if isinstance(a, float) or isinstance(b, float):
        return float(a) == float(b) or math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=1e-300)
    return a == b


def test_values_equal_analyze_json(run):
    study = tomllib.loads(run.text)
    fixed = [f"{k}={v}" for k, v in study.get("fixed", {}).items()]
    if "category" in study["study"]:
        fixed.append(f"flight.category={study['study']['category']}")
    df = pl.scan_parquet(glob(run), hive_partitioning=True).filter(pl.col("status") != "out_of_range").collect()
    n = df.height
    sample = df.filter(pl.col("case_id").is_in([df["case_id"][i] for i in sorted({0, n // 3, n // 2, (2 * n) // 3, n - 1})]))
    axes = [a["path"] for a in study["axis"]]
    checked = 0
    for row in sample.iter_rows(named=True):
        sets = fixed + [f"{p}={row[p.replace('.', '_')]!r}" for p in axes]
        got = analyze(sets)
        compared = 0
        for name, value in row.items():
            if name in got and not isinstance(got[name], (list, dict)):
                assert same(value, got[name]), (row["case_id"], name, value, got[name])
                compared += 1
        assert compared >= 40, compared
        checked += 1
    assert checked >= 3
