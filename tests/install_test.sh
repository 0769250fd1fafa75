#!/usr/bin/env bash
# The installed tree, used as a stranger would. `cmake --install` into a
# temporary prefix, which is then moved (nothing may point back at the build or
# the sources), and:
#  - no internal header is installed; radarcal.h and version.h are;
#  - the README's "Using radarcal from C++" example builds against the prefix
#    with find_package(radarcal), and its calibration.json of a bundled flight
#    equals the installed CLI's (every number exactly; wall times aside);
#  - the moved CLI finds its bundled data: demo runs, study writes the paper's
#    numbers; without the data it fails (exit 2, a clear message, no output);
#    --data_dir and RADARCAL_DATA_DIR point it at a moved data folder;
#  - the installed Python module imports from the prefix (when it was built).
# usage: install_test.sh BUILD_DIR SOURCE_DIR CXX_LAUNCHER PYTHON_MODULE(ON|OFF)
set -euo pipefail
build=$1 source=$2 launcher=$3 python_module=$4
# A fixed folder in the build tree (not mktemp): the consumer's compile lines
# stay the same from run to run, so a compiler launcher such as ccache hits.
work=$build/install_test
rm -rf "$work"
mkdir -p "$work"
unset RADARCAL_DATA_DIR
cmake --install "$build" --prefix "$work/stage" > /dev/null
mv "$work/stage" "$work/prefix"
P=$work/prefix
cd "$work"

fail() { echo "install_test: $*" >&2; exit 1; }
for internal in cost_functions batch_problem information initialization; do
  [ ! -e "$P/include/radarcal/estimators/$internal.h" ] ||
    fail "internal header estimators/$internal.h is installed"
done
[ -f "$P/include/radarcal/radarcal.h" ] || fail "no radarcal/radarcal.h"
[ -f "$P/include/radarcal/version.h" ] || fail "no radarcal/version.h"
[ -f "$P/lib/cmake/radarcal/radarcalConfigVersion.cmake" ] || fail "no version file"

# A short bundled flight, simulated and calibrated by the moved CLI.
"$P/bin/radarcal" simulate --problem="$P/share/radarcal/problems/stress_short_90s.json" \
  --seed=3 --output_dir=flight > /dev/null
"$P/bin/radarcal" calibrate --network=flight/network.json \
  --measurements=flight/measurements.csv --estimator=batch --output_dir=cli > /dev/null

# The README's C++ example against the prefix.
/usr/bin/python3 "$source/tests/readme_examples.py" "$source/README.md" . \
  consumer/CMakeLists.txt consumer/main.cc
cmake -S consumer -B consumer/build -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$P" ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER=$launcher} > /dev/null
cmake --build consumer/build > /dev/null
consumer/build/consumer flight/network.json flight/measurements.csv > consumer.json
/usr/bin/python3 "$source/tests/same_calibration.py" consumer.json cli/calibration.json ||
  fail "the consumer's calibration.json differs from the CLI's"

# The moved CLI finds its data by itself.
"$P/bin/radarcal" demo > demo.txt || fail "demo from the moved prefix failed"
"$P/bin/radarcal" study --runs=2 --threads=1 --progress=none --output_dir=study > /dev/null
/usr/bin/python3 - <<'PY' || fail "study.json has no paper numbers"
import json
paper = json.load(open("study/summary.json"))["paper"]
assert isinstance(paper, dict) and paper, paper
PY

# Without its data: a clear error, exit 2, nothing written (a source path
# compiled in, as RADARCAL_SOURCE_DIR was, would still find the sources' data).
mv "$P/share/radarcal" "$work/data_elsewhere"
set +e
"$P/bin/radarcal" study --runs=2 --progress=none --output_dir=study2 > /dev/null 2> err.txt
code=$?
set -e
[ "$code" -eq 2 ] || fail "study without data: exit $code, expected 2"
grep -q "data folder (problems/, data/) not found" err.txt ||
  fail "study without data: unclear message: $(cat err.txt)"
[ ! -e study2 ] || fail "study without data wrote study2/"
"$P/bin/radarcal" demo --data_dir="$work/data_elsewhere" > /dev/null ||
  fail "demo --data_dir failed"
RADARCAL_DATA_DIR="$work/data_elsewhere" "$P/bin/radarcal" demo > /dev/null ||
  fail "demo with RADARCAL_DATA_DIR failed"
mv "$work/data_elsewhere" "$P/share/radarcal"

if [ "$python_module" = ON ]; then
  PYTHONPATH="$P/lib/python3/dist-packages:$source/tests" PREFIX="$P" \
    /usr/bin/python3 - <<'PY' ||
import os
import radarcal
import same_calibration
prefix = os.environ["PREFIX"]
assert radarcal.__file__.startswith(prefix), radarcal.__file__
assert os.path.samefile(radarcal.data_dir(), prefix + "/share/radarcal")
flight = radarcal.read_flight("flight/network.json", "flight/measurements.csv")
result = radarcal.calibrate(flight)
assert same_calibration.same(result.to_json(),
                             open("cli/calibration.json").read()) is None
PY
    fail "the installed Python module"
fi
echo "install_test: ok (prefix moved, consumer == CLI, data found, python $python_module)"
