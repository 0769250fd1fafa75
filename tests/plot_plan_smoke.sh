#!/usr/bin/env bash
# Smoke test of tools/plot_plan.py: plans the paper's 3-radar flight for
# tau = 0.1 deg, draws it and checks that plan.png exists and is not empty;
# then checks that a folder without a plan exits 2.
#
# Usage: tests/plot_plan_smoke.sh RADARCAL_BINARY SOURCE_DIR
# Needs /usr/bin/python3 with numpy and matplotlib.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 RADARCAL_BINARY SOURCE_DIR" >&2
  exit 2
fi
radarcal=$1
source_dir=$2
TMP=$(mktemp -d "${TMPDIR:-/tmp}/plot_plan_smoke.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

"$radarcal" plan --problem="$source_dir/problems/paper_3radar.json" \
    --target_sigma_deg=0.1 --output_dir="$TMP/plan" >/dev/null
/usr/bin/python3 "$source_dir/tools/plot_plan.py" --radarcal "$radarcal" \
    "$TMP/plan" >/dev/null
if [[ ! -s "$TMP/plan/plan.png" ]]; then
  echo "FAIL: plan.png is missing or empty" >&2
  exit 1
fi
mkdir "$TMP/empty"
set +e
/usr/bin/python3 "$source_dir/tools/plot_plan.py" --radarcal "$radarcal" \
    "$TMP/empty" 2>"$TMP/err"
code=$?
set -e
if [[ $code -ne 2 ]] || ! grep -qF "plan.json:0: missing" "$TMP/err"; then
  echo "FAIL: a folder without a plan gave exit $code:" >&2
  cat "$TMP/err" >&2
  exit 1
fi
echo "PASS: plot_plan.py drew a planned flight"
