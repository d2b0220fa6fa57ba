# Sourced by the suite tests that compare whole suites (shard_test.sh, mpi_test.sh):
# mini_suite_scratch (a fresh folder OUT with the mini suite, made the working folder),
# fail, run (a command with its expected exit status, output to a log) and same_csvs
# (two results folders' CSV exports byte for byte).
failures=0
mini_suite_scratch() {  # source_dir out
  rm -rf "$2"
  mkdir -p "$2"
  cp "$1/tests/cli/mini_suite.toml" "$1/tests/cli/mini_dmp.toml" "$2/"
  cd "$2" || exit 1
}
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
run() {  # expected_status log command...
  local want="$1" log="$2"
  shift 2
  "$@" >"$log" 2>&1
  local got=$?
  [ "$got" = "$want" ] || fail "$*: exit $got, expected $want ($(tail -5 "$log"))"
}
same_csvs() {  # dir_a dir_b what
  local n=0
  for f in "$1"/csv/*.csv; do
    n=$((n + 1))
    cmp -s "$f" "$2/csv/$(basename "$f")" || fail "$3: $(basename "$f") differs"
  done
  [ "$n" -ge 8 ] || fail "$3: only $n CSV files in $1/csv"
}
