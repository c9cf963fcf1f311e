#!/usr/bin/env bash
# Wall time of a sweep at 1 and 2 MPI ranks, side by side: the two in turn
# (1 2 1 2 ...) REPEATS times, each into a fresh output directory, one worker
# thread per rank (--threads 1) so that the ranks are the only parallelism.
# Checks that every run's results.csv is the same, byte for byte; prints each
# run, the medians, the speed-up and the parallel efficiency T1 / (2 T2).
#   bash bench/sweep_bench.sh [SWEEP.yaml] [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/.."
sweep=${1:-sweeps/beta_and_link.yaml}
repeats=${2:-3}
hush=./build/app/hush
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none

"$hush" sweep "$sweep" --out "$work/plan" --dry-run | tail -1
declare -a t1 t2
for ((k = 0; k < repeats; ++k)); do
  for ranks in 1 2; do
    out="$work/r${ranks}-$k"
    start=$(date +%s.%N)
    mpirun --oversubscribe -n "$ranks" "$hush" sweep "$sweep" --out "$out" --threads 1 --quiet \
      >/dev/null 2>"$work/stderr"
    seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')
    printf 'run %d, %d rank(s): %.2f s\n' "$k" "$ranks" "$seconds"
    if [ "$ranks" = 1 ]; then t1+=("$seconds"); else t2+=("$seconds"); fi
    cmp "$work/r1-0/results/results.csv" "$out/results/results.csv"
  done
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
m1=$(median "${t1[@]}")
m2=$(median "${t2[@]}")
jobs=$(($(wc -l <"$work/r1-0/results/results.csv") - 1))
awk -v m1="$m1" -v m2="$m2" -v jobs="$jobs" -v runs=$((2 * repeats)) 'BEGIN {
  printf "%d jobs; median wall time: 1 rank %.2f s, 2 ranks %.2f s; speed-up %.3f, ", jobs, m1, m2, m1 / m2
  printf "parallel efficiency %.3f; tables identical in all %d runs\n", m1 / (2 * m2), runs
}'
