#!/usr/bin/env bash
# `sweep dataset` on a real one-node Slurm cluster (tests/slurm/cluster.sh): plan a 4-shard
# dataset, submit its job array (`sweep dataset slurm --submit`, two tasks at a time), cancel
# task 2 while it waits, let the rest finish, resubmit what `sweep dataset status` lists, then
# check that `verify` passes and that the result equals a local render of the same spec
# (manifest contents: ids, seeds, files and checksums). Usage: dataset.sh SWEEP_BINARY SOURCE_DIR.
# Exit 0 pass, 77 skip (no Slurm installed), anything else fail. The cluster is always stopped.
set -euo pipefail

sweep=$1
src=$2
# scripts/sanitize preloads the ASan runtime for /usr/bin/python3's sake; Slurm's daemons, munge and
# dd are not instrumented and must not run under it (ASan aborts dd's aligned_alloc). The sanitized
# `sweep` finds its runtime through its RUNPATH.
unset LD_PRELOAD
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cluster=$here/cluster.sh
timeout=${SWEEP_SLURM_JOB_TIMEOUT:-300}
command -v sbatch >/dev/null && command -v slurmctld >/dev/null || { echo "SKIP: Slurm is not installed (tests/slurm/install.sh)"; exit 77; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/sweep-slurm-dataset.XXXXXX")
chmod 755 "$tmp"
started=
finish() {
    local rc=$?
    trap - EXIT
    [ -n "$started" ] && { "$cluster" stop "$tmp/cluster" || rc=1; }
    if [ "$rc" -eq 0 ]; then rm -rf "$tmp"; echo "slurm dataset: passed"; else echo "slurm dataset: FAILED (logs in $tmp)" >&2; fi
    exit "$rc"
}
trap finish EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

export SWEEP_SLURM_OWNER=$$  # a later run stops this cluster if this script dies without its trap
conf=$("$cluster" start "$tmp/cluster") || fail "cluster start"
started=1
eval "$conf"

cat > "$tmp/spec.json" <<JSON
{"scene": "$src/scenes/fish/fish.json",
 "set": ["film.resolution=[96,96]", "camera.sensor_width=0.00096"],
 "items": 8, "root_seed": 3, "spp": 8,
 "bokeh": {"choice": ["disc", "bowl", "clipped_bowl"]},
 "objects": {"yellow_fish": {"s": {"uniform": [-0.3, 0.3]}, "speed": {"uniform": [0, 40]},
                             "direction_deg": {"uniform": [0, 360]}, "raster": [{"uniform": [40, 56]}, {"uniform": [40, 56]}]}},
 "noise": {"gaussian_sigma": 0.001}}
JSON
"$sweep" dataset plan "$tmp/spec.json" -o "$tmp/ds" --shards 4 >/dev/null
"$sweep" dataset plan "$tmp/spec.json" -o "$tmp/local" --shards 1 >/dev/null

wait_empty() {  # until the job has no task left in squeue
    local j=$1 t0=$SECONDS
    while [ -n "$(squeue -h -j "$j" 2>/dev/null)" ]; do
        [ $((SECONDS - t0)) -lt "$timeout" ] || fail "job $j still in squeue after $timeout s"
        sleep 0.5
    done
}

out=$("$sweep" dataset slurm "$tmp/ds" --parallel 2 --time 00:10:00 --submit)
job=$(echo "$out" | sed -n 's/^submitted job \([0-9]*\).*/\1/p')
[ -n "$job" ] || fail "no job id in: $out"
scancel "${job}_2" || fail "scancel ${job}_2"
echo "submitted $job, cancelled ${job}_2"
wait_empty "$job"

status=$("$sweep" dataset status "$tmp/ds")
echo "$status"
echo "$status" | grep -q -- "--array=2 " || fail "status does not list shard 2 for resubmission"
array=$(echo "$status" | sed -n 's/.*--array=\([0-9,]*\) .*/\1/p')
job2=$(sbatch --parsable --array="$array" "$tmp/ds/slurm/render.sbatch")
job2=${job2%%;*}
wait_empty "$job2"
"$sweep" dataset status "$tmp/ds" | grep -q "8 of 8 items done" || fail "not complete after the resubmission"
"$sweep" dataset verify "$tmp/ds" || fail "verify"

"$sweep" dataset render "$tmp/local" --quiet
/usr/bin/python3 - "$tmp/ds" "$tmp/local" <<'PY'
import glob, json, sys
def contents(ds):
    out = {}
    for f in glob.glob(ds + "/manifest/shard-*.jsonl"):
        for line in open(f):
            j = json.loads(line)
            assert j["id"] not in out, "item listed twice"
            out[j["id"]] = (j["seed"], j["files"])
    return out
a, b = contents(sys.argv[1]), contents(sys.argv[2])
assert len(a) == 8 and a == b, "Slurm and local datasets differ"
print("slurm dataset: 8 items identical to the local render")
PY
ls "$tmp/ds/items" | grep -q '^\.tmp-' && fail "temporaries left in items/"
exit 0
