#!/usr/bin/python3
"""Alarm rates of the residual diagnostics over a `radarcal study` folder.

Reads <study>/diagnostics.csv (one row per run x radar x test that ran) and
<study>/study.json, and prints for every test how often it failed: per radar
(a radar's false-alarm or detection rate) and, in the `any` rows, in how many
flights it failed on at least one radar. Each rate comes with its binomial 95%
interval (Wilson score). `p_below` is the share of marginal p-values below the
threshold, before the naming rule (forward selection) decides which effect a
warning names.

  /usr/bin/python3 tools/diagnostic_rates.py STUDY [STUDY ...] [--markdown]
      [--radar R1] [--tests range_offset,clock_offset]
"""

import argparse
import json
import math
import os
import sys

import pandas as pd

Z95 = 1.959963984540054


def wilson(successes, trials):
    """The Wilson score 95% interval of a binomial proportion."""
    if trials == 0:
        return math.nan, math.nan
    p = successes / trials
    denominator = 1.0 + Z95 * Z95 / trials
    centre = (p + Z95 * Z95 / (2.0 * trials)) / denominator
    half = Z95 * math.sqrt(p * (1.0 - p) / trials +
                           Z95 * Z95 / (4.0 * trials * trials)) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


def rate_row(study, test, radar, flags, marginal):
    n = len(flags)
    k = int(flags.sum())
    low, high = wilson(k, n)
    return {"study": study, "test": test, "radar": radar, "runs": n,
            "failed": k, "rate": k / n if n else math.nan,
            "ci_low": low, "ci_high": high,
            "p_below": float(marginal.mean()) if n else math.nan}


def study_rates(folder, radar_filter, test_filter):
    with open(os.path.join(folder, "study.json")) as f:
        config = json.load(f)
    threshold = config.get("batch", {}).get("diagnostics_p_threshold", 1e-3)
    name = config.get("problem", os.path.basename(folder.rstrip("/")))
    d = pd.read_csv(os.path.join(folder, "diagnostics.csv"),
                    dtype={"radar_id": str})
    runs = pd.read_csv(os.path.join(folder, "runs.csv"),
                       dtype={"radar_id": str})
    batch = runs[runs.estimator == "batch"]
    failed_runs = batch[batch.status != "converged"].run.nunique()
    d = d[d.estimator == "batch"]
    if test_filter:
        d = d[d.test.isin(test_filter)]
    rows = []
    for test, by_test in d.groupby("test", sort=True):
        for radar, g in by_test.groupby("radar_id", sort=True):
            if radar_filter and radar not in radar_filter:
                continue
            rows.append(rate_row(name, test, radar, g.failed,
                                 g.p_value < threshold))
        per_run = by_test.groupby("run")
        rows.append(rate_row(name, test, "any", per_run.failed.max(),
                             per_run.p_value.min() < threshold))
    return rows, threshold, failed_runs, batch.run.nunique()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("studies", nargs="+", help="study output folders")
    parser.add_argument("--markdown", action="store_true",
                        help="print a Markdown table")
    parser.add_argument("--radar", default="",
                        help="comma-separated radar ids (default: all)")
    parser.add_argument("--tests", default="",
                        help="comma-separated test names (default: all)")
    args = parser.parse_args()
    radars = [r for r in args.radar.split(",") if r]
    tests = [t for t in args.tests.split(",") if t]
    rows = []
    for folder in args.studies:
        folder_rows, threshold, failed, total = study_rates(folder, radars,
                                                            tests)
        rows += folder_rows
        print(f"# {folder}: {total} runs, {failed} batch failures "
              f"(no diagnostics), threshold p < {threshold:g}",
              file=sys.stderr)
    table = pd.DataFrame(rows)
    if table.empty:
        print("no diagnostics in these studies", file=sys.stderr)
        return 1
    if args.markdown:
        print("| problem | test | radar | runs | failed | rate | 95% CI | "
              "p < thr |")
        print("|---|---|---|---|---|---|---|---|")
        for r in table.itertuples():
            print(f"| {r.study} | {r.test} | {r.radar} | {r.runs} | "
                  f"{r.failed} | {100 * r.rate:.1f}% | "
                  f"{100 * r.ci_low:.1f}–{100 * r.ci_high:.1f}% | "
                  f"{100 * r.p_below:.1f}% |")
    else:
        with pd.option_context("display.max_rows", None,
                               "display.width", 160):
            print(table.to_string(index=False, float_format=lambda v:
                                  f"{v:.4f}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
