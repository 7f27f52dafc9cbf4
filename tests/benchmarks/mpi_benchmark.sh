#!/usr/bin/env bash
# pois-mpi on one node (docs/performance.md, "MPI runs"):
#   bash tests/benchmarks/mpi_benchmark.sh BUILD_DIR [WORK_DIR]
# 1. Box2D Cart-Pole P-POIS (apps/manifests/paper/cartpole-ppois.toml, 50 iterations, most
#    episodes full length): one process with 1 thread against mpirun -n 2 with 1 thread
#    per rank; wall time of the whole run and the sum of sample_s, and the ratio.
# 2. Per algorithm family on 2 ranks: the time spent exchanging episodes (including the
#    wait for the slower rank) against the sampling time, and the bytes rank 0 sent for
#    the last batch.
# Prints the load average before each measurement: on a shared machine the ratios are
# only as good as the cores that were free.
set -euo pipefail
build=$1 work=${2:-/tmp/pois-mpi-benchmark}
if [[ $(id -u) -eq 0 ]]; then
  echo "running as root: OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (mpirun refuses root without them)"
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
mpirun=(mpirun --oversubscribe --mca btl self,vader)
manifests=$(cd "$(dirname "$0")/../../apps/manifests" && pwd)
rm -rf "$work"
mkdir -p "$work"
load() { cut -d' ' -f1-3 /proc/loadavg; }
column_sum() {  # DIR COLUMN
  awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i; next } { s += $c } END { printf "%.3f", s }' "$1/progress.csv"
}
last_wall() { awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "wall_s") c = i; next } { w = $c } END { printf "%.3f", w }' "$1/progress.csv"; }

echo "== Box2D Cart-Pole P-POIS, 50 iterations (load $(load))"
"$build/bin/pois" run "$manifests/paper/cartpole-ppois.toml" --out "$work/one" --quiet --set run.threads=1
echo "one process, 1 thread (load $(load)): wall $(last_wall "$work/one") s, sampling $(column_sum "$work/one" sample_s) s"
"${mpirun[@]}" -n 2 "$build/bin/pois-mpi" run "$manifests/paper/cartpole-ppois.toml" --out "$work/two" --quiet \
  --set run.threads=1 > "$work/two.log"
echo "mpirun -n 2, 1 thread each (load $(load)): wall $(last_wall "$work/two") s, sampling $(column_sum "$work/two" sample_s) s"
awk -v a="$(last_wall "$work/one")" -v b="$(last_wall "$work/two")" 'BEGIN { printf "ratio one process / 2 ranks: %.2f\n", a / b }'
cmp <(cut -d, -f1-7 "$work/one/progress.csv") <(cut -d, -f1-7 "$work/two/progress.csv") && echo "same progress.csv returns"

echo "== communication against sampling, 2 ranks x 1 thread"
family() {  # NAME MANIFEST [--set ...]
  local name=$1 manifest=$2
  shift 2
  "${mpirun[@]}" -n 2 "$build/bin/pois-mpi" run "$manifest" --out "$work/$name" "$@" --set run.threads=1 \
    > "$work/$name.log"
  local comm
  comm=$(grep '^communication:' "$work/$name.log")
  echo "$name (load $(load)): sampling $(column_sum "$work/$name" sample_s) s, offline $(column_sum "$work/$name" optimize_s) s; $comm"
}
family p-pois-box2d "$manifests/paper/cartpole-ppois.toml" --set run.iterations=20
family a-pois-box2d "$manifests/paper/cartpole-apois.toml" --set run.iterations=20
family a-pois-deep "$manifests/paper/cartpole-apois-deep.toml" --set run.iterations=3
family trpo-box2d "$manifests/paper/cartpole-trpo.toml" --set run.iterations=20
family ppo-box2d "$manifests/paper/cartpole-ppo.toml" --set run.iterations=20
family p-pois-swimmer "$manifests/paper/swimmer-ppois.toml" --set run.iterations=5
