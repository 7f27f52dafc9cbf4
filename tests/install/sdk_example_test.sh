#!/usr/bin/env bash
# usage: sdk_example_test.sh BUILD_DIR EXAMPLE_DIR WORK_DIR
set -euo pipefail
build=$1 example=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix

echo "== install pois to $prefix"
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
test -x "$prefix/bin/pois"
test -f "$prefix/lib/cmake/pois/poisConfig.cmake" || test -n "$(find "$prefix" -name poisConfig.cmake)"
test -f "$prefix/include/pois/pois.hpp"

echo "== the installed app links neither Box2D, NLopt nor MuJoCo"
if ldd "$prefix/bin/pois" | grep -Ei 'box2d|nlopt|mujoco'; then
  echo "FAIL: pois links a physics or optimisation library" >&2
  exit 1
fi

echo "== build the example against the installed package only"
cmake -S "$example" -B "$work/example-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release >"$work/configure.log"
cmake --build "$work/example-build" >"$work/build.log"
cmake --install "$work/example-build" --prefix "$prefix" >>"$work/install.log"
test -f "$prefix/lib/pois/pois-point-mass.so"

echo "== list and run it with the installed pois"
"$prefix/bin/pois" plugins | tee "$work/plugins.txt" | grep -q "point-mass"
"$prefix/bin/pois" validate "$example/point-mass-ppois.toml"
"$prefix/bin/pois" run "$example/point-mass-ppois.toml" --out "$work/run" --quiet
rows=$(($(wc -l <"$work/run/progress.csv") - 1))
test "$rows" -eq 15 || { echo "FAIL: expected 15 progress rows, got $rows" >&2; exit 1; }
grep -q '"status": "complete"' "$work/run/summary.json"
# The controller learns: the last batch does better than the first.
awk -F, 'NR==2{first=$4} END{last=$4; if (!(last > first)) {print "FAIL: no improvement " first " -> " last; exit 1}; print "mean return " first " -> " last}' "$work/run/progress.csv"
echo "== the installed mujoco plugin finds the models installed beside it"
test -f "$prefix/lib/pois/mujoco/swimmer.xml"
"$prefix/bin/pois" plugins --verbose >"$work/plugins-verbose.txt"
grep -q "inverted-double-pendulum" "$work/plugins-verbose.txt"
"$prefix/bin/pois" run "$example/../../../apps/manifests/paper/swimmer-ppois.toml" --out "$work/swimmer" --quiet \
  --set run.iterations=1 --set run.episodes=2 --set run.horizon=5
grep -q '"status": "complete"' "$work/swimmer/summary.json"
echo "install.sdk_example: ok"
