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
