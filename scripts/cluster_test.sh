#!/bin/bash
# make cluster-test (root; opt-in, minutes): a class graded on a real Slurm on this machine and compared
# with one local `grader grade` of the same class (docs/batch-grading.md, "A class on Slurm").
#
# Installs slurm-wlm and munge from Debian's packages when they are absent; everything else happens in
# its work folder (CLUSTER_TEST_DIR, default build/cluster-test, emptied first): a munged with a key of
# its own, the slurmctld and slurmd of a one-node cluster (this machine: its hostname, CPUs and memory as
# `slurmd -C` reports them) on free loopback ports, their state, spool and logs. It grades a class of six
# once locally, then submits scripts/slurm/grade_class.sbatch as an array of 3 tasks (one shard each) and
# scripts/slurm/merge_class.sbatch with --dependency=afterok on that array, waits for both, and compares
# the merged gradebook with the local one: grades.csv byte for byte, every <student>/result.json equal but
# for its timing fields (timings, seconds, as tests/test_determinism.py), the students' statuses as
# expected. On exit, passed or not, it cancels its jobs, stops every daemon it started (by process id)
# and checks that Slurm's and munge's default places (/etc, /run, /var) are as they were.
#
# PYTHON: the interpreter with the grader's requirements (default .venv/bin/python); the grader itself
# is this checkout's (PYTHONPATH, GRADER_HOME). SHARDS (default 3), TIMEOUT_S for the Slurm jobs
# (default 900). FAIL_SHARD=I tries the failure path instead: shard I's output is made a file, so its task
# fails (grade exits 2); it passes when that task FAILED, the others COMPLETED and the merge was cancelled
# without running (afterok, kill_invalid_depend). It skips the local run, which it does not need.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
WORK=${CLUSTER_TEST_DIR:-$ROOT/build/cluster-test}
PYTHON=${PYTHON:-$ROOT/.venv/bin/python}
SHARDS=${SHARDS:-3}
TIMEOUT_S=${TIMEOUT_S:-900}
FAIL_SHARD=${FAIL_SHARD:-}
GRADE_SCRIPT=$ROOT/scripts/slurm/grade_class.sbatch
MERGE_SCRIPT=$ROOT/scripts/slurm/merge_class.sbatch

say() { printf '== cluster-test: %s\n' "$*"; }
die() { printf '== cluster-test: FAILED: %s\n' "$*" >&2; exit 1; }
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

[ "$(id -u)" = 0 ] || die "run it as root (it starts munged, slurmctld and slurmd)"
[ -x "$PYTHON" ] || die "no Python at $PYTHON: run 'make venv' or set PYTHON"
# the jobs run in their own folders: a relative PYTHON (make's .venv/bin/python) made absolute, the venv's
# link kept as it is (resolving it would leave the venv)
PYTHON=$(cd "$(dirname "$PYTHON")" && pwd)/$(basename "$PYTHON")
if [ -n "$FAIL_SHARD" ]; then
    [[ "$FAIL_SHARD" =~ ^[1-9][0-9]*$ ]] && [ "$FAIL_SHARD" -le "$SHARDS" ] \
        || die "FAIL_SHARD=$FAIL_SHARD: a shard between 1 and SHARDS ($SHARDS)"
fi
T0=$(now)

# --- the packages ------------------------------------------------------------------------------------------
T=$(now)
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v sbatch >/dev/null \
        || ! command -v munged >/dev/null || ! command -v mungekey >/dev/null; then
    say "installing slurm-wlm and munge (Debian's packages)"
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends slurm-wlm munge
fi
say "$(slurmctld -V), munge $(munged -V 2>&1 | awk '{print $1}')"
T_INSTALL=$(since "$T")

# --- the work folder: the class, the grader's command ------------------------------------------------------
rm -rf "$WORK"
mkdir -p "$WORK"/{bin,jobs,state,cache,cache-one,tmp,slurm/state,slurm/spool,munge/key}
chmod 755 "$WORK/munge"  # munged: the socket's folder must be open to all, the key's closed
chmod 700 "$WORK/munge/key"

cat > "$WORK/bin/grader" <<EOF
#!/bin/sh
# this checkout's grader, on its own course data
GRADER_HOME='$ROOT' PYTHONPATH='$ROOT'\${PYTHONPATH:+:\$PYTHONPATH} exec '$PYTHON' -m grader "\$@"
EOF
chmod +x "$WORK/bin/grader"
# what the jobs inherit (sbatch hands the environment on): the grader, no grading cache (both gradebooks
# are graded afresh), and every file the grader or Python might write kept in the work folder
export GRADER=$WORK/bin/grader GRADER_NO_CACHE=1 XDG_STATE_HOME=$WORK/state XDG_CACHE_HOME=$WORK/cache \
    TMPDIR=$WORK/tmp

CLASS=$WORK/class
put() {  # put STUDENT ASSIGNMENT FOLDER: the folder's shaders (top-level files) as the student's assignment
    mkdir -p "$CLASS/$1/$2"
    find "$3" -maxdepth 1 -type f -name 'shader.*' -exec cp {} "$CLASS/$1/$2/" \;
}
for a in "$ROOT"/reference/solutions/*/; do put alice "$(basename "$a")" "$a"; done  # every solution
mkdir -p "$CLASS/bob" && cp -r "$ROOT"/student_template/*/ "$CLASS/bob/"          # the template as handed out
mkdir -p "$CLASS/erin" && cp -r "$ROOT"/examples/typical_mistakes/*/ "$CLASS/erin/" # one mistake per assignment
put dave blinn_phong "$ROOT/tests/corpus/blinn_phong/no_renormalise"
put dave cel "$ROOT/tests/corpus/cel/bands_off_by_one"
put dave phong "$ROOT/reference/solutions/phong"
put hugo phong "$ROOT/tests/corpus/phong/gouraud"
put hugo blinn_phong "$ROOT/reference/solutions/blinn_phong"
sed -i 's/;[[:space:]]*$//' "$CLASS/hugo/blinn_phong/shader.frag"  # no semicolons: a compile error
echo "a file where a folder belongs" > "$CLASS/frank"
EXPECTED='{"alice": "passed", "bob": "failed", "dave": "failed", "erin": "compile_error", "frank": "unusable",
           "hugo": "compile_error"}'
say "class: $(ls "$CLASS" | tr '\n' ' ')in $CLASS"

# --- one local run: the gradebook the cluster must give --------------------------------------------------
T=$(now)
if [ -z "$FAIL_SHARD" ]; then
    say "local: grader grade $CLASS --out $WORK/one --jobs 2"
    # a cache of its own (Mesa's shader cache lives in XDG_CACHE_HOME): both gradebooks start cold
    XDG_CACHE_HOME=$WORK/cache-one "$GRADER" grade "$CLASS" --out "$WORK/one" --jobs 2 > "$WORK/one.log" 2>&1 \
        || { cat "$WORK/one.log"; die "the local run failed"; }
    tail -n 3 "$WORK/one.log"
else
    say "local run skipped (FAIL_SHARD: the failure path)"
fi
T_LOCAL=$(since "$T")

# --- Slurm's and munge's default places, as they are before the daemons start ------------------------------
places() {
    for d in /etc/slurm /etc/munge /run/slurm /run/munge /var/run/slurm /var/run/munge /var/log/slurm \
             /var/log/munge /var/lib/slurm /var/lib/munge /var/spool/slurm /var/spool/slurmd /var/spool/slurmctld \
             /dev/shm; do
        [ -e "$d" ] && find "$d" -printf '%p %s %T@\n' 2>/dev/null
    done | sort
}
places > "$WORK/places.before"

# --- the daemons -------------------------------------------------------------------------------------------
PIDS=()  # munged, slurmctld, slurmd: stopped in reverse order
JOBS=()
cleanup() {
    local status=$?
    set +e
    if [ ${#JOBS[@]} -gt 0 ] && [ -n "${SLURM_CONF:-}" ]; then
        scancel "${JOBS[@]}" 2>/dev/null
        for _ in $(seq 1 30); do [ -z "$(squeue -h -j "$(IFS=,; echo "${JOBS[*]}")" 2>/dev/null)" ] && break; sleep 1; done
    fi
    for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
        kill -TERM "${PIDS[i]}" 2>/dev/null
        for _ in $(seq 1 50); do kill -0 "${PIDS[i]}" 2>/dev/null || break; sleep 0.2; done
        kill -KILL "${PIDS[i]}" 2>/dev/null
        wait "${PIDS[i]}" 2>/dev/null
    done
    [ ${#PIDS[@]} -gt 0 ] && say "stopped munged, slurmctld, slurmd (pids ${PIDS[*]})"
    if [ -f "$WORK/places.before" ]; then
        places > "$WORK/places.after"
        if ! diff -u "$WORK/places.before" "$WORK/places.after" > "$WORK/places.diff"; then
            cat "$WORK/places.diff" >&2
            say "FAILED: files changed outside $WORK (above)" >&2
            status=1
        fi
    fi
    exit $status
}
trap cleanup EXIT
trap 'exit 130' INT TERM

T=$(now)
M=$WORK/munge
mungekey -c -k "$M/key/munge.key" -b 1024
munged -F --socket="$M/munge.socket" --key-file="$M/key/munge.key" --pid-file="$M/munged.pid" \
    --log-file="$M/munged.log" --seed-file="$M/munged.seed" > "$M/munged.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 1 50); do [ -S "$M/munge.socket" ] && break; sleep 0.2; done
munge -n -S "$M/munge.socket" | unmunge -S "$M/munge.socket" > /dev/null || die "munged does not answer ($M/munged.out)"

read -r CTLD_PORT SLURMD_PORT < <("$PYTHON" -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
HARDWARE=$(slurmd -C | head -n 1)  # NodeName=HOST CPUs=... RealMemory=... as slurmd detects them
# the node's name as slurmd will look itself up (its short hostname), taken from that line
NODE=$(sed -n 's/^NodeName=\([^ ]*\) .*/\1/p' <<< "$HARDWARE")
[ -n "$NODE" ] || die "slurmd -C gave no NodeName: $HARDWARE"
S=$WORK/slurm
export SLURM_CONF=$S/slurm.conf
cat > "$SLURM_CONF" <<EOF
# one node, this machine; every path in $WORK (written by scripts/cluster_test.sh)
ClusterName=cluster-test
SlurmctldHost=$NODE(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$M/munge.socket
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/slurmctld.log
SlurmdLogFile=$S/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# a failed array task cancels the merge that waits on it (instead of leaving it pending for ever)
DependencyParameters=kill_invalid_depend
MinJobAge=3600
ReturnToService=2
$HARDWARE NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=grade Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -i -f "$SLURM_CONF" > "$S/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" > "$S/slurmd.out" 2>&1 &
PIDS+=($!)
for _ in $(seq 1 120); do
    [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && break
    sleep 0.5
done
[ "$(sinfo -h -o %T 2>/dev/null)" = idle ] || { tail -n 20 "$S"/*.log; die "the node did not come up idle"; }
say "slurm up: $(sinfo -h -o '%P %D node %N %c CPUs %m MB %T') (controller port $CTLD_PORT)"
T_DAEMONS=$(since "$T")

# --- the class on Slurm: the documented job scripts, as they are -----------------------------------------
T=$(now)
OUT=$WORK/slurm-out
cd "$WORK/jobs"  # the jobs' working folder: their %x-%A_%a.out logs go here
if [ -n "$FAIL_SHARD" ]; then
    mkdir -p "$OUT" && echo "not a folder: shard $FAIL_SHARD's task must fail" > "$OUT/shard-$FAIL_SHARD"
    say "FAIL_SHARD=$FAIL_SHARD: $OUT/shard-$FAIL_SHARD is a file, so that task must fail and the merge never run"
fi
# --cpus-per-task=1 overrides the script's 2 so that two tasks run at once on this 2-core node
GRADE_CMD=(sbatch --parsable --cpus-per-task=1 --array=1-"$SHARDS" "$GRADE_SCRIPT" "$CLASS" "$OUT" "$SHARDS")
say "submit: ${GRADE_CMD[*]}"
GRADE_JOB=$("${GRADE_CMD[@]}")
JOBS+=("$GRADE_JOB")
MERGE_CMD=(sbatch --parsable --dependency=afterok:"$GRADE_JOB" "$MERGE_SCRIPT" "$OUT" "$SHARDS")
say "submit: ${MERGE_CMD[*]}"
MERGE_JOB=$("${MERGE_CMD[@]}")
JOBS+=("$MERGE_JOB")

state() {  # the job's (or its array tasks') states, counted: "COMPLETED x2, RUNNING x1"
    { scontrol -o show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort | uniq -c \
          | awk '{printf "%s%s x%s", sep, $2, $1; sep=", "}'; } || true
}
last=""
deadline=$(( $(date +%s) + TIMEOUT_S ))
while [ -n "$(squeue -h -j "$GRADE_JOB,$MERGE_JOB")" ]; do
    line="grade $GRADE_JOB: $(state "$GRADE_JOB"); merge $MERGE_JOB: $(state "$MERGE_JOB")"
    [ "$line" != "$last" ] && say "$(since "$T") s: $line" && last=$line
    [ "$(date +%s)" -lt "$deadline" ] || die "the jobs did not finish in $TIMEOUT_S s"
    sleep 1
done
T_SLURM=$(since "$T")
say "$T_SLURM s: grade $GRADE_JOB: $(state "$GRADE_JOB"); merge $MERGE_JOB: $(state "$MERGE_JOB")"
for f in "$WORK"/jobs/*.out; do echo "--- $(basename "$f")"; tail -n 4 "$f"; done
if [ -n "$FAIL_SHARD" ]; then
    # one line per array task: "I STATE"; then the merge's state
    tasks=$(scontrol -o show job "$GRADE_JOB" | sed -n 's/.*ArrayTaskId=\([0-9]*\) .*JobState=\([A-Z_]*\).*/\1 \2/p' | sort -n)
    merge=$(scontrol -o show job "$MERGE_JOB" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2)
    say "tasks: $(tr '\n' ' ' <<< "$tasks")merge: $merge"
    for ((i = 1; i <= SHARDS; i++)); do
        want=COMPLETED; [ "$i" = "$FAIL_SHARD" ] && want=FAILED
        grep -qx "$i $want" <<< "$tasks" || die "task $i is not $want: $(grep "^$i " <<< "$tasks" || echo absent)"
    done
    [ "$merge" = CANCELLED ] || die "the merge is $merge, not CANCELLED: afterok did not hold it back"
    ls "$WORK"/jobs/merge-class-*.out >/dev/null 2>&1 && die "the merge ran (its log exists) although a task failed"
    JOBS=()
    say "PASSED (failure path): task $FAIL_SHARD failed, the other tasks completed, the merge was cancelled unrun"
    exit 0
fi
for job in "$GRADE_JOB" "$MERGE_JOB"; do
    states=$(scontrol -o show job "$job" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2)
    [ -n "$states" ] && [ -z "$(grep -v '^COMPLETED$' <<< "$states" || true)" ] \
        || die "job $job did not complete: $(state "$job") (logs in $WORK/jobs, $S)"
done
JOBS=()

# --- the comparison ------------------------------------------------------------------------------------------
"$PYTHON" - "$WORK/one" "$OUT" "$SHARDS" "$EXPECTED" <<'EOF'
import csv, json, sys
from pathlib import Path

one, out, shards, expected = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3]), json.loads(sys.argv[4])
merged = out / "gradebook"
TIMING = {"timings", "seconds"}  # what may differ between two gradings of the same files


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in TIMING}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


problems = []
a, b = (one / "grades.csv").read_bytes(), (merged / "grades.csv").read_bytes()
if a != b:
    problems.append(f"grades.csv differs:\n--- one run\n{a.decode()}--- merged\n{b.decode()}")
book = list(csv.DictReader(open(merged / "grades.csv", newline="")))
if book[0]["student"] != "Points Possible":
    problems.append(f"no Points Possible row after the header: {book[0]}")
statuses = {r["student"]: r["status"] for r in book[1:]}
if statuses != expected:
    problems.append(f"statuses {statuses}, expected {expected}")
if book[1:] and [r for r in book[1:] if r["student"] == "alice"][0]["total"] != book[0]["total"]:
    problems.append("alice (every reference solution) does not have every point")
results_one = sorted(p.relative_to(one).as_posix() for p in one.glob("*/result.json"))
results_merged = sorted(p.relative_to(merged).as_posix() for p in merged.glob("*/result.json"))
if results_one != results_merged:
    problems.append(f"result.json files differ: {results_one} against {results_merged}")
for rel in results_one:
    if rel in results_merged and strip(json.loads((one / rel).read_text())) != strip(json.loads((merged / rel).read_text())):
        problems.append(f"{rel} differs (beyond timings)")
sizes = [len(json.loads((out / f"shard-{i}" / "shard.json").read_text())["students"]) for i in range(1, shards + 1)]
if 0 in sizes:
    problems.append(f"a shard had no student: {sizes}")
if problems:
    print("\n".join(problems))
    sys.exit(1)
print(f"compared: grades.csv identical ({len(a)} bytes, {len(book) - 1} students and the Points Possible row); "
      f"{len(results_one)} result.json equal but for timings; students per shard {sizes}")
EOF
say "PASSED: the Slurm array and its dependent merge give the one-run gradebook"
printf '| step | seconds |\n|---|---|\n| packages (installed or found) | %s |\n| local grade (--jobs 2) | %s |\n' \
    "$T_INSTALL" "$T_LOCAL"
printf '| munged, slurmctld, slurmd up | %s |\n| Slurm: %s array tasks, then the merge | %s |\n| total | %s |\n' \
    "$T_DAEMONS" "$SHARDS" "$T_SLURM" "$(since "$T0")"
