#!/usr/bin/env bash
# The installed package (issue 11): `cmake --install` into a scratch prefix gives headers,
# shared libraries, the peglab executable, the figure script and a CMake package; two
# outside projects build against it with find_package(peglab): the example plugin, loaded
# by the installed peglab, and a program with its own catalog over the stock CLI.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR OUT CXX_COMPILER
set -u
build="$1"
src="$2"
out="$3"
cxx="$4"
rm -rf "$out"
mkdir -p "$out"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
prefix="$out/prefix"

cmake --install "$build" --prefix "$prefix" >"$out/install.log" 2>&1 || { cat "$out/install.log"; fail "cmake --install"; }
for f in bin/peglab lib/libpeglab_core.so lib/libpeglab_plugin.so lib/libpeglab_experiments.so \
  include/peglab/core/world.hpp include/peglab/core/version.hpp include/peglab/plugin/plugin.hpp \
  include/peglab/commands/cli.hpp include/peglab/study/study.hpp \
  include/peglab/studies/learning.hpp lib/cmake/peglab/peglabConfig.cmake \
  lib/cmake/peglab/peglabConfigVersion.cmake lib/cmake/peglab/peglabTargets.cmake \
  lib/cmake/peglab/PeglabPlugin.cmake share/peglab/figures/plot_suite.py \
  share/peglab/figures/peglab_plots.py share/peglab/figures/learning_figures.py; do
  [ -e "$prefix/$f" ] || fail "the prefix lacks $f"
done
# no engine header in the public interface
if grep -rlE '#include [<"](box2d/|btBullet|mujoco/|ode/|dart/)' "$prefix/include" >"$out/engine_headers"; then
  fail "engine headers included by installed headers: $(cat "$out/engine_headers")"
fi
# the installed peglab finds its libraries in the prefix, not in the build tree
ldd "$prefix/bin/peglab" >"$out/ldd" 2>&1
grep -q "not found" "$out/ldd" && fail "the installed peglab lacks libraries: $(grep 'not found' "$out/ldd")"
grep "libpeglab_core" "$out/ldd" | grep -qF "$prefix/" || fail "the installed peglab loads libpeglab_core from outside the prefix: $(grep libpeglab_core "$out/ldd")"

# the Python package, when built: importable from the prefix by Debian's python3, its
# module finding the prefix's libraries (not the build tree's)
if [ -e "$build/python/peglab/__init__.py" ]; then
  site="$prefix/lib/python3/dist-packages"
  [ -e "$site/peglab/gym.py" ] || fail "the prefix lacks the Python package ($site/peglab)"
  PYTHONPATH="$site" /usr/bin/python3 -c "import peglab, sys; r = peglab.rollout('push_box', backend=peglab.built_backends()[0]); sys.exit(0 if r['states'].shape == (201, 6) else 1)" \
    >"$out/python.txt" 2>&1 || fail "the installed Python package does not run a rollout: $(cat "$out/python.txt")"
  module=$(ls "$site"/peglab/_peglab*.so 2>/dev/null | head -1)
  ldd "$module" | grep "libpeglab_core" | grep -qF "$prefix/" || fail "the installed Python module loads libpeglab_core from outside the prefix: $(ldd "$module" | grep libpeglab_core)"
fi

# issue 25: the plugin's own study, friction_sweep, run by the stock installed peglab on the
# plugin folder's suite file: its table, CSVs, report part and figure. At the nominal
# friction (scale 1) every policy that learned must succeed again (same engine, same theta,
# noise-free): the rerun is the learning run's own evaluation.
# Under the sanitizers (a PEGLAB_SANITIZE build) the same file runs on Box2D and ODE only,
# from a copy with that one line changed: DART's learning runs take minutes each under ASan
# (its allocations, 2.8 GB for the five-engine suite) and the Release run covers all five.
sanitized() { grep -q '^PEGLAB_SANITIZE:BOOL=ON' "$build/CMakeCache.txt"; }
engines=(box2d bullet mujoco ode dart)
if sanitized; then engines=(box2d ode); fi
plugin_study() {  # plugin.so
  local res="$out/friction_sweep" suite="$src/examples/plugin/friction_sweep_suite.toml"
  if sanitized; then
    sed 's/^backends = .*/backends = ["box2d", "ode"]/; s#^experiment = "#experiment = "'"$src"'/examples/plugin/#' \
      "$suite" >"$out/friction_sweep_suite.toml"
    suite="$out/friction_sweep_suite.toml"
  fi
  "$prefix/bin/peglab" --plugin "$1" suite "$suite" \
    --out "$res" >"$out/friction_sweep.log" 2>&1 || { fail "the friction_sweep suite failed: $(tail -5 "$out/friction_sweep.log")"; return; }
  grep -q "^## Friction sweep" "$res/report.md" || fail "the report has no friction_sweep part"
  [ -s "$res/figures/friction_sweep.png" ] || fail "the plugin's figure friction_sweep.png was not drawn: $(tail -5 "$out/friction_sweep.log")"
  grep -q "friction_sweep.png" "$res/report.md" || fail "the report does not show friction_sweep.png"
  local rows
  rows=$(($(wc -l <"$res/csv/friction_sweep_summary.csv") - 1))
  [ "$rows" -eq $((2 * ${#engines[@]} * 7)) ] || fail "friction_sweep_summary.csv has $rows rows, not 2 groups x ${#engines[@]} engines x 7 scales"
  awk -F, 'NR > 1 && $4 == 1 && ($5 != $6 || $6 < 2) { bad = 1; print } END { exit bad }' \
    "$res/csv/friction_sweep_summary.csv" >"$out/nominal.txt" ||
    fail "at the nominal friction a learned policy failed again, or fewer than 2 of 3 seeds learned: $(cat "$out/nominal.txt")"
}
# ... and its learnable policy, via_points, learned by via_points.toml on every engine
# (Box2D and ODE under the sanitizers) with CMA-ES and with FD (a gradient learner that
# needs only the cost). Bounds: examples/plugin/README.md "Learning via_points" measured
# seed 1 on each engine (at most 12 iterations).
plugin_policy() {  # plugin.so
  local backend learner iterations bound
  for backend in "${engines[@]}"; do
    for learner in cmaes fd; do
      "$prefix/bin/peglab" --plugin "$1" learn "$src/examples/plugin/via_points.toml" \
        --backend "$backend" --learner "$learner" --seed 1 --out "$out/via_${backend}_${learner}" \
        >"$out/via.txt" 2>&1 || { fail "learn via_points ($backend, $learner) failed: $(tail -3 "$out/via.txt")"; continue; }
      iterations=$(sed -n 's/^task learned after \([0-9]*\) iterations.*/\1/p' "$out/via.txt")
      bound=20
      [ -n "$iterations" ] && [ "$iterations" -le "$bound" ] ||
        fail "via_points ($backend, $learner, seed 1) not learned within $bound iterations: $(tail -2 "$out/via.txt")"
    done
  done
}

configure() {  # name source
  cmake -S "$2" -B "$out/$1" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_BUILD_TYPE=Release >"$out/$1.log" 2>&1 && cmake --build "$out/$1" >>"$out/$1.log" 2>&1
}
if configure plugin "$src/examples/plugin"; then
  "$prefix/bin/peglab" --plugin "$out/plugin/libpeglab_example_plugin.so" rollout --task corner_box \
    --policy constant_push >"$out/rollout.txt" 2>&1 || fail "the installed peglab did not run the plugin's task: $(cat "$out/rollout.txt")"
  grep -q "success: true" "$out/rollout.txt" || fail "the plugin's box did not reach the corner: $(cat "$out/rollout.txt")"
  plugin_study "$out/plugin/libpeglab_example_plugin.so"
  plugin_policy "$out/plugin/libpeglab_example_plugin.so"
else
  fail "the example plugin did not build against the installed package: $(tail -20 "$out/plugin.log")"
fi
if configure custom_cli "$src/examples/custom_cli"; then
  "$out/custom_cli/my_peglab" list >"$out/list.txt" 2>&1 || fail "my_peglab list failed"
  grep "slide" "$out/list.txt" | grep -qF "[my_peglab]" || fail "my_peglab's own task or its origin missing: $(cat "$out/list.txt")"
  "$out/custom_cli/my_peglab" rollout --task slide >"$out/slide.txt" 2>&1 || fail "my_peglab rollout failed: $(cat "$out/slide.txt")"
  grep -q "success: true" "$out/slide.txt" || fail "PD did not slide the box to x = 1: $(cat "$out/slide.txt")"
else
  fail "examples/custom_cli did not build against the installed package: $(tail -20 "$out/custom_cli.log")"
fi
# a project asking for another minor version is refused by the version file
mkdir -p "$out/too_new"
version=$(sed -n 's/^project(peglab VERSION \([0-9]*\)\.\([0-9]*\)\..*/\1 \2/p' "$src/CMakeLists.txt")
next_minor="${version% *}.$((${version#* } + 1))"
printf 'cmake_minimum_required(VERSION 3.22)\nproject(x LANGUAGES CXX)\nfind_package(peglab %s CONFIG REQUIRED)\n' "$next_minor" >"$out/too_new/CMakeLists.txt"
configure too_new_build "$out/too_new" && fail "find_package(peglab $next_minor) accepted peglab ${version/ /.}"

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "install tests passed"
