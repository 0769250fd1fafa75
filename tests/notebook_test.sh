#!/usr/bin/env bash
# Executes the example notebook headless, as a reader would open it: fails on
# any cell error (nbconvert's exit code) and when the committed notebook holds
# outputs (they are made here, into the build folder, never committed).
# usage: notebook_test.sh NOTEBOOK OUTPUT_DIR
set -euo pipefail
notebook=$1 out=$2
/usr/bin/python3 - "$notebook" <<'PY'
import json, sys
cells = json.load(open(sys.argv[1]))["cells"]
stored = [i for i, c in enumerate(cells) if c.get("outputs") or c.get("execution_count")]
if stored:
    sys.exit(f"{sys.argv[1]}: cells {stored} hold outputs; commit it cleared")
PY
mkdir -p "$out"
start=$(date +%s)
jupyter-nbconvert --to notebook --execute --ExecutePreprocessor.timeout=120 \
  --output-dir "$out" --output "$(basename "$notebook")" "$notebook"
/usr/bin/python3 - "$out/$(basename "$notebook")" <<'PY'
import json, sys
cells = json.load(open(sys.argv[1]))["cells"]
figures = sum("image/png" in o.get("data", {}) for c in cells for o in c.get("outputs", []))
errors = [o for c in cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
assert not errors, errors
assert figures >= 4, f"{figures} figures, expected 4"
print(f"notebook: {figures} figures")
PY
echo "notebook executed in $(( $(date +%s) - start )) s -> $out"
