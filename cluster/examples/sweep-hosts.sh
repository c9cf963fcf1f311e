#!/bin/bash
# A hush sweep with Open MPI's mpirun on a list of hosts (no batch system).
#   bash cluster/examples/sweep-hosts.sh hosts.txt sweeps/beta_and_link.yaml
# hosts.txt: one line per machine, `name slots=1` (one rank per machine; each
# rank runs as many jobs at a time as the machine has cores). Every host needs
# the same hush build at the same path, passwordless ssh from this one, and
# the output directory, the sweep file and its world files at the same paths
# (a shared file system).
set -euo pipefail
hosts=${1:?usage: sweep-hosts.sh HOSTFILE SWEEP.yaml [OUT]}
sweep=${2:?usage: sweep-hosts.sh HOSTFILE SWEEP.yaml [OUT]}
out=${3:-$PWD/runs/sweep-$(basename "$sweep" .yaml)}
hush=${HUSH:-$PWD/build/app/hush}
ranks=$(grep -cv '^\s*\(#\|$\)' "$hosts")

"$hush" sweep "$sweep" --out "$out" --dry-run
mpirun --hostfile "$hosts" -n "$ranks" --map-by ppr:1:node -x HUSH_CACHE_DIR \
  "$hush" sweep "$sweep" --out "$out"
