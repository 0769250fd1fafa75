#!/usr/bin/python3
"""The README's output table against the files radarcal writes, run by CTest.

Runs simulate, calibrate (both estimators, --epoch_deltas), crlb and a 2-run
study, then checks:
- every CSV of the README's "Output files" table that these commands write has
  exactly the header the table lists (first backticked list of its row);
- every JSON file they write has "schema_version" equal to the README's and to
  kSchemaVersion in include/radarcal/io/schema.h (a bump must update both);
- no JSON key "id", and no "_rad" name in any of them (one vocabulary).

Usage: tests/output_schema_check.py RADARCAL_BINARY SOURCE_DIR
Exit status: 0 ok, 1 a mismatch (each printed), 2 usage or a command failed.
"""
import json
import os
import re
import subprocess
import sys
import tempfile


def readme_table(source_dir):
    """{(file, command): first backticked list of its row} of the table."""
    rows = {}
    text = open(os.path.join(source_dir, "README.md"), encoding="utf-8").read()
    section = text.split("### Output files", 1)[1].split("\n### ", 1)[0]
    section = section.split("\n## ", 1)[0]
    for line in section.splitlines():
        m = re.match(r"\| `([^`]+)` \(([^)]*)\) \| `([^`]*)`", line)
        if m:
            rows[(m.group(1), m.group(2))] = [
                c.strip() for c in m.group(3).split(",")]
    version = re.search(r'"schema_version": (\d+)', section)
    return rows, int(version.group(1)) if version else None


def header_version(source_dir):
    text = open(os.path.join(source_dir, "include/radarcal/io/schema.h"),
                encoding="utf-8").read()
    return int(re.search(r"kSchemaVersion = (\d+);", text).group(1))


def run(binary, *args):
    result = subprocess.run([binary, *args], capture_output=True, text=True)
    if result.returncode != 0:
        print(f"radarcal {' '.join(args)} failed ({result.returncode}):\n"
              f"{result.stderr}", file=sys.stderr)
        sys.exit(2)


def keys(value):
    """Every key of a JSON value, recursively."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield k
            yield from keys(v)
    elif isinstance(value, list):
        for v in value:
            yield from keys(v)


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    binary, source_dir = sys.argv[1], sys.argv[2]
    table, readme_version = readme_table(source_dir)
    version = header_version(source_dir)
    problems = []
    if readme_version != version:
        problems.append(f"README says schema_version {readme_version}, "
                        f"io/schema.h {version}")
    with tempfile.TemporaryDirectory() as tmp:
        sim, cal, crlb, study = (os.path.join(tmp, d)
                                 for d in ("sim", "cal", "crlb", "study"))
        run(binary, "simulate", "--seed=2", f"--output_dir={sim}")
        run(binary, "calibrate", f"--network={sim}/network.json",
            f"--measurements={sim}/measurements.csv", f"--output_dir={cal}",
            "--estimator=both", "--epoch_deltas")
        run(binary, "crlb", "--seed=2", f"--output_dir={crlb}")
        run(binary, "study",
            f"--problem={source_dir}/problems/stress_short_90s.json",
            "--runs=2", "--progress=none", f"--output_dir={study}")
        csvs = {("trajectory.csv", "calibrate, batch"): cal,
                ("residuals.csv", "calibrate"): cal,
                ("epoch_deltas.csv", "calibrate `--epoch_deltas`"): cal,
                ("trajectory_truth.csv", "simulate"): sim,
                ("runs.csv", "study"): study,
                ("timings.csv", "study"): study,
                ("diagnostics.csv", "study"): study,
                ("histograms.csv", "study"): study}
        for (name, command), folder in csvs.items():
            listed = table.get((name, command))
            if listed is None:
                problems.append(f"README table has no row {name} ({command})")
                continue
            with open(os.path.join(folder, name)) as f:
                header = f.readline().rstrip("\n").split(",")
            if header != listed:
                problems.append(f"{name}: header {header}\n  README {listed}")
        for folder, names in ((cal, ["calibration.json"]),
                              (sim, ["truth.json"]), (crlb, ["crlb.json"]),
                              (study, ["study.json", "summary.json",
                                       "timings.json"])):
            for name in names:
                with open(os.path.join(folder, name)) as f:
                    data = json.load(f)
                if data.get("schema_version") != version:
                    problems.append(f"{name}: schema_version "
                                    f"{data.get('schema_version')}")
                if name == "summary.json":
                    data.pop("paper", None)  # the paper's own numbers
                bad = sorted({k for k in keys(data)
                              if k == "id" or k.endswith("_rad")})
                if bad:
                    problems.append(f"{name}: keys {bad}")
        with open(os.path.join(study, "records.jsonl")) as f:
            for line in f:
                bad = sorted({k for k in keys(json.loads(line))
                              if k == "id" or k.endswith("_rad")})
                if bad:
                    problems.append(f"records.jsonl: keys {bad}")
                    break
    for p in problems:
        print(f"FAIL: {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
