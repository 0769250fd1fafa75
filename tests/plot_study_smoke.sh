#!/usr/bin/env bash
# Smoke test of tools/plot_study.py: runs a tiny study (20 runs of
# problems/stress_short_90s.json), draws its figures and checks that the five
# PNG files exist and are not empty.
#
# Usage: tests/plot_study_smoke.sh RADARCAL_BINARY SOURCE_DIR
# Needs /usr/bin/python3 with numpy, pandas and matplotlib.
# Exit status: 0 ok, 1 a step failed or a figure is missing or empty, 2 usage.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 RADARCAL_BINARY SOURCE_DIR" >&2
  exit 2
fi
radarcal=$1
source_dir=$2

TMP=$(mktemp -d "${TMPDIR:-/tmp}/plot_study_smoke.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

if ! "$radarcal" study --problem="$source_dir/problems/stress_short_90s.json" \
    --runs=20 --threads=1 --progress=none --output_dir="$TMP/s" \
    >"$TMP/study.log" 2>&1; then
  echo "FAIL: radarcal study failed:" >&2
  cat "$TMP/study.log" >&2
  exit 1
fi

if ! /usr/bin/python3 "$source_dir/tools/plot_study.py" "$TMP/s" \
    >"$TMP/plot.log" 2>&1; then
  echo "FAIL: plot_study.py failed:" >&2
  cat "$TMP/plot.log" >&2
  exit 1
fi

status=0
for figure in before_after improvement worse_initial better_initial \
    error_vs_crlb; do
  if [[ ! -s "$TMP/s/figures/$figure.png" ]]; then
    echo "FAIL: $figure.png is missing or empty" >&2
    status=1
  fi
done
if [[ $status -eq 0 ]]; then
  echo "PASS: plot_study.py wrote 5 figures"
fi
exit $status
