#!/usr/bin/env bash
# Regenerates the simulated seeds of the fuzz corpora (tests/fuzz/corpus/*/sim_*)
# from corpus/problem/tiny.json: a 10 s flight of 2 radars, 10 detections, so
# each seed stays under 2 KB. The other seeds are the bad-input corpus and the
# valid companion files (tests/data/bad, tests/data/good), which tools/fuzz
# adds at run time. Usage: tests/fuzz/make_seeds.sh build/radarcal
set -euo pipefail
radarcal=$(realpath "${1:?usage: make_seeds.sh path/to/radarcal}")
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for format in csv sapient asterix048; do
  "$radarcal" simulate --problem="$here/corpus/problem/tiny.json" --seed=1 \
    --write_sigmas --format=$format --output_dir="$work/$format" >/dev/null
done
cp "$work/csv/measurements.csv" "$here/corpus/measurements/sim_tiny.csv"
cp "$work/csv/network.json" "$here/corpus/network/sim_network.json"
cp "$work/sapient/network.json" "$here/corpus/network/sim_network_sapient.json"
cp "$work/asterix048/network.json" "$here/corpus/network/sim_network_asterix.json"
cp "$work/sapient/flight.sapient" "$here/corpus/sapient/sim_tiny.sapient"
cp "$work/asterix048/flight.ast" "$here/corpus/asterix/sim_tiny.ast"
cp "$work/asterix048/flight.pcap" "$here/corpus/asterix/sim_tiny.pcap"
cp "$work/asterix048/flight.pcap" "$here/corpus/pcap/sim_tiny.pcap"
# The drone log and the route inputs: a log of the same flight (its first 8
# fixes), and the plan of that network as route.csv and mission.plan, each
# behind the route harness's format byte (0: csv, 1: plan).
"$radarcal" simulate --problem="$here/corpus/problem/tiny.json" --seed=1 \
  --drone_log_sigma_m=3 --output_dir="$work/log" >/dev/null
head -9 "$work/log/drone_log.csv" > "$here/corpus/telemetry/sim_tiny.csv"
"$radarcal" plan --problem="$here/corpus/problem/tiny.json" \
  --target_sigma_deg=1 --output_dir="$work/plan" >/dev/null
{ printf '0'; cat "$work/plan/route.csv"; } > "$here/corpus/route/sim_route.csv"
{ printf '1'; cat "$work/plan/mission.plan"; } \
  > "$here/corpus/route/sim_mission.plan"
