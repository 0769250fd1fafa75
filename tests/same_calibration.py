#!/usr/bin/python3
"""Compares two calibration.json files exactly (every key, numbers to the last
bit) but for the wall times, which no two runs share (solver.solve_time_s).

usage: same_calibration.py A.json B.json   (exit 1 and the first difference)
"""
import json
import sys


def without_wall_times(calibration):
    for result in calibration.get("results", []):
        result.get("solver", {}).pop("solve_time_s", None)
    return calibration


def first_difference(a, b, where="$"):
    if type(a) is not type(b):
        return f"{where}: {a!r} != {b!r}"
    if isinstance(a, dict):
        for key in sorted(set(a) | set(b)):
            if key not in a or key not in b:
                return f"{where}.{key}: only in one file"
            found = first_difference(a[key], b[key], f"{where}.{key}")
            if found:
                return found
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where}: {len(a)} != {len(b)} entries"
        for i, (x, y) in enumerate(zip(a, b)):
            found = first_difference(x, y, f"{where}[{i}]")
            if found:
                return found
        return None
    return None if a == b else f"{where}: {a!r} != {b!r}"


def same(text_a, text_b):
    """None when equal but for wall times, else the first difference."""
    return first_difference(without_wall_times(json.loads(text_a)),
                            without_wall_times(json.loads(text_b)))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    difference = same(open(sys.argv[1]).read(), open(sys.argv[2]).read())
    if difference:
        print(f"{sys.argv[1]} vs {sys.argv[2]}: {difference}", file=sys.stderr)
        sys.exit(1)
