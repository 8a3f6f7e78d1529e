#!/usr/bin/env bash
# A real one-node Slurm cluster (munged + slurmctld + slurmd, as root, no systemd) whose
# every file lives in one folder, for Sweep's tests.
#
#   eval "$(tests/slurm/cluster.sh start DIR)"   # start (or reuse) it; prints the export
#   tests/slurm/cluster.sh status DIR            # exit 0 running, 3 stopped, 1 partly up
#   tests/slurm/cluster.sh stop DIR              # cancel jobs, stop daemons, wait
#
# `start` prints exactly one line on stdout, `export SLURM_CONF=DIR/slurm.conf`; progress
# and errors go to stderr. Every Slurm client (sbatch, squeue, scontrol, scancel, sinfo)
# finds the cluster through SLURM_CONF, and the munge socket through that file's AuthInfo,
# so nothing under /etc/slurm or /etc/munge is read or written.
#
# DIR layout: slurm.conf, munge/ (key, socket, pid, log, seed), state/ (slurmctld),
# spool/ (slurmd), run/ (pid files), log/ (slurmctld.log, slurmd.log, jobcomp.txt).
#
# Environment: SWEEP_SLURM_PORT (default 6817) is slurmctld's port, slurmd takes the next
# one; SWEEP_SLURM_TIMEOUT (default 60) bounds the wait for the node to turn idle;
# SWEEP_SLURM_OWNER (a test script's $$) is recorded in DIR/owner.pid: a later `start` stops
# any cluster whose recorded owner has died (a test killed by a timeout or SIGKILL never ran
# its trap, and its daemons would hold the port and fail every later run).
# Exit 77 (skip) when the Slurm or munge binaries are missing (tests/slurm/install.sh).
set -euo pipefail

here=$(cd "${BASH_SOURCE[0]%/*}" && pwd)
template=$here/slurm.conf.in

usage() {
    echo "usage: $0 start|stop|status DIR" >&2
    exit 2
}

log() { echo "cluster.sh: $*" >&2; }
die() { log "error: $*"; exit 1; }

need_binaries() {
    local b missing=()
    for b in munged slurmctld slurmd sinfo sbatch squeue scontrol scancel; do
        command -v "$b" >/dev/null 2>&1 || missing+=("$b")
    done
    if [ ${#missing[@]} -gt 0 ]; then
        echo "SKIP: Slurm not installed (missing ${missing[*]}; run tests/slurm/install.sh)" >&2
        exit 77
    fi
}

now_ms() { date +%s%3N; }

# pid_alive PIDFILE NAME: prints the pid if the file names a live process called NAME.
pid_alive() {
    local pid comm
    [ -s "$1" ] || return 1
    { read -r pid < "$1"; } 2>/dev/null || return 1
    pid=${pid//[!0-9]/}
    [ -n "$pid" ] || return 1
    { read -r comm < "/proc/$pid/comm"; } 2>/dev/null || return 1
    [ "$comm" = "$2" ] || return 1
    is_zombie "$pid" && return 1
    echo "$pid"
}

# The daemons, in start order: name and pid file.
daemons() {
    echo "munged $dir/munge/munged.pid"
    echo "slurmctld $dir/run/slurmctld.pid"
    echo "slurmd $dir/run/slurmd.pid"
}

# Counts the live daemons of DIR.
count_alive() {
    local n=0 name pf
    while read -r name pf; do
        pid_alive "$pf" "$name" >/dev/null && n=$((n + 1))
    done < <(daemons)
    echo "$n"
}

tail_logs() {
    local f
    for f in "$dir/munge/munged.log" "$dir/log/slurmctld.log" "$dir/log/slurmd.log" \
             "$dir/log/munged.out" "$dir/log/slurmctld.out" "$dir/log/slurmd.out"; do
        if [ -s "$f" ]; then
            echo "---- tail of $f" >&2
            tail -n 20 "$f" >&2
        fi
    done
}

fail_start() {
    log "error: $*"
    tail_logs
    log "stopping what did start"
    do_stop >&2 || true
    exit 1
}

port_busy() {
    # A connect that succeeds means something listens there already.
    (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
}

# Pids of every Slurm or munge daemon (and slurmstepd) on the machine.
daemon_pids() {
    local c p comm
    for c in /proc/[0-9]*/comm; do
        p=${c#/proc/}; p=${p%/comm}
        { read -r comm < "$c"; } 2>/dev/null || continue
        case "$comm" in
            slurmstepd|slurmd|slurmctld|munged) echo "$p" ;;
        esac
    done
}

# Processes started by this cluster's daemons carry SWEEP_SLURM_DIR=DIR in their
# environment (slurmstepd inherits slurmd's); prints their pids.
marked_pids() {
    local p
    for p in $(daemon_pids); do
        if grep -qzxF "SWEEP_SLURM_DIR=$dir" "/proc/$p/environ" 2>/dev/null; then
            echo "$p"
        fi
    done
}

# The SWEEP_SLURM_DIR of every running Sweep test daemon, once each.
marked_dirs() {
    local p
    for p in $(daemon_pids); do
        # A daemon may exit between the listing and the read: not an error.
        { tr '\0' '\n' < "/proc/$p/environ"; } 2>/dev/null | sed -n 's/^SWEEP_SLURM_DIR=//p' || true
    done | sort -u
}

# Stops the clusters of other folders whose recorded owner (DIR/owner.pid) is dead, or whose
# folder is gone. A cluster started by hand records no owner and is left alone.
reap_orphans() {
    local other owner
    while read -r other; do
        [ -n "$other" ] && [ "$other" != "$dir" ] || continue
        if [ -d "$other" ]; then
            [ -s "$other/owner.pid" ] || continue
            owner=$(tr -dc 0-9 < "$other/owner.pid")
            [ -n "$owner" ] && [ -d "/proc/$owner" ] && continue
        fi
        log "stopping the orphaned cluster in $other (its owner has exited)"
        if [ -d "$other" ]; then
            ( dir=$other; do_stop ) >&2 || true
        else
            ( dir=$other; for p in $(marked_pids); do kill -KILL "$p" 2>/dev/null || true; done )
        fi
    done < <(marked_dirs)
}

do_start() {
    local t0 t1 cpus mem_kb mem_mb port sport key name pf state i

    t0=$(now_ms)
    mkdir -p "$dir"
    dir=$(cd "$dir" && pwd -P)
    case "$dir" in
        *[!A-Za-z0-9._/+-]*) die "DIR must be a plain path (letters, digits, . _ / + -): $dir" ;;
    esac
    export SLURM_CONF=$dir/slurm.conf

    case "$(count_alive)" in
        3)
            if [ "$(sinfo -h -n localhost -o %t 2>/dev/null)" = idle ] ||
               sinfo -h -n localhost -o %t 2>/dev/null | grep -qE '^(alloc|mix)'; then
                log "cluster in $dir already running"
                echo "export SLURM_CONF=$SLURM_CONF"
                return 0
            fi
            log "cluster in $dir is up but its node is not usable: restarting it"
            do_stop >&2
            ;;
        0) ;;
        *)
            log "cluster in $dir is partly up: restarting it"
            do_stop >&2
            ;;
    esac

    if [ -n "${SWEEP_SLURM_OWNER:-}" ]; then
        echo "$SWEEP_SLURM_OWNER" > "$dir/owner.pid"
    else
        rm -f "$dir/owner.pid"
    fi
    reap_orphans

    port=${SWEEP_SLURM_PORT:-6817}
    sport=$((port + 1))
    for i in "$port" "$sport"; do
        port_busy "$i" && die "port $i on 127.0.0.1 is in use (another cluster? set SWEEP_SLURM_PORT)"
    done

    # munged wants every folder above its socket searchable by all (o+x): mktemp -d
    # makes 700 folders, so say so rather than let munged fail.
    local up=$dir
    while [ "$up" != / ] && [ -n "$up" ]; do
        up=$(dirname "$up")
        if [ -n "$(find "$up" -maxdepth 0 ! -perm -o+x)" ]; then
            die "folder $up is not searchable by others (o+x), which munged requires for its socket: chmod o+x it or pick another DIR"
        fi
    done

    # The daemons refuse group/other-writable folders on the paths they use: 755 folders.
    mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/run" "$dir/log"
    chmod 755 "$dir" "$dir/munge" "$dir/state" "$dir/spool" "$dir/run" "$dir/log"

    key=$dir/munge/munge.key
    if [ ! -s "$key" ]; then
        ( umask 077; dd if=/dev/urandom of="$key" bs=1024 count=1 status=none )
    fi
    chmod 600 "$key"

    # CPUs as this process may use them (not OMP_NUM_THREADS's view); the memory with a
    # margin, since slurmd drains a node that has less than RealMemory.
    cpus=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)
    mem_kb=$(awk '/^MemTotal:/ { print $2 }' /proc/meminfo)
    mem_mb=$(( mem_kb / 1024 * 9 / 10 ))
    [ "$mem_mb" -ge 100 ] || mem_mb=100

    [ -r "$template" ] || die "missing template $template"
    sed -e "s|@DIR@|$dir|g" -e "s|@CPUS@|$cpus|g" -e "s|@REAL_MEMORY@|$mem_mb|g" \
        -e "s|@CTLD_PORT@|$port|g" -e "s|@SLURMD_PORT@|$sport|g" \
        "$template" > "$dir/slurm.conf.tmp"
    mv "$dir/slurm.conf.tmp" "$dir/slurm.conf"
    chmod 644 "$dir/slurm.conf"

    export SWEEP_SLURM_DIR=$dir
    log "starting munged, slurmctld, slurmd in $dir ($cpus CPUs, RealMemory=$mem_mb MiB, port $port)"

    munged --key-file="$key" --socket="$dir/munge/munge.socket.2" \
        --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
        --seed-file="$dir/munge/munged.seed" \
        > "$dir/log/munged.out" 2>&1 < /dev/null ||
        fail_start "munged did not start"
    for ((i = 0; i < 100; i++)); do
        [ -S "$dir/munge/munge.socket.2" ] && pid_alive "$dir/munge/munged.pid" munged >/dev/null && break
        sleep 0.1
    done
    [ -S "$dir/munge/munge.socket.2" ] || fail_start "munged made no socket in 10 s"
    if command -v munge >/dev/null && command -v unmunge >/dev/null; then
        munge -S "$dir/munge/munge.socket.2" -n | unmunge -S "$dir/munge/munge.socket.2" >/dev/null 2>&1 ||
            fail_start "munge credential round trip failed"
    fi

    # Both daemonize themselves (and write their pid files); -c: a fresh state each start.
    slurmctld -c > "$dir/log/slurmctld.out" 2>&1 < /dev/null || fail_start "slurmctld did not start"
    slurmd -N localhost > "$dir/log/slurmd.out" 2>&1 < /dev/null || fail_start "slurmd did not start"

    local timeout=${SWEEP_SLURM_TIMEOUT:-60}
    local deadline=$(( $(date +%s) + timeout ))
    state=
    while :; do
        state=$(sinfo -h -n localhost -o %t 2>/dev/null || true)
        [ "$state" = idle ] && break
        while read -r name pf; do
            pid_alive "$pf" "$name" >/dev/null || fail_start "$name died during start (node state '${state:-none}')"
        done < <(daemons)
        [ "$(date +%s)" -lt "$deadline" ] ||
            fail_start "node not idle after ${timeout} s (sinfo says '${state:-nothing}')"
        sleep 0.2
    done
    t1=$(now_ms)
    log "node idle after $(( (t1 - t0) / 1000 )).$(printf %03d $(( (t1 - t0) % 1000 ))) s"
    echo "export SLURM_CONF=$SLURM_CONF"
}

is_zombie() {
    local stat
    { read -r stat < "/proc/$1/stat"; } 2>/dev/null || return 1
    stat=${stat##*) }
    [ "${stat%% *}" = Z ]
}

# stop_one NAME PIDFILE: SIGTERM, wait up to 20 s, then SIGKILL.
stop_one() {
    local name=$1 pf=$2 pid i
    pid=$(pid_alive "$pf" "$name") || { rm -f "$pf"; return 0; }
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < 200; i++)); do
        [ -d "/proc/$pid" ] || break
        # A zombie is gone as far as the cluster is concerned.
        is_zombie "$pid" && break
        sleep 0.1
    done
    if [ -d "/proc/$pid" ] && ! is_zombie "$pid"; then
        log "$name ($pid) ignored SIGTERM for 20 s: SIGKILL"
        kill -KILL "$pid" 2>/dev/null || true
        sleep 0.2
    fi
    rm -f "$pf"
}

do_stop() {
    local t0 t1 ids i p left
    t0=$(now_ms)
    [ -d "$dir" ] || { log "no cluster in $dir: nothing to stop"; return 0; }
    dir=$(cd "$dir" && pwd -P)
    export SLURM_CONF=$dir/slurm.conf

    # Jobs first: slurmstepd and the job's processes outlive slurmd otherwise.
    if pid_alive "$dir/run/slurmctld.pid" slurmctld >/dev/null &&
       pid_alive "$dir/run/slurmd.pid" slurmd >/dev/null; then
        ids=$(squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ' || true)
        if [ -n "${ids// /}" ]; then
            log "cancelling jobs $ids"
            # shellcheck disable=SC2086
            scancel $ids 2>/dev/null || true
            for ((i = 0; i < 150; i++)); do
                [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break
                sleep 0.2
            done
        fi
    fi

    stop_one slurmd "$dir/run/slurmd.pid"
    stop_one slurmctld "$dir/run/slurmctld.pid"
    stop_one munged "$dir/munge/munged.pid"

    # Whatever the daemons left (a slurmstepd of a job that would not die, say).
    left=$(marked_pids | tr '\n' ' ')
    if [ -n "${left// /}" ]; then
        log "killing leftover processes $left"
        for p in $left; do kill -KILL "$p" 2>/dev/null || true; done
        sleep 0.2
    fi
    t1=$(now_ms)
    log "stopped in $(( (t1 - t0) / 1000 )).$(printf %03d $(( (t1 - t0) % 1000 ))) s"
}

do_status() {
    local name pf pid n=0
    [ -d "$dir" ] || { echo "no cluster in $dir"; return 3; }
    dir=$(cd "$dir" && pwd -P)
    export SLURM_CONF=$dir/slurm.conf
    while read -r name pf; do
        if pid=$(pid_alive "$pf" "$name"); then
            echo "$name: running (pid $pid)"
            n=$((n + 1))
        else
            echo "$name: stopped"
        fi
    done < <(daemons)
    if pid_alive "$dir/run/slurmctld.pid" slurmctld >/dev/null; then
        echo "node: $(sinfo -h -n localhost -o '%n %t %c CPUs' 2>/dev/null || echo unknown)"
        echo "jobs: $(squeue -h 2>/dev/null | wc -l)"
    fi
    echo "SLURM_CONF=$SLURM_CONF"
    case $n in
        3) return 0 ;;
        0) return 3 ;;
        *) return 1 ;;
    esac
}

[ $# -eq 2 ] || usage
cmd=$1
dir=$2
[ -n "$dir" ] || usage
case "$dir" in /*) ;; *) dir=$PWD/$dir ;; esac

case "$cmd" in
    start)  need_binaries; do_start ;;
    stop)   need_binaries; do_stop ;;
    status) need_binaries; do_status ;;
    *) usage ;;
esac
