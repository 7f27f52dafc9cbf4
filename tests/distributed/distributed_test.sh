#!/usr/bin/env bash
# The MPI tests of pois-mpi against pois (tests/distributed/CMakeLists.txt runs each mode):
#   identity BIN WORK MANIFEST RANKS [--set ...]   pois run (2 threads) vs mpirun -n K pois-mpi run
#                                                  (1 thread) for each K in RANKS ("1 2 3"):
#                                                  progress.csv but its timing columns, the last
#                                                  checkpoint but wall_s, summary.json's parameters
#   resume   BIN WORK MANIFEST                     SIGTERM to mpirun -n 2 mid-run, resume with
#                                                  -n 3 and -n 1, equal to an uninterrupted pois run
#   failure  BIN WORK MANIFEST                     rank 1's plugin throws: every rank stops
#                                                  in iteration 3 (time-limited), exit 1, rank 1 and the error
#                                                  named, summary.json "failed", checkpoints whole
#   sweep    BIN WORK MANIFEST                     pois sweep vs mpirun -n 2 pois-mpi sweep: same aggregate.csv
#   signal   BIN WORK MANIFEST                     SIGTERM to rank 1 only: rank 0 reports signal 15 and
#                                                  mpirun exits 143, the run resumable
#   study    BIN WORK MANIFEST                     pois study vs mpirun -n 2 pois-mpi study: the same files but
#                                                  time columns; a failing run recorded while the others go on;
#                                                  SIGKILL to rank 1 mid-study loses no finished run, and
#                                                  -n 3 continues it
# mpirun as root (CI) needs OMPI_ALLOW_RUN_AS_ROOT*; --oversubscribe lets 3 ranks share 2 cores.
set -euo pipefail
mode=$1 bin=$2 work=$3 manifest=$4
shift 4
if [[ $(id -u) -eq 0 ]]; then
  echo "running as root: OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (mpirun refuses root without them)"
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
# One node, shared memory only (no network interfaces probed).
mpirun=(mpirun --oversubscribe --mca btl self,vader)
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# progress.csv without the timing columns (wall_s, sample_s, optimize_s).
results() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i != "wall_s" && $i != "sample_s" && $i != "optimize_s") keep[i] = 1 }
           { line = ""; for (i = 1; i <= NF; ++i) if (i in keep) line = line $i ","; print line }' "$1/progress.csv"
}
# The last checkpoint without its wall time and checksum line (which covers the wall time).
last_checkpoint() {
  local c
  c=$(ls "$1"/checkpoints/iteration-*.ckpt | sort -t- -k2 -n | tail -n 1)
  grep -v -e '^wall_s ' -e '^end ' "$c"
}
parameters() { sed -n '/"parameters"/,/]/p' "$1/summary.json"; }
same_run() {  # reference candidate
  cmp <(results "$1") <(results "$2") || { diff <(results "$1") <(results "$2") | head -n 6 >&2; fail "$2/progress.csv differs from $1"; }
  cmp <(last_checkpoint "$1") <(last_checkpoint "$2") || fail "$2's last checkpoint differs from $1's"
  cmp <(parameters "$1") <(parameters "$2") || fail "$2's final parameters differ from $1's"
  grep -q '"status": "complete"' "$2/summary.json" || fail "$2 is not complete"
}

case $mode in
  identity)
    ranks=$1
    shift
    "$bin/pois" run "$manifest" --out "$work/single" --quiet "$@" --set run.threads=2
    for k in $ranks; do
      "${mpirun[@]}" -n "$k" "$bin/pois-mpi" run "$manifest" --out "$work/ranks-$k" "$@" --set run.threads=1 \
        > "$work/ranks-$k.log"
      grep -q "$k rank" "$work/ranks-$k.log" || [[ $k == 1 ]] || fail "the progress lines do not show $k ranks"
      same_run "$work/single" "$work/ranks-$k"
      echo "ok: $k rank(s) = one process"
    done
    ;;
  resume)
    sets=(--set run.iterations=30 --set run.checkpoint_every=1)
    "$bin/pois" run "$manifest" --out "$work/single" --quiet "${sets[@]}"
    "${mpirun[@]}" -n 2 "$bin/pois-mpi" run "$manifest" --out "$work/split" --quiet "${sets[@]}" &
    pid=$!
    # SIGTERM once a few iterations are written (header + 3 rows).
    for _ in $(seq 600); do
      [[ -f $work/split/progress.csv && $(wc -l < "$work/split/progress.csv") -ge 4 ]] && break
      sleep 0.1
    done
    kill -TERM "$pid"
    rc=0
    wait "$pid" || rc=$?
    [[ $rc -ne 0 ]] || fail "mpirun exited 0 after SIGTERM"
    grep -q '"status": "interrupted"' "$work/split/summary.json" || fail "the interrupted run is not marked interrupted"
    rows=$(($(wc -l < "$work/split/progress.csv") - 1))
    [[ $rows -lt 30 ]] || fail "the run finished before the signal"
    echo "ok: interrupted after $rows iterations"
    # Continue on 3 ranks for a while, then finish on 1.
    "${mpirun[@]}" -n 3 "$bin/pois-mpi" resume "$work/split" --quiet --set run.iterations=$((rows + 4))
    "${mpirun[@]}" -n 1 "$bin/pois-mpi" resume "$work/split" --quiet --set run.iterations=30
    same_run "$work/single" "$work/split"
    echo "ok: resumed on 3 then 1 ranks = uninterrupted"
    # Nothing left to run: every rank refuses during setup, with exit 2 and no MPI_Abort.
    rc=0
    "${mpirun[@]}" -n 2 "$bin/pois-mpi" resume "$work/split" > "$work/done.log" 2> "$work/done-err.log" || rc=$?
    [[ $rc -eq 2 ]] || fail "resuming a finished run: exit code $rc, not 2"
    grep -q "already has 30 iterations" "$work/done-err.log" || fail "the refusal does not give the run's length"
    ! grep -q "MPI_ABORT" "$work/done-err.log" || fail "the refusal aborted MPI_COMM_WORLD"
    ! grep -q "resuming" "$work/done.log" || fail "a refused resume announced itself"
    echo "ok: a finished run's resume is refused on every rank"
    ;;
  failure)
    sets=(--set run.checkpoint_every=1 --set run.iterations=10 --set environment.fail_rank=1
          --set environment.fail_after=17 --set run.threads=1 --set run.lanes=1)
    rc=0
    timeout 120 "${mpirun[@]}" -n 3 "$bin/pois-mpi" run "$manifest" --out "$work/run" "${sets[@]}" \
      > "$work/out.log" 2> "$work/err.log" || rc=$?
    cat "$work/err.log"
    [[ $rc -ne 124 ]] || fail "a rank hung (timeout)"
    [[ $rc -eq 1 ]] || fail "exit code $rc, not 1"
    grep -q "rank 1: .*failing on purpose" "$work/err.log" || fail "the error does not name rank 1 and its error"
    grep -q '"status": "failed"' "$work/run/summary.json" || fail "summary.json does not record the failure"
    grep -q "rank 1" "$work/run/summary.json" || fail "summary.json does not name rank 1"
    for c in "$work"/run/checkpoints/*.ckpt; do
      tail -n 1 "$c" | grep -q '^end ' || fail "$c is not whole"
    done
    ls "$work"/run/checkpoints/*.ckpt > /dev/null || fail "no checkpoint before the failure"
    echo "ok: rank 1's failure stopped every rank"
    ;;
  update-failure)
    # Rank 1's critic throws inside a fit round of iteration 4 while ranks 0 and 2 wait for
    # it in the round's ordered sum: no agreement is possible, so the rank ends every rank.
    sets=(--set run.checkpoint_every=1 --set run.iterations=10 --set run.threads=1
          --set value_function.plugin=mpitest --set value_function.component=rank-failing-critic
          --set value_function.fail_rank=1 --set value_function.fail_after=3)
    rc=0
    timeout 120 "${mpirun[@]}" -n 3 "$bin/pois-mpi" run "$manifest" --out "$work/run" "${sets[@]}" \
      > "$work/out.log" 2> "$work/err.log" || rc=$?
    cat "$work/err.log"
    [[ $rc -ne 124 ]] || fail "a rank hung (timeout)"
    [[ $rc -eq 1 ]] || fail "exit code $rc, not 1"
    grep -q "rank 1: .*rank-failing-critic: failing on purpose in fit 3" "$work/err.log" ||
      fail "the error does not name rank 1 and its error"
    ls "$work"/run/checkpoints/*.ckpt > /dev/null || fail "no checkpoint before the failure"
    for c in "$work"/run/checkpoints/*.ckpt; do
      tail -n 1 "$c" | grep -q '^end ' || fail "$c is not whole"
    done
    echo "ok: rank 1's failure inside a collective update stopped every rank"
    ;;
  sweep)
    "$bin/pois" sweep "$manifest" --seeds 3 --jobs 2 --out "$work/processes" "$@" > /dev/null
    "${mpirun[@]}" -n 2 "$bin/pois-mpi" sweep "$manifest" --seeds 3 --out "$work/ranks" "$@"
    cmp "$work/processes/aggregate.csv" "$work/ranks/aggregate.csv" || fail "aggregate.csv differs"
    for s in 1 2 3; do same_run "$work/processes/seed-$s" "$work/ranks/seed-$s"; done
    echo "ok: pois-mpi sweep = pois sweep"
    ;;
  signal)
    # The signal reaches one rank; the ranks agree on stopping at the end of the iteration
    # and on which signal asked, so rank 0 reports it and every rank exits 128 + 15.
    "${mpirun[@]}" -n 2 "$bin/pois-mpi" run "$manifest" --out "$work/run" --set run.iterations=30 \
      --set run.checkpoint_every=1 > "$work/out.log" 2> "$work/err.log" &
    pid=$!
    for _ in $(seq 600); do
      [[ -f $work/run/progress.csv && $(wc -l < "$work/run/progress.csv") -ge 3 ]] && break
      sleep 0.1
    done
    rank1=""
    for p in $(pgrep -f "pois-mpi run $manifest"); do
      tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1' && rank1=$p
    done
    [[ -n $rank1 ]] || fail "rank 1's process not found"
    kill -TERM "$rank1"
    rc=0
    timeout 120 tail --pid="$pid" -f /dev/null || fail "mpirun did not end after rank 1's SIGTERM"
    wait "$pid" || rc=$?
    cat "$work/out.log" "$work/err.log"
    [[ $rc -eq 143 ]] || fail "exit code $rc, not 143 (128 + SIGTERM)"
    grep -q "interrupted by signal 15 after iteration" "$work/out.log" || fail "rank 0 does not report signal 15"
    grep -q '"status": "interrupted"' "$work/run/summary.json" || fail "summary.json is not interrupted"
    echo "ok: SIGTERM to rank 1 is reported by rank 0 as signal 15, exit 143"
    ;;
  study)
    # Two curves of the walk (MANIFEST), 3 seeds each, slow enough (sleep_ms) to be killed mid-run.
    printf '%s\n' '[study]' 'seeds = 3' 'iterations = 6' 'bootstrap_samples = 2000' \
      'set = ["run.threads=1", "environment.sleep_ms=15"]' '' '[[figure]]' 'name = "walk"' 'random = -50' \
      'reference = 0' '  [[figure.curve]]' '  label = "delta 0.4"' "  manifest = \"$manifest\"" \
      '  [[figure.curve]]' '  label = "delta 0.2"' "  manifest = \"$manifest\"" '  set = ["algorithm.delta=0.2"]' \
      > "$work/study.toml"
    # Everything but the time columns of final.csv (wall_s, cpu_s: the last two).
    same_study() {
      cmp <(cut -d, -f1-9 "$1/final.csv") <(cut -d, -f1-9 "$2/final.csv") || fail "$2/final.csv differs from $1's"
      local f c s
      for f in statistics.csv pairs.csv power.csv aggregate-scores.csv walk/delta-0-4/aggregate.csv \
        walk/delta-0-2/aggregate.csv; do
        cmp "$1/$f" "$2/$f" || fail "$2/$f differs from $1's"
      done
      for c in delta-0-4 delta-0-2; do for s in 1 2 3; do same_run "$1/walk/$c/seed-$s" "$2/walk/$c/seed-$s"; done; done
    }
    "$bin/pois" study "$work/study.toml" --out "$work/processes" --jobs 2 --no-png > /dev/null
    "${mpirun[@]}" -n 2 "$bin/pois-mpi" study "$work/study.toml" --out "$work/ranks" --no-png > "$work/ranks.log"
    grep -q "6 runs, 2 at a time" "$work/ranks.log" || fail "pois-mpi study did not run 6 runs over 2 ranks"
    same_study "$work/processes" "$work/ranks"
    echo "ok: pois-mpi study = pois study"

    # A run that cannot resume (a checkpoint without its manifest) fails; the other five go on.
    bad="$work/failing/walk/delta-0-2/seed-2"
    mkdir -p "$bad/checkpoints"
    echo iteration > "$bad/progress.csv"
    echo damaged > "$bad/checkpoints/iteration-000001.ckpt"
    code=0
    "${mpirun[@]}" -n 2 "$bin/pois-mpi" study "$work/study.toml" --out "$work/failing" --no-png \
      > "$work/failing.log" 2>&1 || code=$?
    [[ $code == 1 ]] || fail "a failing run: exit $code, not 1"
    grep -q "walk/delta-0-2 seed 2: failed with exit code 2" "$work/failing.log" || fail "the failing run is not named"
    [[ $(grep -c ": complete$" "$work/failing.log") == 5 ]] || fail "the other five runs did not complete"
    [[ ! -e "$work/failing/final.csv" ]] || fail "final.csv written with a run missing"
    cmp "$work/processes/walk/delta-0-4/aggregate.csv" "$work/failing/walk/delta-0-4/aggregate.csv" ||
      fail "the finished curve's aggregate differs"
    echo "ok: a failing run is recorded, the others go on"

    # SIGKILL to rank 1 once a run has finished and others run: every finished run stays.
    "${mpirun[@]}" -n 2 "$bin/pois-mpi" study "$work/study.toml" --out "$work/killed" --no-png \
      > "$work/killed.log" 2>&1 &
    job=$!
    for _ in $(seq 600); do grep -q ": complete$" "$work/killed.log" 2> /dev/null && break; sleep 0.05; done
    rank1=""
    for p in $(pgrep -f "pois-mpi study $work/study.toml"); do
      tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1' && rank1=$p
    done
    [[ -n $rank1 ]] || fail "no rank 1 to kill"
    kill -KILL "$rank1"
    wait "$job" || true
    finished=0
    for f in "$work"/killed/walk/*/seed-*/summary.json; do
      grep -q '"status": "complete"' "$f" || continue
      run=$(dirname "$f")
      same_run "$work/processes/${run#"$work"/killed/}" "$run"
      finished=$((finished + 1))
    done
    ((finished >= 1)) || fail "no run had finished before the kill"
    # No run outlives the job (PR_SET_PDEATHSIG).
    for _ in $(seq 200); do pgrep -f "pois (run|resume) .*$work/killed" > /dev/null || break; sleep 0.05; done
    ! pgrep -f "pois (run|resume) .*$work/killed" > /dev/null || fail "runs outlived the killed job"
    "${mpirun[@]}" -n 3 "$bin/pois-mpi" study "$work/study.toml" --out "$work/killed" --no-png > "$work/killed-2.log"
    same_study "$work/processes" "$work/killed"
    echo "ok: killing rank 1 lost none of the $finished finished runs; -n 3 continued it"
    ;;
  *) fail "unknown mode $mode" ;;
esac
