#!/usr/bin/env bash
# pois-mpi study on one node (docs/performance.md, "Studies over MPI ranks"):
#   bash tests/benchmarks/mpi_study_benchmark.sh BUILD_DIR [WORK_DIR] [RUNS] [ITERATIONS]
# A study of RUNS (default 8) equal-cost runs: P-POIS on the Box2D Cart-Pole
# (apps/manifests/paper/cartpole-ppois.toml: 100 episodes of at most 500 steps, most full
# length), ITERATIONS (default 30) iterations, one thread each: about 2 CPU s per run.
# Runs it with mpirun -n 1 and -n 2 into fresh directories and prints each wall time, the
# ratio, and the load average before each (on a shared machine the ratio is only as good
# as the cores that were free). The two final.csv files must agree but for time columns.
set -euo pipefail
build=$1 work=${2:-/tmp/pois-mpi-study-benchmark} runs=${3:-8} iterations=${4:-30}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun=(mpirun --oversubscribe --mca btl self,vader)
manifest=$(cd "$(dirname "$0")/../../apps/manifests" && pwd)/paper/cartpole-ppois.toml
rm -rf "$work"
mkdir -p "$work"
load() { cut -d' ' -f1-3 /proc/loadavg; }
printf '%s\n' '[study]' "seeds = $runs" "iterations = $iterations" \
  'set = ["run.threads=1"]' '' '[[figure]]' 'name = "cartpole"' \
  '  [[figure.curve]]' '  label = "P-POIS"' "  manifest = \"$manifest\"" > "$work/study.toml"
declare -A wall
for k in 1 2; do
  echo "== mpirun -n $k pois-mpi study: $runs runs of $iterations iterations (load $(load))"
  start=$(date +%s.%N)
  "${mpirun[@]}" -n "$k" "$build/bin/pois-mpi" study "$work/study.toml" --out "$work/ranks-$k" --no-png \
    > "$work/ranks-$k.log"
  wall[$k]=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.2f", e - s }')
  echo "wall ${wall[$k]} s; CPU $(awk -F, 'NR > 1 { s += $11 } END { printf "%.2f", s }' "$work/ranks-$k/final.csv") s"
done
awk -v a="${wall[1]}" -v b="${wall[2]}" 'BEGIN { printf "speed-up 2 ranks / 1 rank: %.2f\n", a / b }'
cmp <(cut -d, -f1-9 "$work/ranks-1/final.csv") <(cut -d, -f1-9 "$work/ranks-2/final.csv") &&
  echo "same final.csv but the time columns"
