#!/usr/bin/env bash
# Smoke test of the one-node Slurm cluster (tests/slurm/cluster.sh): a 4-task job array
# that writes one file per task, then a second array of `sleep 30` tasks where one pending
# and one running task are cancelled, the rest cancelled, and the cancelled indices
# resubmitted. Prints the state strings scontrol/squeue give at each step and the timings.
# Exit 0 pass, 77 skip (no Slurm: run tests/slurm/install.sh), anything else fail.
# The cluster is always stopped (trap), and its temp folder removed on success
# (kept on failure for its logs, unless SWEEP_SLURM_KEEP=0).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cluster=$here/cluster.sh
timeout=${SWEEP_SLURM_JOB_TIMEOUT:-60}

t_origin=$(date +%s%3N)
stamp() {
    local t=$(( $(date +%s%3N) - t_origin ))
    printf '%d.%03d' $((t / 1000)) $((t % 1000))
}
say() { echo "[$(stamp) s] $*"; }
fail() { echo "FAIL: $*" >&2; exit 1; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/sweep-slurm.XXXXXX")
# munged needs every folder above its socket searchable (mktemp -d makes 700).
chmod 755 "$tmp"
started=
finish() {
    local rc=$?
    trap - EXIT
    if [ -n "$started" ]; then
        local t
        t=$(date +%s%3N)
        "$cluster" stop "$tmp/cluster" || { echo "FAIL: cluster stop" >&2; rc=1; }
        say "cluster stopped ($(( $(date +%s%3N) - t )) ms)"
        local st=0
        "$cluster" status "$tmp/cluster" >/dev/null || st=$?
        [ "$st" -eq 3 ] || { echo "FAIL: daemons left after stop (status $st)" >&2; rc=1; }
    fi
    if [ "$rc" -eq 0 ]; then
        echo "smoke: 1 passed, 0 failed"
    elif [ "$rc" -ne 77 ]; then
        echo "smoke: 0 passed, 1 failed"
    fi
    if [ "$rc" -eq 0 ] || [ "${SWEEP_SLURM_KEEP:-1}" = 0 ]; then
        rm -rf "$tmp"
    else
        echo "smoke: logs kept in $tmp/cluster/log" >&2
    fi
    exit "$rc"
}
trap finish EXIT
trap 'exit 130' INT TERM

# ---- start
t=$(date +%s%3N)
rc=0
export SWEEP_SLURM_OWNER=$$  # a later run stops this cluster if this script dies without its trap
env_line=$("$cluster" start "$tmp/cluster") || rc=$?
[ "$rc" -eq 77 ] && { rm -rf "$tmp"; trap - EXIT; exit 77; }
started=1
[ "$rc" -eq 0 ] || fail "cluster start (exit $rc)"
eval "$env_line"
[ "$SLURM_CONF" = "$tmp/cluster/slurm.conf" ] || fail "start printed '$env_line'"
t_start=$(( $(date +%s%3N) - t ))
say "cluster up in $t_start ms: $(sinfo -h -o '%n %t %c CPUs')"

# task_states JOBID: one line "TASK STATE EXITCODE REASON" per record of the array
# (a pending remainder shows as one record whose TASK is a range such as 2-3).
task_states() {
    { scontrol -o show job "$1" 2>/dev/null || true; } | awk '{
        t = "-"; s = "-"; e = "-"; r = "-"
        for (i = 1; i <= NF; i++) {
            split($i, kv, "=")
            if (kv[1] == "ArrayTaskId") t = substr($i, 13)
            else if (kv[1] == "JobState") s = kv[2]
            else if (kv[1] == "ExitCode") e = kv[2]
            else if (kv[1] == "Reason") r = kv[2]
        }
        print t, s, e, r
    }' | sort -n
}

# state_of JOBID TASK: the JobState of one task.
state_of() {
    # Empty when Slurm has no record of the task ("Job J_T not found", exit 1).
    { scontrol -o show job "$1_$2" 2>/dev/null || true; } | tr ' ' '\n' | sed -n 's/^JobState=//p' | head -n 1
}

# wait_gone JOBID: until squeue lists no pending/running/completing task of it.
wait_gone() {
    local deadline=$(( $(date +%s) + timeout ))
    while [ -n "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]; do
        [ "$(date +%s)" -lt "$deadline" ] || { squeue -r -j "$1" >&2; fail "job $1 not done after $timeout s"; }
        sleep 0.2
    done
}

# wait_state JOBID TASK STATE
wait_state() {
    local deadline=$(( $(date +%s) + timeout ))
    until [ "$(state_of "$1" "$2")" = "$3" ]; do
        [ "$(date +%s)" -lt "$deadline" ] || { task_states "$1" >&2; fail "task $1_$2 not $3 after $timeout s"; }
        sleep 0.2
    done
}

show() {
    echo "    scontrol (task state exit reason):"
    task_states "$1" | sed 's/^/      /'
    echo "    squeue -r -t all -o '%i %T %t':"
    squeue -h -r -t all -j "$1" -o '%i %T %t' | sed 's/^/      /'
}

# ---- 1: a 4-task array writing one file each
out=$tmp/out
mkdir -p "$out" "$tmp/joblog"
t=$(date +%s%3N)
job=$(sbatch --parsable --array=0-3 --chdir="$tmp" \
      --output="$tmp/joblog/a-%A_%a.out" --error="$tmp/joblog/a-%A_%a.err" \
      --wrap "echo \$SLURM_ARRAY_TASK_ID > $out/\$SLURM_ARRAY_TASK_ID")
job=${job%%;*}
say "submitted array $job (0-3)"
wait_gone "$job"
t_array=$(( $(date +%s%3N) - t ))
say "array $job done in $t_array ms"
show "$job"
for i in 0 1 2 3; do
    [ -f "$out/$i" ] || fail "task $i wrote no $out/$i"
    [ "$(cat "$out/$i")" = "$i" ] || fail "$out/$i holds '$(cat "$out/$i")'"
    s=$(state_of "$job" "$i")
    [ "$s" = COMPLETED ] || fail "task ${job}_$i is '$s', not COMPLETED"
done
say "4 files ok, 4 tasks COMPLETED"

# ---- 2: cancel one pending and one running task of a sleep array
# With N CPUs, tasks 0..N-1 run and the rest wait (Reason=Resources), pending tasks
# sharing one record whose ArrayTaskId is a range ("2-3").
t=$(date +%s%3N)
job2=$(sbatch --parsable --array=0-3 --chdir="$tmp" \
       --output="$tmp/joblog/b-%A_%a.out" --wrap 'sleep 30')
job2=${job2%%;*}
say "submitted array $job2 (0-3 of sleep 30)"
wait_state "$job2" 0 RUNNING
wait_state "$job2" 1 RUNNING
s=$(state_of "$job2" 2)
[ "$s" = PENDING ] || fail "task ${job2}_2 is '$s', expected PENDING behind 0 and 1 on $(sinfo -h -o %c) CPUs"
say "tasks 0, 1 RUNNING, 2 PENDING"
show "$job2"

# A PENDING task that is cancelled is only dropped from the array's pending range:
# Slurm 22.05 keeps no record of it (scontrol: "Job J_2 not found", squeue: no line,
# nothing in jobcomp), so a test must not wait for a CANCELLED state there.
scancel "${job2}_2"
deadline=$(( $(date +%s) + timeout ))
while :; do
    s=$(state_of "$job2" 2)
    [ -z "$s" ] || [ "$s" = CANCELLED ] && break
    [ "$(date +%s)" -lt "$deadline" ] || fail "task ${job2}_2 still '$s' after scancel"
    sleep 0.2
done
say "scancel ${job2}_2 (pending): ${s:-no record (scontrol: $(scontrol show job "${job2}_2" 2>&1 | head -n 1))}"

# A RUNNING task that is cancelled gets SIGTERM and ends CANCELLED, ExitCode 0:15.
scancel "${job2}_0"
wait_state "$job2" 0 CANCELLED
say "scancel ${job2}_0 (running): $(state_of "$job2" 0)"
show "$job2"
for i in 1 3; do
    s=$(state_of "$job2" "$i")
    case "$s" in RUNNING|PENDING) ;; *) fail "task ${job2}_$i is '$s' after cancelling 0 and 2" ;; esac
done

# The whole array: the running task and the pending remainder end CANCELLED.
scancel "$job2"
wait_gone "$job2"
t_cancel=$(( $(date +%s%3N) - t ))
say "scancel $job2 (the rest): gone from squeue ${t_cancel} ms after submit"
show "$job2"
for i in 0 1 3; do
    s=$(state_of "$job2" "$i")
    [ "$s" = CANCELLED ] || fail "task ${job2}_$i is '$s', not CANCELLED"
done
s=$(state_of "$job2" 2)
[ -z "$s" ] || [ "$s" = CANCELLED ] || fail "task ${job2}_2 is '$s'"

# ---- 3: resubmit the cancelled indices (as a dataset test resubmits what is missing)
t=$(date +%s%3N)
job3=$(sbatch --parsable --array=0,2 --chdir="$tmp" \
       --output="$tmp/joblog/c-%A_%a.out" \
       --wrap "echo again \$SLURM_ARRAY_TASK_ID > $out/again-\$SLURM_ARRAY_TASK_ID")
job3=${job3%%;*}
wait_gone "$job3"
for i in 0 2; do
    [ "$(cat "$out/again-$i" 2>/dev/null)" = "again $i" ] || fail "resubmitted task $i wrote nothing"
    [ "$(state_of "$job3" "$i")" = COMPLETED ] || fail "resubmitted task ${job3}_$i not COMPLETED"
done
t_resub=$(( $(date +%s%3N) - t ))
say "resubmitted --array=0,2 as $job3: done in $t_resub ms"

echo "    jobcomp.txt (JobState per finished job):"
sed -n 's/.*JobId=\([^ ]*\).*JobState=\([^ ]*\).*/      \1 \2/p' "$tmp/cluster/log/jobcomp.txt" | head -n 20

say "timings: start ${t_start} ms, 4-task array ${t_array} ms, cancel demo ${t_cancel} ms, resubmit ${t_resub} ms"
