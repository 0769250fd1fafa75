#!/usr/bin/env bash
# tools/bench_reference refuses bad arguments with exit code 2 before it builds
# anything (the comparison itself is a benchmark, run by hand).
set -u
tool="$1/tools/bench_reference"
fail=0
expect2() {
  "$tool" "$@" >/dev/null 2>/tmp/bench_reference_args.$$
  rc=$?
  if [ "$rc" -ne 2 ] || ! grep -q 'bench_reference:' /tmp/bench_reference_args.$$; then
    echo "FAIL: bench_reference $* gave exit $rc: $(cat /tmp/bench_reference_args.$$)"
    fail=1
  fi
}
expect2 --rounds=x
expect2 --repetitions=
expect2 --commit=no-such-revision-here
expect2 --frobnicate
expect2 --study=many
rm -f /tmp/bench_reference_args.$$
"$tool" --help | grep -q -- '--commit' || { echo "FAIL: --help names no --commit"; fail=1; }
"$tool" --help | grep -q -- '--scale' || { echo "FAIL: --help names no --scale"; fail=1; }
exit $fail
