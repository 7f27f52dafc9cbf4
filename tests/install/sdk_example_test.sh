#!/usr/bin/env bash
# usage: sdk_example_test.sh BUILD_DIR EXAMPLE_DIR WORK_DIR TESTKIT_SOURCE
# (EXAMPLE_DIR: sdk/examples/point-mass of the source tree, compared with its installed copy,
# which the test builds.)
set -euo pipefail
build=$1 example=$2 work=$3 testkit=$4
rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix

echo "== install pois to $prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
test -x "$prefix/bin/pois"
test -f "$prefix/lib/cmake/pois/poisConfig.cmake" || test -n "$(find "$prefix" -name poisConfig.cmake)"
test -f "$prefix/include/pois/pois.hpp"
test -f "$prefix/include/pois/value_function.hpp"
for plugin in analytic box2d critics gaussian linesearch mujoco nlopt pois baselines; do
  test -f "$prefix/lib/pois/pois-$plugin.so" || { echo "FAIL: plugin $plugin not installed" >&2; exit 1; }
done

echo "== the docs, the studies and the example projects are installed under share/pois"
share=$prefix/share/pois
for f in README.md docs/workflow.md docs/images/eval-render-cartpole-classic.png examples/point-mass/CMakeLists.txt \
  studies/paper-linear.toml manifests/paper/cartpole-ppois.toml; do
  test -f "$share/$f" || { echo "FAIL: $share/$f is not installed" >&2; exit 1; }
done
diff -r "$(dirname "$example")" "$share/examples" >"$work/examples-diff.txt" ||
  { echo "FAIL: share/pois/examples differs from sdk/examples" >&2; cat "$work/examples-diff.txt" >&2; exit 1; }
# Every manifest a study file names (relative to the study file) is installed where that path leads.
for study in "$share"/studies/*.toml; do
  sed -n 's/^ *manifest *= *"\([^"]*\)".*/\1/p' "$study" | while read -r manifest; do
    test -f "$share/studies/$manifest" || { echo "FAIL: $study names $manifest: no $share/studies/$manifest" >&2; exit 1; }
    echo "$share/studies/$manifest"
  done
done | sort -u >"$work/study-manifests.txt"
test "$(wc -l <"$work/study-manifests.txt")" -gt 20 || { echo "FAIL: the study files name too few manifests" >&2; exit 1; }

echo "== the installed app links neither Box2D, NLopt nor MuJoCo"
# ldd's output is read whole before it is searched: with pipefail, grep -q quitting at its first
# match would SIGPIPE ldd and fail the pipe at random.
app_libraries=$(ldd "$prefix/bin/pois")
if grep -Ei 'box2d|nlopt|mujoco' <<<"$app_libraries"; then
  echo "FAIL: pois links a physics or optimisation library" >&2
  exit 1
fi

echo "== the installed pois links no MPI (pois-mpi does, when MPI was found)"
if grep -Ei 'libmpi' <<<"$app_libraries"; then
  echo "FAIL: pois links MPI" >&2
  exit 1
fi
if [[ -x $prefix/bin/pois-mpi ]] && ! grep -q 'libmpi' <<<"$(ldd "$prefix/bin/pois-mpi")"; then
  echo "FAIL: pois-mpi does not link MPI" >&2
  exit 1
fi

echo "== the installed studies run from the installed prefix"
while read -r manifest; do
  "$prefix/bin/pois" validate "$manifest" >/dev/null || { echo "FAIL: $manifest does not validate" >&2; exit 1; }
done <"$work/study-manifests.txt"
"$prefix/bin/pois" study "$share/studies/swing-up-angle.toml" --out "$work/study" --seeds 1 --iterations 1 \
  --jobs 2 --no-png --set run.episodes=2 --set run.horizon=5 >"$work/study.log" ||
  { echo "FAIL: pois study on the installed swing-up-angle.toml" >&2; cat "$work/study.log" >&2; exit 1; }
test -f "$work/study/inverted-pendulum-angle.svg"
test "$(($(wc -l <"$work/study/final.csv") - 1))" -eq 4 || { echo "FAIL: final.csv has not 4 curves" >&2; exit 1; }

echo "== the installed pois contains none of the seven algorithms: they are plugins"
app_symbols=$(nm -C --defined-only "$prefix/bin/pois")
if grep -E 'APois|PPois|NPois|Reinforce|Pgpe|Trpo|Ppo' <<<"$app_symbols"; then
  echo "FAIL: pois defines an algorithm's symbols" >&2
  exit 1
fi
"$prefix/bin/pois" plugins >"$work/algorithms.txt"
# Each algorithm on a line of its own under its library's heading.
awk '/^[^ ]/ { library = $0 } /^ +(a-pois|n-pois|p-pois|pgpe|ppo|reinforce|trpo) / { print $1 " " library }' \
  "$work/algorithms.txt" | sort >"$work/algorithm-libraries.txt"
for entry in a-pois:pois-pois.so n-pois:pois-pois.so p-pois:pois-pois.so pgpe:pois-baselines.so \
  ppo:pois-baselines.so reinforce:pois-baselines.so trpo:pois-baselines.so; do
  IFS=: read -r name library <<<"$entry"
  grep -Eq "^$name .*$library" "$work/algorithm-libraries.txt" ||
    { echo "FAIL: pois plugins does not list $name under $library" >&2; cat "$work/algorithms.txt" >&2; exit 1; }
done

# The examples are built from their installed copies from here on.
example=$share/examples/$(basename "$example")

echo "== build the example against the installed package only (no build type: Release by default)"
cmake -S "$example" -B "$work/example-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$work/configure.log"
cmake --build "$work/example-build" >"$work/build.log"
config=$(find "$prefix" -name poisConfig.cmake | head -n 1)
flags=$(sed -n 's/^set(POIS_CODEGEN_FLAGS "\(.*\)")$/\1/p' "$config")
test -n "$flags" || { echo "FAIL: $config records no POIS_CODEGEN_FLAGS" >&2; exit 1; }
command=$(grep '"command"' "$work/example-build/compile_commands.json" | grep point_mass.cpp)
for flag in -O3 -DNDEBUG ${flags//;/ }; do
  [[ " $command " == *" $flag "* ]] || { echo "FAIL: the plugin is not compiled with $flag: $command" >&2; exit 1; }
done
cmake --install "$work/example-build" --prefix "$prefix" >>"$work/install.log"
test -f "$prefix/lib/pois/pois-point-mass.so"

echo "== list and run it with the installed pois"
"$prefix/bin/pois" plugins >"$work/plugins.txt"
grep -q "point-mass" "$work/plugins.txt"
grep -Eq "linear-feature +value-function" "$work/plugins.txt"
"$prefix/bin/pois" validate "$example/point-mass-ppois.toml"
"$prefix/bin/pois" run "$example/point-mass-ppois.toml" --out "$work/run" --quiet
rows=$(($(wc -l <"$work/run/progress.csv") - 1))
test "$rows" -eq 15 || { echo "FAIL: expected 15 progress rows, got $rows" >&2; exit 1; }
grep -q '"status": "complete"' "$work/run/summary.json"
# Its render hook draws an evaluation episode.
"$prefix/bin/pois" eval "$work/run" --episodes 2 --render "$work/point-mass.svg" >"$work/eval.txt"
grep -q "the task's drawing" "$work/eval.txt"
test "$(grep -c 'class="frame"' "$work/point-mass.svg")" -gt 10
# The controller learns: the last batch does better than the first.
awk -F, 'NR==2{first=$4} END{last=$4; if (!(last > first)) {print "FAIL: no improvement " first " -> " last; exit 1}; print "mean return " first " -> " last}' "$work/run/progress.csv"
echo "== every other example: a project of its own, built without a build type, installed and run"
# name:manifest:learns (learns = the last batch's mean return beats the first's).
for entry in armijo-step:lqg-ppois-armijo.toml:learns tanh-policy:lqg-apois-tanh.toml:learns \
  rbf-controller:mountain-car-ppois-rbf.toml:finite full-gaussian:lqg-ppois-full-gaussian.toml:learns \
  projected-adam:lqg-ppois-projected-adam.toml:learns time-baseline:lqg-reinforce-time-baseline.toml:learns \
  cross-entropy:lqg-cem.toml:learns; do
  IFS=: read -r name manifest check <<<"$entry"
  source_dir=$(dirname "$example")/$name
  build_dir=$work/$name-build
  cmake -S "$source_dir" -B "$build_dir" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
    >"$work/$name-configure.log"
  cmake --build "$build_dir" >"$work/$name-build.log"
  command=$(grep '"command"' "$build_dir/compile_commands.json" | grep "${name//-/_}.cpp")
  [[ " $command " == *" -O3 "* ]] || { echo "FAIL: $name is not compiled with -O3: $command" >&2; exit 1; }
  cmake --install "$build_dir" --prefix "$prefix" >>"$work/install.log"
  test -f "$prefix/lib/pois/pois-$name.so"
  "$prefix/bin/pois" validate "$source_dir/$manifest" >"$work/$name-validate.txt"
  "$prefix/bin/pois" run "$source_dir/$manifest" --out "$work/$name-run" --quiet
  grep -q '"status": "complete"' "$work/$name-run/summary.json" ||
    { echo "FAIL: $name: the run did not complete" >&2; cat "$work/$name-run/summary.json" >&2; exit 1; }
  iterations=$(sed -n 's/^iterations = //p' "$source_dir/$manifest")
  rows=$(($(wc -l <"$work/$name-run/progress.csv") - 1))
  test "$rows" -eq "$iterations" || { echo "FAIL: $name: $rows progress rows, expected $iterations" >&2; exit 1; }
  # Every iteration's mean return is a finite number; with "learns", the last beats the first.
  awk -F, -v name="$name" -v check="$check" '
    NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "return_mean") col = i; next }
    { v = $col; if (v !~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/) { print "FAIL: " name ": return_mean " v; bad = 1; exit }
      if (NR == 2) first = v; last = v }
    END { if (bad) exit 1
          if (check == "learns" && !(last > first)) { print "FAIL: " name ": no improvement " first " -> " last; exit 1 }
          print name ": mean return " first " -> " last }' "$work/$name-run/progress.csv"
done

echo "== the out-of-tree algorithm passes pois check-plugin with the installed pois"
"$prefix/bin/pois" check-plugin cross-entropy >"$work/cross-entropy-check.txt" ||
  { echo "FAIL: pois check-plugin cross-entropy" >&2; cat "$work/cross-entropy-check.txt" >&2; exit 1; }
grep -q "cross-entropy (algorithm)" "$work/cross-entropy-check.txt"
grep -q "pass  the same update on 1, 2 and 3 threads" "$work/cross-entropy-check.txt"

echo "== an out-of-tree plugin registers a value function"
mkdir -p "$work/testkit"
printf '%s\n' 'cmake_minimum_required(VERSION 3.25)' 'project(out_of_tree_testkit LANGUAGES CXX)' \
  'find_package(pois 0.1 REQUIRED)' "pois_add_plugin(NAME oot-testkit SOURCES $testkit NO_INSTALL)" \
  >"$work/testkit/CMakeLists.txt"
cmake -S "$work/testkit" -B "$work/testkit-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_LIBRARY_OUTPUT_DIRECTORY="$work/testkit-lib" >"$work/testkit-configure.log"
cmake --build "$work/testkit-build" >"$work/testkit-build.log"
"$prefix/bin/pois" plugins --verbose --path "$work/testkit-lib" >"$work/testkit-plugins.txt" 2>&1 || true
grep -q "mean-value  \[value-function\]" "$work/testkit-plugins.txt" ||
  { echo "FAIL: the out-of-tree value function is not listed" >&2; cat "$work/testkit-plugins.txt" >&2; exit 1; }
echo "== the installed mujoco plugin finds the models installed beside it"
test -f "$prefix/lib/pois/mujoco/swimmer.xml"
"$prefix/bin/pois" plugins --verbose >"$work/plugins-verbose.txt"
grep -q "inverted-double-pendulum" "$work/plugins-verbose.txt"
"$prefix/bin/pois" run "$share/manifests/paper/swimmer-ppois.toml" --out "$work/swimmer" --quiet \
  --set run.iterations=1 --set run.episodes=2 --set run.horizon=5
grep -q '"status": "complete"' "$work/swimmer/summary.json"
echo "install.sdk_example: ok"
