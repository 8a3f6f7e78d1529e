#!/usr/bin/env bash
# Installs the single-node Slurm test cluster's packages (Debian 12: Slurm 22.05 + munge)
# with --no-install-recommends, only if missing. The packages' maintainer scripts would
# try to start munge/slurmctld/slurmd as services; a temporary policy-rc.d that exits 101
# forbids that (the test harness starts its own daemons from tests/slurm/cluster.sh).
# Needs root (CI and the dev machines run as root). Exit 0 if everything is already there.
set -euo pipefail

pkgs=(slurmctld slurmd slurm-client munge)

missing=()
for p in "${pkgs[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
        missing+=("$p")
    fi
done
if [ ${#missing[@]} -eq 0 ]; then
    echo "slurm install: ${pkgs[*]} already installed"
    exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
    echo "slurm install: need root to install ${missing[*]}" >&2
    exit 1
fi

policy=/usr/sbin/policy-rc.d
had_policy=
if [ -e "$policy" ]; then
    had_policy=$(mktemp)
    cp -p "$policy" "$had_policy"
fi
restore() {
    if [ -n "$had_policy" ]; then
        cp -p "$had_policy" "$policy"; rm -f "$had_policy"
    else
        rm -f "$policy"
    fi
}
trap restore EXIT
printf '#!/bin/sh\nexit 101\n' > "$policy"
chmod 755 "$policy"

export DEBIAN_FRONTEND=noninteractive
# Wait for another apt/dpkg run (rather than failing at once on its lock).
apt=(apt-get -y -q -o DPkg::Lock::Timeout=300)
t0=$(date +%s)
# The package lists may be missing or stale on a fresh machine: update once if the
# install cannot find the packages.
if ! "${apt[@]}" install --no-install-recommends "${missing[@]}"; then
    "${apt[@]}" update
    "${apt[@]}" install --no-install-recommends "${missing[@]}"
fi
echo "slurm install: installed ${missing[*]} in $(( $(date +%s) - t0 )) s"
