#!/usr/bin/env bash
# Smoke test of tools/plot_routes.py: draws the two paper problems from the
# flights radarcal simulates and checks that both PNG files exist and are not
# empty and that the table has a row per radar (3 + 4); then checks that a
# problem radarcal rejects exits 2 with radarcal's own message.
#
# Usage: tests/plot_routes_smoke.sh RADARCAL_BINARY SOURCE_DIR
# Needs /usr/bin/python3 with numpy and matplotlib.
# Exit status: 0 ok, 1 a check failed, 2 usage.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 RADARCAL_BINARY SOURCE_DIR" >&2
  exit 2
fi
radarcal=$1
source_dir=$2

TMP=$(mktemp -d "${TMPDIR:-/tmp}/plot_routes_smoke.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

if ! /usr/bin/python3 "$source_dir/tools/plot_routes.py" --radarcal "$radarcal" \
    --output_dir "$TMP/routes" "$source_dir/problems/paper_3radar.json" \
    "$source_dir/problems/paper_4radar.json" >"$TMP/table.txt" 2>&1; then
  echo "FAIL: plot_routes.py failed:" >&2
  cat "$TMP/table.txt" >&2
  exit 1
fi

status=0
for figure in paper_3radar paper_4radar; do
  if [[ ! -s "$TMP/routes/$figure.png" ]]; then
    echo "FAIL: $figure.png is missing or empty" >&2
    status=1
  fi
done
rows=$(grep -cE '^   R[0-9]+ ' "$TMP/table.txt" || true)
if [[ $rows -ne 7 ]]; then
  echo "FAIL: the table has $rows radar rows, expected 7:" >&2
  cat "$TMP/table.txt" >&2
  status=1
fi

bad="$source_dir/tests/data/bad/problem_unknown_key.json"
set +e
/usr/bin/python3 "$source_dir/tools/plot_routes.py" --radarcal "$radarcal" \
    "$bad" >"$TMP/bad.out" 2>"$TMP/bad.err"
code=$?
set -e
if [[ $code -ne 2 ]] || ! grep -qF "$bad:/sensor/azimuth_bias: unknown key" \
    "$TMP/bad.err"; then
  echo "FAIL: a rejected problem gave exit $code and:" >&2
  cat "$TMP/bad.err" >&2
  status=1
fi
if [[ $status -eq 0 ]]; then
  echo "PASS: plot_routes.py drew 2 routes from radarcal simulate"
fi
exit $status
