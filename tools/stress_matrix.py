"""The stress matrix: every stress problem and both paper problems through
`radarcal study`, and one Markdown table of how each estimator stands against the
Cramer-Rao bound.

For each row it runs (or resumes) a study of RUNS flights and reads the study's
summary.json and timings.json. Faults the batch model can absorb get the matching
option (--estimate_time_offset, --estimate_range_bias), and those rows are repeated
without it. All rows of a problem fly the same seeds, so a row without the option
is compared with the bound of the row with it (the bound that covers the fault).

Columns, per estimator: RMS error of the constant azimuth error after calibration
(all radars pooled), efficiency (RMS error / RMS CRLB), NEES (mean of
(error / reported sigma)^2; batch only, the baseline's sigma is a heuristic), worst
|error|, share of failed runs, mean wall time per calibration.

Usage (from the repository root, after tools/setup):
  /usr/bin/python3 tools/stress_matrix.py [--runs 2000] [--threads 2]
      [--binary build/radarcal] [--work_dir build/stress] [--output FILE.md]
A study already finished in --work_dir is reused (resumed if it was cut short).
"""

import argparse
import json
import os
import subprocess
import sys

# (problem, label of the batch options, extra flags, name of the covering row)
ROWS = [
    ("paper_3radar", "default", [], None),
    ("paper_4radar", "default", [], None),
    ("stress_clutter", "default", [], None),
    ("stress_clutter_azimuth", "default", [], None),
    ("stress_clutter10", "default", [], None),
    ("stress_clutter25", "default", [], None),
    ("stress_clutter_azimuth10", "default", [], None),
    ("stress_clutter_azimuth25", "default", [], None),
    ("stress_student_t3", "default", [], None),
    ("stress_student_t5", "default", [], None),
    ("stress_mixture", "default", [], None),
    ("stress_sigma_misfit", "default", [], None),
    ("stress_dropouts", "default", [], None),
    # Faults the automatic model choice covers (the default, --model=auto):
    # the default row, the explicit flag, and the constant model.
    ("stress_clock_offset", "default", [], None),
    ("stress_clock_offset_small", "default", [], None),
    ("stress_clock_offset_large", "default", [], None),
    ("stress_range_bias", "default", [], None),
    ("stress_range_bias_small", "default", [], None),
    ("stress_climb", "default", [], None),
    ("stress_climb_small", "default", [], None),
    ("stress_clock_offset", "--estimate_time_offset", ["--estimate_time_offset"], None),
    ("stress_clock_offset", "none", ["--model=constant"], "stress_clock_offset/--estimate_time_offset"),
    ("stress_clock_offset_large", "--estimate_time_offset",
     ["--estimate_time_offset"], None),
    ("stress_clock_offset_large", "none", ["--model=constant"],
     "stress_clock_offset_large/--estimate_time_offset"),
    ("stress_range_bias", "--estimate_range_bias", ["--estimate_range_bias"], None),
    ("stress_range_bias", "none", ["--model=constant"], "stress_range_bias/--estimate_range_bias"),
    ("stress_2radar", "default", [], None),
    ("stress_compass_180", "default", [], None),
    ("stress_short_90s", "default", [], None),
    ("stress_3d", "default", [], None),
    ("stress_8radar", "default", [], None),
    # The drone height of 2D radars (issue 13): a climb needs the height profile;
    # antennas on terrain need nothing but the terrain-true height bound.
    ("stress_climb", "--height_model=profile", ["--height_model=profile"], None),
    ("stress_climb", "none", ["--model=constant"], "stress_climb/--height_model=profile"),
    ("stress_terrain", "default", [], None),
    # Azimuth errors the automatic choice models where the route separates
    # them (issue 13); on the paper route a harmonic and a range slope stay
    # unseparated (the bound is the model's fitted, constant when auto keeps
    # it), and the explicit term's row shows the price.
    ("stress_bearing_harmonic", "default", [], "unseparated"),
    ("stress_bearing_harmonic", "--azimuth_model=harmonic", ["--azimuth_model=harmonic"], None),
    ("stress_bearing_harmonic_circle", "default", [], None),
    ("stress_range_slope", "default", [], "unseparated"),
    ("stress_range_slope", "--azimuth_model=range", ["--azimuth_model=range"], None),
    ("stress_tilt", "default", [], None),
    ("stress_tilt_small", "default", [], None),
    ("stress_tilt", "--azimuth_model=tilt", ["--azimuth_model=tilt"], None),
    ("single_radar_log", "default", [], None),
]

TARGET_EFFICIENCY = 1.15
# Under clutter the bound is that of the inliers alone; the target allows 1.2.
TARGET_EFFICIENCY_CLUTTER = 1.2


def target_efficiency(problem):
    clutter = "clutter" in problem or "mixture" in problem
    return TARGET_EFFICIENCY_CLUTTER if clutter else TARGET_EFFICIENCY
TARGET_NEES = (0.8, 1.25)


def run_study(args, problem, label, flags):
    """Runs or resumes one study; returns its folder."""
    name = problem if label == "default" else problem + "_" + label.strip("-")
    folder = os.path.join(args.work_dir, name)
    command = [args.binary, "study",
               "--problem=" + os.path.join("problems", problem + ".json"),
               "--runs=%d" % args.runs, "--seed=%d" % args.seed,
               "--threads=%d" % args.threads, "--output_dir=" + folder,
               "--progress=lines"] + flags
    if os.path.exists(os.path.join(folder, "summary.json")):
        return folder
    if os.path.exists(os.path.join(folder, "study.json")):
        command.append("--resume")
    print("stress_matrix: " + " ".join(command), file=sys.stderr, flush=True)
    result = subprocess.run(command)
    if result.returncode != 0:
        sys.exit("stress_matrix: study %s failed (exit %d)" % (name, result.returncode))
    return folder


def load(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(folder, "timings.json")) as f:
        timings = json.load(f)
    by_estimator = {}
    for entry in summary["estimators"]:
        by_estimator[entry["estimator"]] = dict(entry)
    for entry in timings["estimators"]:
        by_estimator[entry["estimator"]]["mean_solve_ms"] = entry["mean_solve_ms"]
    return summary["runs"], by_estimator


def cell(value, fmt):
    return "–" if value is None else fmt % value


def row_cells(stats, runs, crlb_rms, with_nees):
    pooled = stats["all_radars"]
    converged = pooled["runs"] > 0
    rms = pooled["rms_deg"] if converged else None
    efficiency = rms / crlb_rms if (converged and crlb_rms) else None
    cells = [cell(rms, "%.4f"), cell(efficiency, "%.3f")]
    if with_nees:
        cells.append(cell(pooled["nees"] if converged else None, "%.3f"))
    cells += [cell(pooled["worst_abs_deg"] if converged else None, "%.3f"),
              "%.1f%%" % (100.0 * stats["failed_runs"] / runs),
              "%.1f" % stats["mean_solve_ms"]]
    return cells, efficiency


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--binary", default=os.path.join("build", "radarcal"))
    parser.add_argument("--work_dir", default=os.path.join("build", "stress"))
    parser.add_argument("--output", default=None, help="also write the table here")
    args = parser.parse_args()
    if not os.path.isfile(args.binary):
        sys.exit("stress_matrix: %s not found (run tools/setup first)" % args.binary)

    results = {}
    for problem, label, flags, _ in ROWS:
        folder = run_study(args, problem, label, flags)
        results[problem + "/" + label] = load(folder)

    lines = [
        "| problem | batch options | epoch_average RMS ° | eff. | worst ° | failed "
        "| ms | batch RMS ° | eff. | NEES | worst ° | failed | ms | targets |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for problem, label, _, covering in ROWS:
        runs, stats = results[problem + "/" + label]
        bound_stats = results[covering][1] if covering in results else stats
        crlb = bound_stats["batch"]["all_radars"]["rms_crlb_deg"]
        baseline, _ = row_cells(stats["epoch_average"], runs, crlb, False)
        batch, efficiency = row_cells(stats["batch"], runs, crlb, True)
        nees = stats["batch"]["all_radars"]["nees"]
        failed = stats["batch"]["failed_runs"]
        if covering == "unseparated":
            verdict = "the route cannot separate it"
        elif covering:
            verdict = "model lacks the fault"
        else:
            met = (efficiency is not None and efficiency <= target_efficiency(problem) and
                   failed == 0 and TARGET_NEES[0] <= nees <= TARGET_NEES[1])
            verdict = "met" if met else "MISSED"
        lines.append("| %s | %s | %s | %s | %s |" % (
            problem, label, " | ".join(baseline), " | ".join(batch), verdict))
    table = "\n".join(lines) + "\n"
    header = ("Stress matrix: %d runs per row, seed %d; RMS, worst: constant azimuth error "
              "after calibration, all radars pooled; eff.: RMS / RMS CRLB; targets: batch "
              "efficiency <= %.2f (%.2f with clutter), 0 failures, NEES in [%.2f, %.2f].\n\n" % (
                  args.runs, args.seed, TARGET_EFFICIENCY, TARGET_EFFICIENCY_CLUTTER, TARGET_NEES[0], TARGET_NEES[1]))
    sys.stdout.write(header + table)
    if args.output:
        with open(args.output, "w") as f:
            f.write(header + table)


if __name__ == "__main__":
    main()
