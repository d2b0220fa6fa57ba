#!/usr/bin/env bash
# Plugins loaded at run time by the stock peglab (issue 11): --plugin, PEGLAB_PLUGIN_PATH,
# experiment and suite files' plugins keys; origins in `peglab list`; the suite store and
# report record each plugin's path and SHA-256; resume notices a changed plugin set; every
# broken plugin is refused with exit 2 and a message naming it.
# Usage: plugin_test.sh PEGLAB EXAMPLE_PLUGIN TEST_PLUGIN_DIR OUT SOURCE_DIR
set -u
peglab="$1"
example="$(realpath "$2")"
bad="$3"
out="$4"
src="$5"
rm -rf "$out"
mkdir -p "$out"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
expect_status() {  # expected_status description command...
  local want="$1" what="$2"
  shift 2
  "$@" >"$out/stdout" 2>"$out/stderr"
  local got=$?
  [ "$got" = "$want" ] || fail "$what: exit $got, expected $want ($(cat "$out/stderr"))"
}
expect_text() {  # file pattern description
  grep -qF -- "$2" "$1" || fail "$3: '$2' not in $(cat "$1")"
}
unset PEGLAB_PLUGIN_PATH

expect_status 0 "list without plugins" "$peglab" list
expect_text "$out/stdout" "plugins: none loaded" "no plugin, none listed"
grep -q corner_box "$out/stdout" && fail "corner_box listed without its plugin"

# --plugin: the entries, their origin, the plugin's SHA-256
expect_status 0 "list with the example plugin" "$peglab" --plugin "$example" list
expect_text "$out/stdout" "corner_box" "the plugin's task is listed"
expect_text "$out/stdout" "constant_push" "the plugin's policy is listed"
expect_text "$out/stdout" "random_search" "the plugin's learner is listed"
grep "corner_box" "$out/stdout" | grep -qF "[plugin $example]" || fail "corner_box's origin is not shown"
grep "peg_insertion" "$out/stdout" | grep -qF "[plugin" && fail "a built-in task is marked as a plugin's"
sha=$(sha256sum "$example" | cut -d' ' -f1)
expect_text "$out/stdout" "sha256 $sha, named by --plugin" "list gives the plugin's SHA-256"
grep -qE "built for peglab [0-9]+\.[0-9]+\.[0-9]+, sha256" "$out/stdout" || fail "list does not give the version a plugin was built for"

# the plugin's task and policy on every built engine: the box ends in the corner, twice
# the same bytes
for backend in $("$peglab" list | awk '/^backends:/{on=1;next} /^[a-z]/{on=0} on && !/not built/{print $1}'); do
  expect_status 0 "corner_box on $backend" "$peglab" --plugin "$example" rollout --task corner_box \
    --policy constant_push --backend "$backend" --out "$out/corner_$backend.1.csv"
  expect_text "$out/stdout" "success: true" "$backend: the pushed box ends in the corner"
  expect_status 0 "corner_box on $backend again" "$peglab" --plugin "$example" rollout --task corner_box \
    --policy constant_push --backend "$backend" --out "$out/corner_$backend.2.csv"
  cmp -s "$out/corner_$backend.1.csv" "$out/corner_$backend.2.csv" || fail "$backend: plugin rollout not reproducible"
  expect_status 0 "corner_box too weak a push on $backend" "$peglab" --plugin "$example" rollout \
    --task corner_box --policy constant_push --backend "$backend" --set policy.fx=2
  expect_text "$out/stdout" "success: false" "$backend: 2 N does not overcome 2.9 N of friction"
done

# pusher_box, the task with several bodies: the pusher is actuated, the policy sees the box,
# the CSV carries both bodies; a DMP learns it with CMA-ES on every engine (seeds 1-3
# within 40 iterations; measured 12-22, examples/plugin/pusher_box.toml)
expect_status 0 "check-task pusher_box" "$peglab" --plugin "$example" check-task pusher_box --policy pd --set policy.stiffness=30 --set policy.damping=20
expect_text "$out/stdout" "actuated 'pusher', tracked 'box'" "check-task names the actuated and the tracked body"
expect_text "$out/stdout" "check-task: ok" "pusher_box passes check-task"
expect_status 0 "pusher_box rollout" "$peglab" --plugin "$example" rollout --task pusher_box --policy pd --out "$out/pusher.csv"
expect_text "$out/pusher.csv" "max_penetration,pusher_x,pusher_y,pusher_theta,pusher_vx,pusher_vy,pusher_omega,box_x,box_y,box_theta,box_vx,box_vy,box_omega" "the CSV has a column block per recorded body"
expect_text "$out/stdout" "cost (the task's state cost, summed over the steps)" "the rollout reports the task's own cost"
for backend in $("$peglab" list | awk '/^backends:/{on=1;next} /^[a-z]/{on=0} on && !/not built/{print $1}'); do
  for seed in 1 2 3; do
    expect_status 0 "pusher_box learn on $backend, seed $seed" "$peglab" --plugin "$example" learn \
      "$src/examples/plugin/pusher_box.toml" --backend "$backend" --seed "$seed" \
      --set experiment.max_iterations=40 --out "$out/pusher_learn"
    expect_text "$out/stdout" "task learned after" "$backend, seed $seed: CMA-ES learns pusher_box"
  done
done

# check-task: the example task passes on every engine; planted mistakes fail (exit 1)
expect_status 0 "check-task corner_box" "$peglab" --plugin "$example" check-task corner_box --policy constant_push
expect_text "$out/stdout" "check-task: ok" "the example task passes check-task"
extra="$bad/libpeglab_test_extra_plugin.so"
expect_status 0 "check-task of a sound flawed_box" "$peglab" --plugin "$extra" check-task flawed_box
for case in "1|the task's actuated body 'box' is fixed" \
  "2|the task's EpisodeSpec::initial_state (0.5, 0, 0, 0, 0, 0) differs from the observation of its bodies as defined (0, 0, 0, 0, 0, 0) (actuated body 'box')" \
  "5|the task's tracked_bodies() names 'crate', which build() does not add" \
  "3|the task adds two bodies called 'box' (#0 and #1)" \
  "4|the task's goal (1, 0, 0, 0, 0, 0) lies outside its divergence bounds (position_bound 0.5"; do
  mistake="${case%%|*}"
  message="${case#*|}"
  expect_status 1 "check-task, mistake $mistake" "$peglab" --plugin "$extra" check-task flawed_box --set task.mistake="$mistake"
  expect_text "$out/stdout" "FAIL  scene: $message" "check-task names mistake $mistake"
  expect_status 2 "rollout, mistake $mistake" "$peglab" --plugin "$extra" rollout --task flawed_box --set task.mistake="$mistake"
  expect_text "$out/stderr" "$message" "a rollout refuses mistake $mistake"
done
# a declared state cost that a learner would trust though it is negative
# a dynamic body neither actuated nor tracked: a warning, not a failure
expect_status 0 "check-task, mistake 7" "$peglab" --plugin "$extra" check-task flawed_box --set task.mistake=7 --backends box2d
expect_text "$out/stdout" "warn  dynamic body 'loose' is neither actuated nor tracked" "check-task warns of an untracked dynamic body"
expect_status 1 "check-task, mistake 6" "$peglab" --plugin "$extra" check-task flawed_box --set task.mistake=6
expect_text "$out/stdout" "FAIL  mujoco: the task's state cost: the task's state cost at step 50 is -1: it must be finite and >= 0" "check-task names mistake 6"
expect_status 1 "rollout, mistake 6" "$peglab" --plugin "$extra" rollout --task flawed_box --set task.mistake=6
expect_text "$out/stderr" "the task's state cost at step 50 is -1" "a rollout refuses mistake 6"
expect_status 1 "check-task with a policy that is not reproducible" "$peglab" --plugin "$extra" check-task flawed_box --policy restless
expect_text "$out/stdout" "FAIL  box2d: rerun on the same world (after reset) bit-identical: the rerun differs" "a rerun that differs is caught"
expect_status 2 "check-task of an unknown task" "$peglab" check-task no_such_task
expect_text "$out/stderr" "unknown task 'no_such_task'" "an unknown task"

# PEGLAB_PLUGIN_PATH: a file, a folder of *.so, empty elements; one plugin named twice loads once
expect_status 0 "PEGLAB_PLUGIN_PATH file" env PEGLAB_PLUGIN_PATH="::$example:" "$peglab" list
expect_text "$out/stdout" "named by PEGLAB_PLUGIN_PATH" "the variable's plugin is listed"
mkdir -p "$out/plugin_dir"
cp "$example" "$out/plugin_dir/libcopy.so"
expect_status 0 "PEGLAB_PLUGIN_PATH folder" env PEGLAB_PLUGIN_PATH="$out/plugin_dir" "$peglab" list
expect_text "$out/stdout" "$(realpath "$out/plugin_dir/libcopy.so")" "a folder's .so is loaded"
expect_status 0 "one plugin twice" env PEGLAB_PLUGIN_PATH="$example" "$peglab" --plugin "$example" list
[ "$(grep -c "sha256 $sha" "$out/stdout")" = 1 ] || fail "a plugin named twice was loaded twice"
expect_status 2 "two copies of one plugin" env PEGLAB_PLUGIN_PATH="$out/plugin_dir" "$peglab" --plugin "$example" list
expect_text "$out/stderr" "task 'corner_box' is registered twice: by plugin $example and by plugin" "a copy registers the same names"

# refused plugins: exit 2, the plugin named, before any work
expect_status 2 "plugin for another ABI" "$peglab" --plugin "$bad/libpeglab_test_wrong_abi_plugin.so" list
expect_text "$out/stderr" "was built for plugin ABI 999 (peglab 9.9.9); this peglab" "the ABI refusal names both ABIs"
expect_status 2 "plugin built the other way with ASan" "$peglab" --plugin "$bad/libpeglab_test_other_sanitizer_plugin.so" list
expect_text "$out/stderr" "AddressSanitizer, this peglab" "the sanitizer mismatch is refused"
expect_status 2 "plugin built against another peglab minor version" "$peglab" --plugin "$bad/libpeglab_test_other_version_plugin.so" list
expect_text "$out/stderr" "was built against peglab 0.0.1; this is peglab" "the version rule refuses another minor version"
expect_status 2 "plugin with a built-in name" "$peglab" --plugin "$bad/libpeglab_test_duplicate_plugin.so" list
expect_text "$out/stderr" "task 'peg_insertion' is registered twice: by built-in and by plugin $(realpath "$bad")/libpeglab_test_duplicate_plugin.so" "the duplicate names both origins"
expect_status 2 "plugin that throws" "$peglab" --plugin "$bad/libpeglab_test_throwing_plugin.so" list
expect_text "$out/stderr" "failed while registering: this plugin needs MY_PLUGIN_DATA set" "a throwing plugin"
expect_status 2 "library without entry point" "$peglab" --plugin "$bad/libpeglab_test_no_entry_plugin.so" list
expect_text "$out/stderr" "is not a peglab plugin: it exports no peglab_plugin_abi" "not a plugin"
expect_status 2 "not a library" "$peglab" --plugin "$src/README.md" list
expect_text "$out/stderr" "cannot load plugin '$src/README.md'" "a text file"
expect_status 2 "missing plugin" "$peglab" --plugin "$out/nothing.so" list
expect_text "$out/stderr" "--plugin: plugin '$out/nothing.so' does not exist" "a missing file"
expect_status 2 "plugin refused from the variable" env PEGLAB_PLUGIN_PATH="$out/nothing.so" "$peglab" list
expect_text "$out/stderr" "PEGLAB_PLUGIN_PATH: plugin" "the variable is named"

# an experiment file's plugins (relative to the file) and a plugin learner on the peg task
mkdir -p "$out/files"
rel=$(realpath --relative-to="$out/files" "$example")
sed -e "s|^\[experiment\]|[experiment]\nplugins = [\"$rel\"]|" -e 's|^learner = .*|learner = "random_search"|' \
  -e 's|^max_iterations = .*|max_iterations = 6|' "$src/experiments/seed_dmp.toml" >"$out/files/plugin_dmp.toml"
expect_status 0 "learn --check with a file's plugin" "$peglab" learn "$out/files/plugin_dmp.toml" --check
expect_status 0 "learn with a plugin learner" "$peglab" learn "$out/files/plugin_dmp.toml" --out "$out/learn"
expect_text "$out/stdout" "with random_search" "the plugin's learner ran"
# elitist: the noise-free cost never rises (column 5 of learn.csv)
awk -F, 'NR > 2 && $5 > prev + 0 {bad = 1} NR > 1 {prev = $5} END {exit bad}' "$out/learn/learn.csv" ||
  fail "random_search's noise-free cost rose: $(cat "$out/learn/learn.csv")"
[ "$(wc -l <"$out/learn/learn.csv")" = 8 ] || fail "header, iteration 0 and 6 iterations expected"
sed -e "s|^plugins = .*|plugins = [\"missing.so\"]|" "$out/files/plugin_dmp.toml" >"$out/files/missing_plugin.toml"
expect_status 2 "a file names a missing plugin" "$peglab" learn "$out/files/missing_plugin.toml" --check
line=$(grep -n '^plugins' "$out/files/missing_plugin.toml" | cut -d: -f1)
expect_text "$out/stderr" "missing_plugin.toml:$line: [experiment] plugins: plugin '$out/files/missing.so' does not exist" "file, line and key"
expect_status 2 "plugin learner without its plugin" "$peglab" learn "$src/experiments/seed_dmp.toml" --learner random_search --check
expect_text "$out/stderr" "unknown learner 'random_search'" "no plugin, no learner"

# a suite file's plugins: recorded in the store and the report; resume checks them
cat >"$out/files/suite.toml" <<SUITE
[suite]
description = "plugin suite for tests"
backends = ["box2d"]
seeds = [1]
plugins = ["$rel"]

[learning.search]
experiment = "plugin_dmp.toml"
learners = ["random_search"]
max_iterations = 2
SUITE
expect_status 0 "suite with a plugin" "$peglab" suite "$out/files/suite.toml" --out "$out/suite" --python /bin/false
stored=$(sqlite3 "$out/suite/results.sqlite" "SELECT value FROM meta WHERE key = 'plugin $example'")
[ "$stored" = "$sha" ] || fail "the store records '$stored' for the plugin, expected its SHA-256 $sha"
expect_text "$out/suite/report.md" "plugin: \`$example\`, SHA-256 \`$sha\`" "the report names the plugin"
expect_status 0 "resume with the same plugins" "$peglab" suite "$out/files/suite.toml" --out "$out/suite" --resume --python /bin/false
expect_status 2 "resume with a plugin more" "$peglab" --plugin "$bad/libpeglab_test_extra_plugin.so" \
  suite "$out/files/suite.toml" --out "$out/suite" --resume --python /bin/false
expect_text "$out/stderr" "were made with the plugins $example (sha256 ${sha:0:12}); this run has" "resume names both plugin sets"

# a suite learning the multi-body pusher_box: it runs and reports (no filmstrip by default:
# Fig. 1 draws one moving body), and naming its group for the filmstrip is refused
sed -e "s|^\[experiment\]|[experiment]\nplugins = [\"$rel\"]|" "$src/examples/plugin/pusher_box.toml" >"$out/files/pusher_box.toml"
cat >"$out/files/pusher_suite.toml" <<SUITE
[suite]
description = "multi-body suite for tests"
backends = ["box2d"]
seeds = [1]

[learning.push]
experiment = "pusher_box.toml"
learners = ["cmaes"]
max_iterations = 25
SUITE
expect_status 0 "suite on pusher_box" "$peglab" suite "$out/files/pusher_suite.toml" --out "$out/pusher_suite" --python /bin/false
expect_text "$out/pusher_suite/report.md" "pusher_box" "the report names the multi-body task"
printf '\n[filmstrip]\ngroup = "push"\n' >>"$out/files/pusher_suite.toml"
expect_status 2 "a filmstrip of a multi-body group" "$peglab" suite "$out/files/pusher_suite.toml" --out "$out/pusher_suite2" --python /bin/false
expect_text "$out/stderr" "[learning.push]'s task 'pusher_box' tracks bodies besides the actuated one" "the filmstrip refusal names the group and task"

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "plugin tests passed"
