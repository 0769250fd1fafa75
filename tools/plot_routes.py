"""Plot and measure the drone routes of radarcal problem files, on the path the
simulator itself flies.

For every problem file (problems/*.json) given on the command line this tool

  * runs `radarcal simulate` on it (seed 1, --trajectory_step_s 0.1) and reads
    what that writes: network.json (the radars), truth.json (the problem's
    name, the flight's duration) and trajectory_truth.csv (the true path every
    0.1 s). radarcal validates the file and builds the route; nothing here
    rebuilds either, so the figures and numbers cannot drift from the
    simulator. From the problem file it reads only what simulate does not
    write: route.speed_mps, the number of waypoints and
    faults.detection_range_m (0 or absent: unlimited);
  * prints a table: rounded path length, flight duration, coverage margin, and
    per radar the minimum and maximum slant range, the shares of time the
    drone closes in / opens out in range, the share of time and the longest
    continuous interval with |radial speed| < 2 m/s, and, when some radar does
    not see the whole route (partial coverage), the share of time each radar
    sees the drone and the minimum / median / maximum number of radars seeing
    it;
  * optionally draws each problem (radars, detection-range circles, the shaded
    common coverage, the route coloured by time with direction arrows and
    start / end markers) to OUTPUT_DIR/<name>.png, and/or all given problems
    side by side into one figure (--combined).

Usage (run with /usr/bin/python3; needs numpy and matplotlib, and a built
radarcal: --radarcal, else $RADARCAL, else build/radarcal of this source tree,
else radarcal on PATH):
  /usr/bin/python3 tools/plot_routes.py --output_dir DIR problems/*.json
  /usr/bin/python3 tools/plot_routes.py --combined routes_paper.png \
      problems/paper_3radar.json problems/paper_4radar.json

Radial speed is d(slant range)/dt, by central differences of the slant range
on the 0.1 s samples (accurate to about 1e-3 m/s), with the drone on its true
path (heights included) and the radar at its antenna height. A radar "sees"
the drone when the slant range is within faults.detection_range_m. Shares and
intervals are measured on the 0.1 s grid; for a radar that does not see the
whole route they count only the time it sees the drone.
Exit status: 0 ok, 2 bad input (radarcal's message, `path:where: reason`, is
passed on) or radarcal not found.
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)
from matplotlib.collections import LineCollection  # noqa: E402

LOW_RADIAL_SPEED_MPS = 2.0   # |radial speed| below this counts as "low"
SAMPLE_STEP_S = 0.1          # time step of the simulated trajectory
SIMULATION_SEED = 1          # the route does not depend on it
PLOT_PADDING_M = 500.0       # view = radars and route plus this margin
ARROW_SPACING_M = 450.0      # one direction arrow per this much route...
ARROW_COUNT_MAX = 16         # ...but at most this many
PANEL_WIDTH_IN = 6.0         # width of one plot panel, inches
WIDE_ASPECT = 0.6            # a panel flatter than this spans a figure row
COVERAGE_COLOURS = ["#f3f9f0", "#dcefd5", "#c2e3b8", "#a6d49a"]
ALL_COVERAGE_COLOUR = "#dcefd5"
SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class InputError(Exception):
    """A problem radarcal rejects, or output of radarcal that cannot be
    read."""


# ----------------------------------------------------------------------------
# The flight, as radarcal simulates it.

def find_radarcal(given):
    """The radarcal binary: `given`, $RADARCAL, this tree's build/radarcal or
    radarcal on PATH."""
    candidates = [given, os.environ.get("RADARCAL"),
                  os.path.join(SOURCE_DIR, "build", "radarcal"),
                  shutil.which("radarcal")]
    for candidate in candidates:
        if candidate and os.path.isfile(candidate) \
                and os.access(candidate, os.X_OK):
            return candidate
    raise InputError("radarcal binary not found: give --radarcal, set "
                     "RADARCAL or build it into build/radarcal")


def simulate(radarcal, problem_path, folder):
    """Runs radarcal simulate on the problem into `folder`; radarcal's own
    message on failure."""
    result = subprocess.run(
        [radarcal, "simulate", f"--problem={problem_path}",
         f"--seed={SIMULATION_SEED}", f"--output_dir={folder}",
         f"--trajectory_step_s={SAMPLE_STEP_S}"],
        capture_output=True, text=True, check=False)
    if result.returncode != 0:
        message = result.stderr.strip() or f"exit {result.returncode}"
        raise InputError(message)


def read_json(path):
    try:
        with open(path, encoding="utf-8-sig") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: cannot read: {e}") from e


def load_flight(problem_path, folder):
    """The simulated flight in `folder` as a dict: name, path (the problem
    file), radars [(id, xyz)], times (k,), pos (k,3), vel (k,3), duration_s,
    speed, waypoints, detection_range_m."""
    truth = read_json(os.path.join(folder, "truth.json"))
    network = read_json(os.path.join(folder, "network.json"))
    csv_path = os.path.join(folder, "trajectory_truth.csv")
    try:
        data = np.atleast_1d(np.genfromtxt(csv_path, delimiter=",",
                                           names=True))
    except (OSError, ValueError) as e:
        raise InputError(f"{csv_path}: cannot read: {e}") from e
    times = np.asarray(data["time_s"], dtype=float)
    pos = np.column_stack([data["east_m"], data["north_m"], data["up_m"]])
    # The display fields simulate does not write; radarcal has validated
    # the file already.
    problem = read_json(problem_path)
    faults = problem.get("faults") or {}
    return {
        "name": truth["problem"],
        "path": problem_path,
        "radars": [(r["id"], np.array([r["east_m"], r["north_m"], r["up_m"]],
                                      dtype=float))
                   for r in network["radars"]],
        "times": times,
        "pos": pos,
        "vel": np.gradient(pos, times, axis=0),
        "duration_s": float(truth["flight_duration_s"]),
        "speed": float(problem["route"]["speed_mps"]),
        "waypoints": len(problem["route"]["waypoints_enu_m"]),
        "detection_range_m": float(faults.get("detection_range_m", 0.0)),
    }


def path_state(flight, times_s):
    """Positions (k,3) and velocities (k,3) at `times_s`, interpolated
    linearly between the 0.1 s samples (clamped to the flight)."""
    t = np.clip(np.atleast_1d(np.asarray(times_s, dtype=float)),
                flight["times"][0], flight["times"][-1])
    pos = np.column_stack([np.interp(t, flight["times"], flight["pos"][:, k])
                           for k in range(3)])
    vel = np.column_stack([np.interp(t, flight["times"], flight["vel"][:, k])
                           for k in range(3)])
    return pos, vel


def sample_times(flight, step_s):
    """0, step, 2 step, ... and the end of the flight."""
    end = flight["duration_s"]
    return np.append(np.arange(0.0, end, step_s), end)


def length_m(flight):
    return flight["duration_s"] * flight["speed"]


# ----------------------------------------------------------------------------
# Statistics.

def longest_run(mask):
    """Length (in samples) of the longest run of True in a boolean array."""
    best = run = 0
    for value in mask:
        run = run + 1 if value else 0
        best = max(best, run)
    return best


def route_statistics(flight):
    """Per-radar and network statistics of the path (module docstring)."""
    times, pos = flight["times"], flight["pos"]
    detection = flight["detection_range_m"]
    radars = []
    seen_all = []
    for rid, xyz in flight["radars"]:
        slant = np.linalg.norm(pos - xyz, axis=1)
        radial = np.gradient(slant, times)
        if detection > 0:
            seen = slant <= detection
        else:
            seen = np.ones(len(times), dtype=bool)
        seen_all.append(seen)
        n_seen = max(int(seen.sum()), 1)
        low = (np.abs(radial) < LOW_RADIAL_SPEED_MPS) & seen
        radars.append({
            "id": rid,
            "min_range_m": float(slant.min()),
            "max_range_m": float(slant.max()),
            "closing": float(((radial <= -LOW_RADIAL_SPEED_MPS) & seen).sum()
                             / n_seen),
            "opening": float(((radial >= LOW_RADIAL_SPEED_MPS) & seen).sum()
                             / n_seen),
            "low_share": float(low.sum() / n_seen),
            "low_longest_s": longest_run(low) * SAMPLE_STEP_S,
            "seen_share": float(seen.mean()),
        })
    count = np.sum(seen_all, axis=0)
    stats = {
        "length_m": length_m(flight),
        "duration_s": flight["duration_s"],
        "radars": radars,
        "partial": bool(np.any(count < len(flight["radars"]))),
        "seeing_min": int(count.min()),
        "seeing_median": float(np.median(count)),
        "seeing_max": int(count.max()),
        "margin_m": (detection - max(r["max_range_m"] for r in radars))
        if detection > 0 else math.inf,
    }
    if len(flight["radars"]) == 2:
        stats["baseline_offset"] = baseline_offset(flight)
    return stats


def baseline_offset(flight):
    """(min, max) signed horizontal distance of the path from the line through
    two radars (positive on its left, looking from the first to the second)."""
    pos = flight["pos"]
    a = flight["radars"][0][1][:2]
    b = flight["radars"][1][1][:2]
    u = (b - a) / np.linalg.norm(b - a)
    offset = u[0] * (pos[:, 1] - a[1]) - u[1] * (pos[:, 0] - a[0])
    return float(offset.min()), float(offset.max())


def format_height(flight):
    low, high = flight["pos"][:, 2].min(), flight["pos"][:, 2].max()
    if high - low < 0.05:
        return f"height {low:.4g} m"
    return f"height {low:.4g} to {high:.4g} m"


def format_table(flight, stats):
    """The printed table of one problem (see the module docstring)."""
    lines = [f"== {flight['name']} ({flight['path']})",
             f"   rounded length {stats['length_m']:.1f} m, duration "
             f"{stats['duration_s']:.1f} s at {flight['speed']:g} m/s, "
             f"{flight['waypoints']} waypoints, {format_height(flight)}"]
    detection = flight["detection_range_m"]
    if stats["partial"]:
        lines.append(f"   detection range {detection:g} m;"
                     " partial coverage (some radars do not see the whole "
                     "route); shares below are of the time a radar sees the "
                     "drone")
    elif math.isfinite(stats["margin_m"]):
        lines.append(f"   detection range {detection:g} m;"
                     f" coverage margin (range minus largest slant range to "
                     f"any radar) {stats['margin_m']:.0f} m")
    if "baseline_offset" in stats:
        lo, hi = stats["baseline_offset"]
        lines.append(f"   distance from the line through both radars: "
                     f"{lo:.0f} .. {hi:.0f} m (signed)")
    header = (f"   {'radar':<6}{'min rng m':>10}{'max rng m':>10}"
              f"{'closing':>9}{'opening':>9}{'|vr|<2':>8}{'longest s':>10}")
    if stats["partial"]:
        header += f"{'seen':>7}"
    lines.append(header)
    for s in stats["radars"]:
        row = (f"   {s['id']:<6}{s['min_range_m']:>10.0f}"
               f"{s['max_range_m']:>10.0f}{100 * s['closing']:>8.0f}%"
               f"{100 * s['opening']:>8.0f}%{100 * s['low_share']:>7.1f}%"
               f"{s['low_longest_s']:>10.1f}")
        if stats["partial"]:
            row += f"{100 * s['seen_share']:>6.0f}%"
        lines.append(row)
    if stats["partial"]:
        lines.append(f"   radars seeing the drone: min {stats['seeing_min']},"
                     f" median {stats['seeing_median']:g}, max "
                     f"{stats['seeing_max']}")
    return "\n".join(lines)


# ----------------------------------------------------------------------------
# Plotting.

def plot_view(flight):
    """(lower-left, upper-right) corners of the plotted area: the radars and
    the route plus a margin."""
    radars = [xyz[:2] for _, xyz in flight["radars"]]
    points = np.vstack([flight["pos"][:, :2]] + radars)
    lo = points.min(axis=0) - PLOT_PADDING_M
    hi = points.max(axis=0) + PLOT_PADDING_M
    return lo, hi


def coverage_height_m(flight):
    """The drone height the coverage is drawn for: the highest of the flight,
    the safe side of the range margin for antennas below the drone."""
    return float(flight["pos"][:, 2].max())


def _shade_coverage(ax, flight, lo, hi):
    """Shades where all radars see a drone at coverage_height_m or, when no
    point is seen by all (partial coverage), by how many radars see it."""
    detection = flight["detection_range_m"]
    if detection <= 0:
        return
    e = np.linspace(lo[0], hi[0], 500)
    n = np.linspace(lo[1], hi[1], 500)
    ee, nn = np.meshgrid(e, n)
    height = coverage_height_m(flight)
    count = np.zeros_like(ee)
    for _, xyz in flight["radars"]:
        slant = np.sqrt((ee - xyz[0]) ** 2 + (nn - xyz[1]) ** 2
                        + (height - xyz[2]) ** 2)
        count += slant <= detection
    total = len(flight["radars"])
    if count.max() >= total:
        ax.contourf(ee, nn, count, levels=[total - 0.5, total + 0.5],
                    colors=[ALL_COVERAGE_COLOUR])
        ax.fill([], [], color=ALL_COVERAGE_COLOUR, label="seen by all radars")
        return
    levels = [0.5, 1.5, 2.5, 3.5, total + 0.5]
    labels = ["seen by 1 radar", "by 2", "by 3", "by 4 or more"]
    ax.contourf(ee, nn, count, levels=levels, colors=COVERAGE_COLOURS)
    for colour, label in zip(COVERAGE_COLOURS, labels):
        ax.fill([], [], color=colour, label=label)


def _draw_radars(ax, flight):
    detection = flight["detection_range_m"]
    height = coverage_height_m(flight)
    for rid, xyz in flight["radars"]:
        if detection > 0:
            radius = math.sqrt(max(detection ** 2 - (height - xyz[2]) ** 2,
                                   0.0))
            ax.add_patch(plt.Circle(xyz[:2], radius, fill=False, ls="--",
                                    lw=0.8, color="0.45"))
        ax.plot(xyz[0], xyz[1], marker="^", ms=9, color="black", zorder=5)
        ax.annotate(rid, xyz[:2], xytext=(6, 6), textcoords="offset points",
                    fontsize=10, fontweight="bold", zorder=6)


def _draw_route(ax, flight):
    """The route coloured by time, its direction arrows and its start and
    end; returns the LineCollection."""
    dense_t = sample_times(flight, 0.5)
    dense, _ = path_state(flight, dense_t)
    segments = np.stack([dense[:-1, :2], dense[1:, :2]], axis=1)
    lines = LineCollection(segments, cmap="viridis", lw=2, zorder=3)
    lines.set_array(dense_t[:-1])
    ax.add_collection(lines)
    end = flight["duration_s"]
    arrows = int(min(max(length_m(flight) // ARROW_SPACING_M, 2),
                     ARROW_COUNT_MAX))
    for t in (np.arange(arrows) + 0.5) * end / arrows:
        p, v = path_state(flight, [t])
        tip = p[0, :2] + v[0, :2] / np.linalg.norm(v[0, :2])
        ax.annotate("", xy=tip, xytext=p[0, :2], zorder=4,
                    arrowprops={"arrowstyle": "-|>", "color": "black",
                                "lw": 1.0, "mutation_scale": 14})
    first, last = flight["pos"][0], flight["pos"][-1]
    ax.plot(first[0], first[1], "o", ms=8, color="tab:green",
            mec="black", zorder=6, label="start")
    ax.plot(last[0], last[1], "s", ms=8, color="tab:red",
            mec="black", zorder=6, label="end")
    return lines


def plot_problem(ax, flight, stats):
    """Draws one problem into `ax` and returns the route's LineCollection."""
    lo, hi = plot_view(flight)
    _shade_coverage(ax, flight, lo, hi)
    _draw_radars(ax, flight)
    lines = _draw_route(ax, flight)
    detection = flight["detection_range_m"]
    if detection > 0:
        ax.plot([], [], ls="--", lw=0.8, color="0.45",
                label=f"detection range {detection:g} m")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.grid(True, lw=0.3, alpha=0.6)
    ax.set_title(f"{flight['name']}: {stats['length_m']:.0f} m, "
                 f"{stats['duration_s']:.0f} s", fontsize=11)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=4,
              fontsize=7, frameon=False)
    return lines


def _layout(aspects, columns):
    """Rows of panel indices: up to `columns` panels per row, but a wide
    panel (height/width below WIDE_ASPECT) gets a row of its own."""
    rows, row = [], []
    for i, aspect in enumerate(aspects):
        if aspect < WIDE_ASPECT and columns > 1:
            if row:
                rows.append(row)
                row = []
            rows.append([i])
            continue
        row.append(i)
        if len(row) == columns:
            rows.append(row)
            row = []
    if row:
        rows.append(row)
    return rows


def save_figure(items, filename, columns):
    """Draws the (flight, stats) items into `filename`, in rows of `columns`
    panels (a wide panel spans a whole row)."""
    aspects = []
    for flight, _ in items:
        lo, hi = plot_view(flight)
        aspects.append((hi[1] - lo[1]) / (hi[0] - lo[0]))
    columns = min(columns, len(items))
    rows = _layout(aspects, columns)
    width = (PANEL_WIDTH_IN + 1.2) * columns
    heights = []
    for row in rows:
        panel_width = width / (columns if len(row) > 1 or columns == 1
                               or aspects[row[0]] >= WIDE_ASPECT else 1)
        panel_width = min(panel_width, width) - 1.2
        aspect = max(aspects[i] for i in row)
        heights.append(panel_width * min(max(aspect, 0.3), 1.3) + 1.6)
    fig = plt.figure(figsize=(width, sum(heights)))
    grid = fig.add_gridspec(len(rows), columns, height_ratios=heights)
    for r, row in enumerate(rows):
        for c, i in enumerate(row):
            spans_row = len(row) == 1 and aspects[i] < WIDE_ASPECT
            ax = fig.add_subplot(grid[r, :] if spans_row else grid[r, c])
            flight, stats = items[i]
            lines = plot_problem(ax, flight, stats)
            bar = fig.colorbar(lines, ax=ax, shrink=0.8, pad=0.02)
            bar.set_label("flight time (s)")
    fig.tight_layout()
    folder = os.path.dirname(filename)
    if folder:
        os.makedirs(folder, exist_ok=True)
    fig.savefig(filename, dpi=80 if len(items) > 2 else 100)
    plt.close(fig)


def parse_args(argv):
    parser = argparse.ArgumentParser(
        description="Plot and measure the routes of radarcal problem files, "
                    "as radarcal simulate flies them.")
    parser.add_argument("problems", nargs="+", help="problem files (*.json)")
    parser.add_argument("--radarcal",
                        help="the radarcal binary (default: $RADARCAL, "
                             "build/radarcal, radarcal on PATH)")
    parser.add_argument("--output_dir",
                        help="write one DIR/<name>.png per problem")
    parser.add_argument("--combined",
                        help="write all given problems side by side into "
                             "this PNG")
    parser.add_argument("--columns", type=int, default=3,
                        help="panels per row of --combined (default 3)")
    args = parser.parse_args(argv)
    if args.columns < 1:
        parser.error("--columns must be >= 1")
    return args


def main(argv):
    args = parse_args(argv)
    items = []
    try:
        radarcal = find_radarcal(args.radarcal)
        with tempfile.TemporaryDirectory(prefix="plot_routes.") as work:
            for i, filename in enumerate(args.problems):
                folder = os.path.join(work, str(i))
                simulate(radarcal, filename, folder)
                flight = load_flight(filename, folder)
                items.append((flight, route_statistics(flight)))
        for flight, stats in items:
            print(format_table(flight, stats))
        if args.output_dir:
            for item in items:
                save_figure([item], os.path.join(
                    args.output_dir, item[0]["name"] + ".png"), 1)
        if args.combined:
            save_figure(items, args.combined, args.columns)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
