"""Draw a calibration flight planned by `radarcal plan` to PLAN_DIR/plan.png.

Reads what plan wrote: plan.json (the radars, their detection ranges and
predicted bounds, the target, flight time, floor, clusters) and problem.json
(the planned route as a problem file). The flown path, rounded turns included,
comes from `radarcal simulate --problem=PLAN_DIR/problem.json` (its
trajectory_truth.csv every second), so the figure shows the path the
simulator and the bound use, not a redrawn polyline.

The figure: each radar (triangle) with its coverage circle at the flight
height and its predicted bound, the route coloured by time from take-off
(circle) to the end (square), and each cluster's centre (cross).

Usage (run with /usr/bin/python3; needs numpy, matplotlib and a built radarcal:
--radarcal, else $RADARCAL, else build/radarcal of this source tree):
  /usr/bin/python3 tools/plot_plan.py PLAN_DIR
Exit status: 0 ok, 2 bad input (radarcal's own message on stderr).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def radarcal_binary(given):
    if given:
        return given
    if os.environ.get("RADARCAL"):
        return os.environ["RADARCAL"]
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.join(os.path.dirname(here), "build", "radarcal")


def flown_path(radarcal, problem_path):
    """(t, east, north) of the simulated flight of the planned route."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "sim")
        run = subprocess.run(
            [radarcal, "simulate", "--problem=" + problem_path, "--seed=1",
             "--trajectory_step_s=1", "--output_dir=" + out],
            capture_output=True, text=True)
        if run.returncode != 0:
            sys.stderr.write(run.stderr)
            sys.exit(2)
        with open(os.path.join(out, "trajectory_truth.csv")) as f:
            rows = [r for r in csv.DictReader(
                line for line in f if not line.startswith("#"))]
    return ([float(r["time_s"]) for r in rows],
            [float(r["east_m"]) for r in rows],
            [float(r["north_m"]) for r in rows])


def draw(plan, path, output):
    t, east, north = path
    fig, ax = plt.subplots(figsize=(8, 7))
    height = plan["height_m"]
    for radar in plan["radars"]:
        x, y = radar["east_m"], radar["north_m"]
        reach = radar["detection_range_m"]
        if reach > 0:
            horizontal = math.sqrt(max(reach ** 2 - height ** 2, 0.0))
            ax.add_patch(plt.Circle((x, y), horizontal, fill=False,
                                    color="0.6", lw=0.8, ls="--"))
        ax.plot(x, y, "k^", ms=9)
        bound = radar["crlb_deg"]
        label = radar["radar_id"] + ("" if bound is None else
                               "\n%.4f\N{DEGREE SIGN}" % bound)
        ax.annotate(label, (x, y), textcoords="offset points", xytext=(8, 6),
                    fontsize=9)
    points = ax.scatter(east, north, c=t, s=3, cmap="viridis")
    ax.plot(east[0], north[0], "o", color="tab:red", ms=8, label="take-off")
    ax.plot(east[-1], north[-1], "s", color="tab:red", ms=7, label="end")
    for cluster in plan["clusters"]:
        cx, cy = cluster["centre_enu_m"]
        ax.plot(cx, cy, "x", color="tab:orange", ms=8)
    fig.colorbar(points, ax=ax, label="time from take-off (s)")
    ax.set_aspect("equal")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_title(
        "planned flight for \N{GREEK SMALL LETTER TAU} = %g\N{DEGREE SIGN}: "
        "%.0f s (floor %.0f s, transit %.0f s)\npredicted bound per radar"
        % (plan["target_sigma_deg"], plan["flight_s"], plan["floor_s"],
           plan["transit_s"]), fontsize=10)
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(output, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("plan_dir")
    parser.add_argument("--radarcal", default="")
    args = parser.parse_args()
    plan_json = os.path.join(args.plan_dir, "plan.json")
    problem_json = os.path.join(args.plan_dir, "problem.json")
    for path in (plan_json, problem_json):
        if not os.path.isfile(path):
            sys.stderr.write("%s:0: missing (run radarcal plan first)\n" % path)
            return 2
    with open(plan_json) as f:
        plan = json.load(f)
    path = flown_path(radarcal_binary(args.radarcal), problem_json)
    output = os.path.join(args.plan_dir, "plan.png")
    draw(plan, path, output)
    print("wrote " + output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
