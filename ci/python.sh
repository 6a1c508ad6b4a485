#!/usr/bin/env bash
# Notebook users' side of CI: a virtual environment with the pinned packages of
# ci/requirements.txt (outside the clone, reused while the pins are unchanged), the shipped
# studies the notebooks read, both notebooks executed end to end (a failing cell fails), and
# the pytest suite tests/python.
#
#   STABSWEEP_BIN    the stabsweep binary (default: the newer of release and debug under
#                    ${CARGO_TARGET_DIR:-target}; built with `cargo build` when neither exists)
#   STABSWEEP_VENV   the virtual environment (default: ~/.cache/stabsweep-venv)
#   --venv-only      only create/refresh the environment (ci/slurm.sh uses it)
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
VENV=${STABSWEEP_VENV:-$HOME/.cache/stabsweep-venv}
REQ=$ROOT/ci/requirements.txt
fail() { echo "FAIL: python: $*"; exit 1; }
t0=$SECONDS

# --- the environment -------------------------------------------------------------------------
source ci/venv.sh
pinned_venv "$VENV" "$REQ"
PYTHON=$VENV/bin/python
"$PYTHON" -c 'import polars, pyarrow, pandas, duckdb, matplotlib, nbclient, nbformat, ipykernel, pytest' \
    || fail "the environment $VENV lacks a package"
echo "python: environment $VENV ($("$PYTHON" --version 2>&1)) ready after $((SECONDS - t0)) s"
[ "${1:-}" = "--venv-only" ] && exit 0

# --- the binary --------------------------------------------------------------------------------
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
if [ -z "${STABSWEEP_BIN:-}" ]; then
    # the newer of the release and debug builds (a release binary left from an older commit
    # must not shadow the debug binary `cargo test` has just built)
    for b in "$TARGET/release/stabsweep" "$TARGET/debug/stabsweep"; do
        if [ -x "$b" ] && { [ -z "${STABSWEEP_BIN:-}" ] || [ "$b" -nt "$STABSWEEP_BIN" ]; }; then
            STABSWEEP_BIN=$b
        fi
    done
    if [ -z "${STABSWEEP_BIN:-}" ]; then
        cargo build --quiet || fail "cargo build"
        STABSWEEP_BIN=$TARGET/debug/stabsweep
    fi
fi
case $STABSWEEP_BIN in /*) ;; *) STABSWEEP_BIN=$ROOT/$STABSWEEP_BIN ;; esac
[ -x "$STABSWEEP_BIN" ] || fail "no binary at $STABSWEEP_BIN"
export STABSWEEP_BIN
echo "python: binary $STABSWEEP_BIN"

# --- the studies the notebooks read, run now into a folder of this run -------------------------
WORK=$(mktemp -d /tmp/stabsweep-python.XXXXXX)
trap 'rm -rf "$WORK"' EXIT
export STABSWEEP_OUTPUTS=$WORK/outputs STABSWEEP_FIGURES=$WORK/figures MPLBACKEND=Agg
for s in tail_sizing lateral_map; do
    "$STABSWEEP_BIN" run "studies/$s.toml" --out "$STABSWEEP_OUTPUTS/$s" --quiet > "$WORK/$s.log" 2>&1 \
        || { cat "$WORK/$s.log"; fail "stabsweep run studies/$s.toml"; }
    [ -f "$STABSWEEP_OUTPUTS/$s/manifest.json" ] || fail "studies/$s.toml left no manifest"
done
echo "python: studies run after $((SECONDS - t0)) s"

# --- the notebooks, unedited, from their own folder --------------------------------------------
"$PYTHON" - examples/notebooks/*.ipynb <<'PY' || fail "a notebook failed"
import sys, time
import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

for path in sys.argv[1:]:
    t = time.time()
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": "examples/notebooks"}})
    try:
        client.execute()
    except CellExecutionError as e:
        print(f"FAIL: notebook {path}:\n{e}")
        sys.exit(1)
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []) if o.get("output_type") == "error"]
    if errors:
        print(f"FAIL: notebook {path}: {len(errors)} cell errors")
        sys.exit(1)
    print(f"PASS: notebook {path} ({sum(c.cell_type == 'code' for c in nb.cells)} code cells, {time.time() - t:.1f} s)")
PY
for f in tail_sizing_map.png stability_map.png; do
    [ -s "$STABSWEEP_FIGURES/$f" ] || fail "the notebooks wrote no $f"
done

# --- the reader checks -------------------------------------------------------------------------
"$PYTHON" -m pytest -q -p no:cacheprovider tests/python || fail "pytest tests/python"
echo "PASS: python: notebooks and tests/python in $((SECONDS - t0)) s"
