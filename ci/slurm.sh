#!/usr/bin/env bash
# Cluster side of CI, on a real Slurm: installs Slurm and munge from Debian's
# packages, starts munged, slurmctld and slurmd for localhost from a config in a temporary
# folder, runs examples/cluster/cluster_sweep.toml (200,000 cases) as a 4-task job array with
# the shipped examples/cluster/stabsweep-array.sbatch and `sbatch --wait`, finalizes it with
# examples/cluster/finalize.sbatch, and checks that the union is row-for-row identical to a
# single-process run. Then it kills shards on purpose — one cancelled with scancel before it
# ran, one whose finished file is lost afterwards next to a temporary file a killed writer
# leaves — and checks that `stabsweep finalize` refuses, naming them, and that resubmitting
# that array index completes the study, again identical. Daemons are stopped by their PIDs at
# the end, pass or fail.
#
#   STABSWEEP_BIN   the binary (default: the newer of release and debug under
#                   ${CARGO_TARGET_DIR:-target}; `cargo build` when neither exists)
#   STABSWEEP_VENV  the Python environment for the comparison (made by ci/python.sh --venv-only)
#   KEEP=1          keep the work folder (logs, outputs)
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
t0=$SECONDS
STUDY=$ROOT/examples/cluster/cluster_sweep.toml
ARRAY=$ROOT/examples/cluster/stabsweep-array.sbatch
FINAL=$ROOT/examples/cluster/finalize.sbatch
say() { echo "slurm: $*"; }
pass() { echo "PASS: slurm: $*"; }
fail() { echo "FAIL: slurm: $*"; exit 1; }

# --- the binary ------------------------------------------------------------------------------
TARGET=${CARGO_TARGET_DIR:-$ROOT/target}
if [ -z "${STABSWEEP_BIN:-}" ]; then
    # the newer of the release and debug builds (a release binary left from an older commit
    # must not shadow the debug binary `cargo test` has just built)
    for b in "$TARGET/release/stabsweep" "$TARGET/debug/stabsweep"; do
        if [ -x "$b" ] && "$b" finalize --help >/dev/null 2>&1 \
            && { [ -z "${STABSWEEP_BIN:-}" ] || [ "$b" -nt "$STABSWEEP_BIN" ]; }; then
            STABSWEEP_BIN=$b
        fi
    done
    if [ -z "${STABSWEEP_BIN:-}" ]; then
        cargo build --quiet || fail "cargo build"
        STABSWEEP_BIN=$TARGET/debug/stabsweep
    fi
fi
case $STABSWEEP_BIN in /*) ;; *) STABSWEEP_BIN=$ROOT/$STABSWEEP_BIN ;; esac
"$STABSWEEP_BIN" finalize --help >/dev/null 2>&1 || fail "$STABSWEEP_BIN has no finalize subcommand"
export STABSWEEP_BIN
say "binary $STABSWEEP_BIN"

# --- packages --------------------------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v sbatch >/dev/null \
    || ! command -v munged >/dev/null; then
    say "installing slurmctld slurmd slurm-client munge (Debian)"
    apt-get update -qq || fail "apt-get update"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        slurmctld slurmd slurm-client munge >/dev/null || fail "apt-get install slurm and munge"
fi
bash ci/python.sh --venv-only >/dev/null || fail "the Python environment (ci/python.sh --venv-only)"
PYTHON=${STABSWEEP_VENV:-$HOME/.cache/stabsweep-venv}/bin/python
say "packages ready after $((SECONDS - t0)) s ($(slurmctld -V))"

# --- daemons, all in a work folder, stopped by their PIDs ------------------------------------
W=$(mktemp -d /tmp/stabsweep-slurm.XXXXXX)
chmod 755 "$W"
mkdir -p "$W/state" "$W/spool" "$W/log" "$W/munge"
pids_of() { cat "$@" 2>/dev/null; }
cleanup() {
    rc=$?
    if [ -f "$W/slurmctld.pid" ] || [ -f "$W/slurmd.pid" ]; then
        timeout 10 scontrol shutdown >/dev/null 2>&1
        for _ in $(seq 40); do
            alive=""
            for p in $(pids_of "$W/slurmctld.pid" "$W/slurmd.pid"); do kill -0 "$p" 2>/dev/null && alive="$alive $p"; done
            [ -z "$alive" ] && break
            sleep 0.25
        done
        for p in $alive; do kill "$p" 2>/dev/null; done
        sleep 0.5
        for p in $alive; do kill -0 "$p" 2>/dev/null && kill -9 "$p" 2>/dev/null; done
    fi
    for p in $(pids_of "$W/munge/munged.pid"); do kill "$p" 2>/dev/null; done
    if [ "$rc" != 0 ]; then
        for f in "$W"/log/*.log "$W"/log/task-*.out; do
            [ -f "$f" ] && { echo "--- $f"; tail -n 20 "$f"; }
        done
    fi
    if [ "${KEEP:-0}" = 1 ]; then say "kept $W"; else rm -rf "$W"; fi
    say "daemons stopped"
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# munge: its own key, socket, pid and log in the work folder (a system munged is left alone).
chown munge:munge "$W/munge" && chmod 755 "$W/munge"
dd if=/dev/urandom of="$W/munge/munge.key" bs=1024 count=1 status=none
chown munge:munge "$W/munge/munge.key" && chmod 400 "$W/munge/munge.key"
SOCKET=$W/munge/munge.socket
runuser -u munge -- munged --key-file="$W/munge/munge.key" --socket="$SOCKET" \
    --pid-file="$W/munge/munged.pid" --log-file="$W/munge/munged.log" --seed-file="$W/munge/munged.seed" \
    || fail "munged did not start (see $W/munge/munged.log)"
munge -n --socket="$SOCKET" | unmunge --socket="$SOCKET" >/dev/null || fail "munge does not round-trip"

cat > "$W/slurm.conf" <<CONF
ClusterName=ci
SlurmctldHost=localhost
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$W/log/jobcomp.txt
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MinJobAge=3600
ReturnToService=2
MpiDefault=none
MailProg=/bin/true
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$W/slurm.conf
slurmctld || fail "slurmctld did not start"
slurmd -N localhost || fail "slurmd did not start"
for _ in $(seq 120); do sinfo -h -o %T 2>/dev/null | grep -qx idle && break; sleep 0.25; done
sinfo -h -o %T | grep -qx idle || fail "the node is not idle: $(sinfo -h -o '%T %E')"
say "munged, slurmctld, slurmd up (pids $(pids_of "$W/munge/munged.pid" "$W/slurmctld.pid" "$W/slurmd.pid" | tr '\n' ' '))after $((SECONDS - t0)) s"

# --- helpers ---------------------------------------------------------------------------------
submit_array() {  # OUT ARRAY-SPEC [sbatch options...]: one array, waited for; its exit code
    local out=$1 spec=$2; shift 2
    sbatch --wait --quiet --array="$spec" -o "$W/log/task-%A_%a.out" "$@" "$ARRAY" "$STUDY" "$out"
}
finalize_job() {  # OUT: the shipped finalize step as a Slurm job, waited for
    sbatch --wait --quiet -o "$W/log/finalize-%j.out" --export=ALL,SHARDS=4 "$FINAL" "$1"
}
compare() {  # OUT: the union equals the single-process run, row for row, bit for bit
    "$PYTHON" - "$W/single" "$1" <<'PY'
import json, sys
import pyarrow as pa, pyarrow.compute as pc, pyarrow.dataset as ds
a_dir, b_dir = sys.argv[1:]
def load(d):
    t = ds.dataset(f"{d}/results", format="parquet", partitioning="hive").to_table()
    t = t.take(pc.sort_indices(t, sort_keys=[("case_id", "ascending")]))
    # floats as their bit patterns: NaN == NaN, -0.0 != 0.0, nothing rounded
    cols = [c.combine_chunks().view(pa.int64()) if pa.types.is_float64(c.type) else c.combine_chunks() for c in t.columns]
    return pa.table(cols, names=t.column_names), json.load(open(f"{d}/manifest.json"))
(a, ma), (b, mb) = load(a_dir), load(b_dir)
assert a.column_names == b.column_names, (a.column_names, b.column_names)
assert a.num_rows == b.num_rows == ma["cases"], (a.num_rows, b.num_rows)
assert b.column("case_id").to_pylist() == list(range(ma["cases"])), "case ids are not each case once"
for name in a.column_names:
    assert a.column(name).equals(b.column(name)), f"column {name} differs"
for k in ["complete", "study", "study_hash", "cases", "chunks", "chunk_size", "by_status", "partition_by", "files"]:
    assert ma[k] == mb[k], f"manifest {k}: {ma[k]} vs {mb[k]}"
assert mb["shards"]["count"] == 4, mb["shards"]
print(f"identical: {a.num_rows} rows x {a.num_columns} columns, {len(mb['files'])} files, {mb['by_status']}")
PY
}
task_states() { scontrol -o show job "$1" 2>/dev/null | sed -n 's/.*ArrayTaskId=\([0-9]*\).*JobState=\([A-Z_]*\).*/\1:\2/p' | sort | tr '\n' ' '; }

# --- 1. single-process reference -------------------------------------------------------------
"$STABSWEEP_BIN" run "$STUDY" --out "$W/single" --quiet --no-summary > "$W/log/single.txt" \
    || fail "single-process run"
say "single-process run: $(head -1 "$W/log/single.txt")"

# --- 2. 4 shards as a job array, finalize, compare -------------------------------------------
t=$SECONDS
submit_array "$W/sharded" 0-3 || fail "the job array failed (sbatch --wait exit $?)"
say "array of 4 shards done in $((SECONDS - t)) s"
finalize_job "$W/sharded" || { cat "$W"/log/finalize-*.out; fail "finalize of the complete run"; }
grep -q '"finalized": true' "$W/sharded/manifest.json" || fail "finalize wrote no combined manifest"
compare "$W/sharded" || fail "the union of the shards differs from the single-process run"
pass "4-shard job array + finalize == single-process run (200,000 cases)"

# --- 3. a shard cancelled on purpose: finalize refuses; resubmitting its index completes -----
jid=$(sbatch --parsable --hold --array=0-3 -o "$W/log/task-%A_%a.out" "$ARRAY" "$STUDY" "$W/killed") \
    || fail "sbatch --hold"
scancel "${jid}_2" || fail "scancel ${jid}_2"
scontrol release "$jid" >/dev/null 2>&1 || true
sbatch --wait --quiet -o /dev/null --dependency=afterany:"$jid" --wrap true
states=$(task_states "$jid")
say "array $jid after scancel of task 2: $states(task 2: $(scontrol -o show job "${jid}_2" 2>&1 | grep -o 'JobState=[A-Z_]*' || echo 'record gone'))"
case $states in *"2:"*) case $states in *"2:CANCELLED"*) ;; *) fail "task 2 was not cancelled ($states)" ;; esac ;; esac
[ ! -e "$W/log/task-${jid}_2.out" ] || fail "task 2 ran although it was cancelled"
if "$STABSWEEP_BIN" finalize "$W/killed" --shards 4 > "$W/log/refuse1.txt" 2>&1; then
    fail "finalize accepted a run with a cancelled shard"
fi
grep -q "shard 2/4 missing" "$W/log/refuse1.txt" || { cat "$W/log/refuse1.txt"; fail "finalize did not name shard 2/4"; }
say "finalize refused: $(grep -m1 'shard 2/4' "$W/log/refuse1.txt" | sed 's/^ *//')"
submit_array "$W/killed" 2 --export=ALL,SHARDS=4 || fail "resubmitting array index 2"
finalize_job "$W/killed" || { cat "$W"/log/finalize-*.out; fail "finalize after resubmitting index 2"; }
compare "$W/killed" || fail "the resubmitted run differs from the single-process run"
pass "cancelled shard 2: finalize refused, resubmitting --array=2 completed the study, identical"

# --- 4. a shard's finished file lost, and a killed writer's temporary left --------------------
victim=$(find "$W/killed/results" -name 'part-000005.parquet' | head -1)   # chunk 5: shard 1/4
[ -n "$victim" ] || fail "no part file of chunk 5"
rm "$victim"
printf 'partial' > "$(dirname "$victim")/.part-000005.parquet.tmp"
if "$STABSWEEP_BIN" finalize "$W/killed" --shards 4 > "$W/log/refuse2.txt" 2>&1; then
    fail "finalize accepted a run with a lost part file"
fi
grep -q "chunk 5 is damaged" "$W/log/refuse2.txt" && grep -q "shard 1/4 incomplete" "$W/log/refuse2.txt" \
    || { cat "$W/log/refuse2.txt"; fail "finalize did not name chunk 5 of shard 1/4"; }
say "finalize refused: $(grep -m1 'chunk 5' "$W/log/refuse2.txt" | sed 's/^ *//')"
rm "$W/killed/_chunks/000005.json" "$W/killed/manifest.json"   # as the message says
submit_array "$W/killed" 1 --export=ALL,SHARDS=4 || fail "resubmitting array index 1"
finalize_job "$W/killed" || { cat "$W"/log/finalize-*.out; fail "finalize after resubmitting index 1"; }
[ -z "$(find "$W/killed" -name '*.tmp')" ] || fail "a temporary file is left"
compare "$W/killed" || fail "the repaired run differs from the single-process run"
pass "lost part file of shard 1: finalize refused, resubmitting --array=1 completed the study, identical"

retried=$(grep -l "retrying with --resume" "$W"/log/task-*.out 2>/dev/null | wc -l)
if [ "$retried" != 0 ]; then
    echo "WARN: slurm: $retried shard task(s) failed once and passed on retry:"
    grep -h -B1 "retrying with --resume" "$W"/log/task-*.out | sed 's/^/    /'
fi
pass "all in $((SECONDS - t0)) s"
