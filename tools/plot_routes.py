"""Plot and measure the drone routes of radarcal problem files.

For every problem file (problems/*.json) given on the command line this tool

  * rebuilds the flown path exactly as src/sim/route.cc does: the waypoint
    polyline with every interior corner replaced by a circular arc of
    `turn_radius_m` tangent to both legs, flown at constant speed and height;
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
    side by side into one figure (--combined);
  * optionally compares the path with a trajectory_truth.csv written by
    `radarcal simulate` (--truth_csv), to check that both agree.

Usage (run with /usr/bin/python3; needs only numpy and matplotlib):
  /usr/bin/python3 tools/plot_routes.py --output_dir DIR problems/*.json
  /usr/bin/python3 tools/plot_routes.py --combined routes_paper.png \
      problems/paper_3radar.json problems/paper_4radar.json
  /usr/bin/python3 tools/plot_routes.py --truth_csv D/trajectory_truth.csv \
      problems/paper_4radar.json

Radial speed is d(slant range)/dt = v . (p - r) / |p - r| with the drone at its
route height and the radar at its antenna height, as in src/sim/simulator.cc. A
radar "sees" the drone when the slant range is within faults.detection_range_m
(0: unlimited). Shares and intervals are measured on a 0.1 s grid; for a radar
that does not see the whole route they count only the time it sees the drone.
Exit status: 0 ok, 2 bad input (missing or malformed file, invalid route),
1 the path disagrees with --truth_csv.
"""

import argparse
import json
import math
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)
from matplotlib.collections import LineCollection  # noqa: E402

LOW_RADIAL_SPEED_MPS = 2.0   # |radial speed| below this counts as "low"
SAMPLE_STEP_S = 0.1          # time grid of the statistics
DEFAULT_TURN_RADIUS_M = 50.0  # route.turn_radius_m when absent (problem.h)
TRUTH_TOLERANCE_M = 1e-3     # --truth_csv: largest accepted deviation
PLOT_PADDING_M = 500.0       # view = radars and route plus this margin
ARROW_SPACING_M = 450.0      # one direction arrow per this much route...
ARROW_COUNT_MAX = 16         # ...but at most this many
PANEL_WIDTH_IN = 6.0         # width of one plot panel, inches
WIDE_ASPECT = 0.6            # a panel flatter than this spans a figure row
COVERAGE_COLOURS = ["#f3f9f0", "#dcefd5", "#c2e3b8", "#a6d49a"]
ALL_COVERAGE_COLOUR = "#dcefd5"

TOP_KEYS = {"name", "description", "origin", "radars", "sensor", "route",
            "faults", "comment"}
RADAR_KEYS = {"id", "east_m", "north_m", "up_m", "sensor", "comment"}
ROUTE_KEYS = {"waypoints_enu_m", "speed_mps", "height_m", "heights_m",
              "turn_radius_m", "comment"}


class ProblemError(Exception):
    """A problem file that cannot be read, or a route that cannot be flown."""


# ----------------------------------------------------------------------------
# Reading a problem file (only what this tool needs; radarcal validates all).

def _number(obj, key, where, required=True, default=None):
    value = obj.get(key)
    if value is None:
        if required:
            raise ProblemError(f"{where}/{key}: required number is missing")
        return default
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not math.isfinite(value):
        raise ProblemError(f"{where}/{key}: must be a finite number, "
                           f"got {json.dumps(value)}")
    return float(value)


def _object(obj, key, where, required):
    value = obj.get(key)
    if value is None:
        if required:
            raise ProblemError(f"{where}/{key}: required object is missing")
        return {}
    if not isinstance(value, dict):
        raise ProblemError(f"{where}/{key}: must be a JSON object")
    return value


def _only_keys(obj, known, where):
    unknown = sorted(set(obj) - known)
    if unknown:
        raise ProblemError(f"{where}/{unknown[0]}: unknown key (known keys: "
                           f"{', '.join(sorted(known))})")


def load_problem(path):
    """Returns the problem file at `path` as a dict with the fields used here:
    name, radars [(id, xyz array)], route {waypoints (n,2), speed, height,
    turn_radius}, detection_range_m. Raises ProblemError with "path:where:"."""
    try:
        with open(path, encoding="utf-8-sig") as f:
            text = f.read()
    except OSError as e:
        raise ProblemError(f"{path}: cannot read: {e.strerror}") from e
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise ProblemError(f"{path}:{e.lineno}: invalid JSON: {e.msg}") from e
    if not isinstance(doc, dict):
        raise ProblemError(f"{path}:/: the document must be a JSON object")
    where = f"{path}:"
    _only_keys(doc, TOP_KEYS, where)
    name = doc.get("name")
    if not isinstance(name, str) or not name:
        raise ProblemError(f"{where}/name: required non-empty string")

    radars_json = doc.get("radars")
    if not isinstance(radars_json, list) or len(radars_json) < 2:
        raise ProblemError(f"{where}/radars: needs a list of at least 2 "
                           "radars")
    radars = []
    for i, r in enumerate(radars_json):
        rwhere = f"{where}/radars/{i}"
        if not isinstance(r, dict):
            raise ProblemError(f"{rwhere}: must be a JSON object")
        _only_keys(r, RADAR_KEYS, rwhere)
        rid = r.get("id")
        if not isinstance(rid, str) or not rid:
            raise ProblemError(f"{rwhere}/id: required non-empty string")
        if any(rid == other for other, _ in radars):
            raise ProblemError(f"{rwhere}/id: duplicate radar id '{rid}'")
        xyz = np.array([_number(r, k, rwhere)
                        for k in ("east_m", "north_m", "up_m")])
        radars.append((rid, xyz))

    route_json = _object(doc, "route", where, required=True)
    rwhere = f"{where}/route"
    _only_keys(route_json, ROUTE_KEYS, rwhere)
    points = route_json.get("waypoints_enu_m")
    if not isinstance(points, list) or len(points) < 2:
        raise ProblemError(f"{rwhere}/waypoints_enu_m: needs a list of at "
                           "least 2 waypoints")
    for i, p in enumerate(points):
        if not (isinstance(p, list) and len(p) == 2 and all(
                isinstance(c, (int, float)) and not isinstance(c, bool)
                for c in p)):
            raise ProblemError(f"{rwhere}/waypoints_enu_m: waypoint {i} must "
                               "be [east_m, north_m]")
    # A varying height (heights_m) is not rebuilt here: the tool takes its
    # highest value, which errs on the safe side of the range margin for
    # antennas below the drone; --truth_csv then disagrees in up_m.
    heights = route_json.get("heights_m")
    if isinstance(heights, list) and heights and all(
            isinstance(h, (int, float)) and not isinstance(h, bool)
            for h in heights):
        height = float(max(heights))
    else:
        height = _number(route_json, "height_m", rwhere)
    route = {
        "waypoints": np.array(points, dtype=float),
        "speed": _number(route_json, "speed_mps", rwhere),
        "height": height,
        "turn_radius": _number(route_json, "turn_radius_m", rwhere,
                               required=False, default=DEFAULT_TURN_RADIUS_M),
    }
    if route["speed"] <= 0:
        raise ProblemError(f"{rwhere}/speed_mps: must be > 0")
    if route["turn_radius"] < 0:
        raise ProblemError(f"{rwhere}/turn_radius_m: must be >= 0")

    faults = _object(doc, "faults", where, required=False)
    detection = _number(faults, "detection_range_m", f"{where}/faults",
                        required=False, default=0.0)
    if detection < 0:
        raise ProblemError(f"{where}/faults/detection_range_m: must be >= 0")
    return {"path": path, "name": name, "radars": radars, "route": route,
            "detection_range_m": detection}


# ----------------------------------------------------------------------------
# The flown path, as src/sim/route.cc builds it.

def build_path(route):
    """Returns the path as a dict: pieces (list of dicts, in flight order),
    length_m, speed, height. A piece is a line {start, direction} or an arc
    {centre, radius, start_angle, sweep}, both with start_m and length_m.
    Raises ProblemError for the routes route.cc rejects, with its message."""
    w = route["waypoints"]
    n = len(w)
    radius = route["turn_radius"]
    for i in range(n - 1):
        if np.linalg.norm(w[i + 1] - w[i]) < 1e-6:
            raise ProblemError(f"route: waypoints {i} and {i + 1} coincide")
    cut = np.zeros(n)
    turn = np.zeros(n)
    for i in range(1, n - 1):
        d_in = (w[i] - w[i - 1]) / np.linalg.norm(w[i] - w[i - 1])
        d_out = (w[i + 1] - w[i]) / np.linalg.norm(w[i + 1] - w[i])
        turn[i] = math.atan2(d_in[0] * d_out[1] - d_in[1] * d_out[0],
                             float(np.dot(d_in, d_out)))
        if abs(turn[i]) > 0.99 * math.pi:
            raise ProblemError(f"route: the route reverses direction at "
                               f"waypoint {i}; add a waypoint to turn around")
        cut[i] = radius * math.tan(abs(turn[i]) / 2.0)
    for i in range(n - 1):
        if cut[i] + cut[i + 1] > np.linalg.norm(w[i + 1] - w[i]) + 1e-9:
            raise ProblemError(
                f"route: the turn arcs at waypoints {i} and {i + 1} do not "
                "fit on the leg between them; reduce turn_radius_m or move "
                "the waypoints apart")
    pieces = []
    distance = 0.0
    for i in range(n - 1):
        leg = np.linalg.norm(w[i + 1] - w[i])
        direction = (w[i + 1] - w[i]) / leg
        length = leg - cut[i] - cut[i + 1]
        pieces.append({"arc": False, "start_m": distance, "length_m": length,
                       "start": w[i] + direction * cut[i],
                       "direction": direction})
        distance += length
        if i + 2 < n and cut[i + 1] > 0.0:
            sign = 1.0 if turn[i + 1] > 0.0 else -1.0
            left = np.array([-direction[1], direction[0]])
            arc_start = w[i + 1] - direction * cut[i + 1]
            centre = arc_start + sign * radius * left
            rel = arc_start - centre
            length = radius * abs(turn[i + 1])
            pieces.append({"arc": True, "start_m": distance,
                           "length_m": length, "centre": centre,
                           "radius": radius,
                           "start_angle": math.atan2(rel[1], rel[0]),
                           "sweep": turn[i + 1]})
            distance += length
    return {"pieces": pieces, "length_m": distance, "speed": route["speed"],
            "height": route["height"]}


def duration_s(path):
    return path["length_m"] / path["speed"]


def path_state(path, times_s):
    """Positions (k,3) and velocities (k,3) at `times_s`, clamped to the
    flight, exactly as FlightPath::Position / Velocity."""
    t = np.atleast_1d(np.asarray(times_s, dtype=float))
    d = np.clip(t * path["speed"], 0.0, path["length_m"])
    starts = np.array([p["start_m"] for p in path["pieces"]])
    index = np.maximum(np.searchsorted(starts, d, side="right") - 1, 0)
    pos = np.zeros((len(t), 3))
    vel = np.zeros((len(t), 3))
    pos[:, 2] = path["height"]
    for k, piece in enumerate(path["pieces"]):
        sel = index == k
        if not np.any(sel):
            continue
        along = np.minimum(d[sel] - piece["start_m"], piece["length_m"])
        if piece["arc"]:
            frac = along / piece["length_m"] if piece["length_m"] > 0 else 0.0
            angle = piece["start_angle"] + piece["sweep"] * frac
            pos[sel, 0] = piece["centre"][0] + piece["radius"] * np.cos(angle)
            pos[sel, 1] = piece["centre"][1] + piece["radius"] * np.sin(angle)
            vangle = piece["start_angle"] + piece["sweep"] * (
                d[sel] - piece["start_m"]) / piece["length_m"]
            sign = 1.0 if piece["sweep"] > 0 else -1.0
            vel[sel, 0] = -sign * np.sin(vangle) * path["speed"]
            vel[sel, 1] = sign * np.cos(vangle) * path["speed"]
        else:
            pos[sel, 0] = piece["start"][0] + along * piece["direction"][0]
            pos[sel, 1] = piece["start"][1] + along * piece["direction"][1]
            vel[sel, 0] = piece["direction"][0] * path["speed"]
            vel[sel, 1] = piece["direction"][1] * path["speed"]
    return pos, vel


def sample_times(path, step_s=SAMPLE_STEP_S):
    """0, step, 2 step, ... and the end of the flight."""
    end = duration_s(path)
    times = np.arange(0.0, end, step_s)
    return np.append(times, end)


# ----------------------------------------------------------------------------
# Statistics.

def longest_run(mask):
    """Length (in samples) of the longest run of True in a boolean array."""
    best = run = 0
    for value in mask:
        run = run + 1 if value else 0
        best = max(best, run)
    return best


def route_statistics(problem, path):
    """Per-radar and network statistics of the path (module docstring)."""
    times = sample_times(path)
    pos, vel = path_state(path, times)
    detection = problem["detection_range_m"]
    radars = []
    seen_all = []
    for rid, xyz in problem["radars"]:
        rel = pos - xyz
        slant = np.linalg.norm(rel, axis=1)
        radial = np.einsum("ij,ij->i", vel, rel) / slant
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
        "length_m": path["length_m"],
        "duration_s": duration_s(path),
        "radars": radars,
        "partial": bool(np.any(count < len(problem["radars"]))),
        "seeing_min": int(count.min()),
        "seeing_median": float(np.median(count)),
        "seeing_max": int(count.max()),
        "margin_m": (detection - max(r["max_range_m"] for r in radars))
        if detection > 0 else math.inf,
    }
    if len(problem["radars"]) == 2:
        stats["baseline_offset"] = baseline_offset(problem, pos)
    return stats


def baseline_offset(problem, pos):
    """(min, max) signed horizontal distance of the path from the line through
    two radars (positive on its left, looking from the first to the second)."""
    a = problem["radars"][0][1][:2]
    b = problem["radars"][1][1][:2]
    u = (b - a) / np.linalg.norm(b - a)
    offset = u[0] * (pos[:, 1] - a[1]) - u[1] * (pos[:, 0] - a[0])
    return float(offset.min()), float(offset.max())


def format_table(problem, stats):
    """The printed table of one problem (see the module docstring)."""
    r = problem["route"]
    lines = [f"== {problem['name']} ({problem['path']})",
             f"   rounded length {stats['length_m']:.1f} m, duration "
             f"{stats['duration_s']:.1f} s at {r['speed']:g} m/s, "
             f"{len(r['waypoints'])} waypoints, turn radius "
             f"{r['turn_radius']:g} m, height {r['height']:g} m"]
    if stats["partial"]:
        lines.append(f"   detection range {problem['detection_range_m']:g} m;"
                     " partial coverage (some radars do not see the whole "
                     "route); shares below are of the time a radar sees the "
                     "drone")
    elif math.isfinite(stats["margin_m"]):
        lines.append(f"   detection range {problem['detection_range_m']:g} m;"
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

def plot_view(problem, path):
    """(lower-left, upper-right) corners of the plotted area: the radars and
    the route plus a margin."""
    pos, _ = path_state(path, sample_times(path, 1.0))
    radars = [xyz[:2] for _, xyz in problem["radars"]]
    points = np.vstack([pos[:, :2]] + radars)
    lo = points.min(axis=0) - PLOT_PADDING_M
    hi = points.max(axis=0) + PLOT_PADDING_M
    return lo, hi


def _shade_coverage(ax, problem, lo, hi):
    """Shades where all radars see a drone at route height or, when no point
    is seen by all (partial coverage), by how many radars see it."""
    detection = problem["detection_range_m"]
    if detection <= 0:
        return
    e = np.linspace(lo[0], hi[0], 500)
    n = np.linspace(lo[1], hi[1], 500)
    ee, nn = np.meshgrid(e, n)
    height = problem["route"]["height"]
    count = np.zeros_like(ee)
    for _, xyz in problem["radars"]:
        slant = np.sqrt((ee - xyz[0]) ** 2 + (nn - xyz[1]) ** 2
                        + (height - xyz[2]) ** 2)
        count += slant <= detection
    total = len(problem["radars"])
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


def plot_problem(ax, problem, path, stats):
    """Draws one problem into `ax` and returns the route's LineCollection."""
    times = sample_times(path, 1.0)
    pos, _ = path_state(path, times)
    dense_t = sample_times(path, 0.5)
    dense, _ = path_state(path, dense_t)
    lo, hi = plot_view(problem, path)
    _shade_coverage(ax, problem, lo, hi)
    detection = problem["detection_range_m"]
    for rid, xyz in problem["radars"]:
        if detection > 0:
            radius = math.sqrt(max(detection ** 2 - (
                problem["route"]["height"] - xyz[2]) ** 2, 0.0))
            ax.add_patch(plt.Circle(xyz[:2], radius, fill=False, ls="--",
                                    lw=0.8, color="0.45"))
        ax.plot(xyz[0], xyz[1], marker="^", ms=9, color="black", zorder=5)
        ax.annotate(rid, xyz[:2], xytext=(6, 6), textcoords="offset points",
                    fontsize=10, fontweight="bold", zorder=6)
    segments = np.stack([dense[:-1, :2], dense[1:, :2]], axis=1)
    lines = LineCollection(segments, cmap="viridis", lw=2, zorder=3)
    lines.set_array(dense_t[:-1])
    ax.add_collection(lines)
    end = duration_s(path)
    arrows = int(min(max(path["length_m"] // ARROW_SPACING_M, 2),
                     ARROW_COUNT_MAX))
    for t in (np.arange(arrows) + 0.5) * end / arrows:
        p, v = path_state(path, [t])
        tip = p[0, :2] + v[0, :2] / path["speed"] * 1.0
        ax.annotate("", xy=tip, xytext=p[0, :2], zorder=4,
                    arrowprops={"arrowstyle": "-|>", "color": "black",
                                "lw": 1.0, "mutation_scale": 14})
    ax.plot(pos[0, 0], pos[0, 1], "o", ms=8, color="tab:green",
            mec="black", zorder=6, label="start")
    ax.plot(pos[-1, 0], pos[-1, 1], "s", ms=8, color="tab:red",
            mec="black", zorder=6, label="end")
    if detection > 0:
        ax.plot([], [], ls="--", lw=0.8, color="0.45",
                label=f"detection range {detection:g} m")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.grid(True, lw=0.3, alpha=0.6)
    ax.set_title(f"{problem['name']}: {stats['length_m']:.0f} m, "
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
    """Draws the (problem, path, stats) items into `filename`, in rows of
    `columns` panels (a wide panel spans a whole row)."""
    aspects = []
    for problem, path, _ in items:
        lo, hi = plot_view(problem, path)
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
            problem, path, stats = items[i]
            lines = plot_problem(ax, problem, path, stats)
            bar = fig.colorbar(lines, ax=ax, shrink=0.8, pad=0.02)
            bar.set_label("flight time (s)")
    fig.tight_layout()
    folder = os.path.dirname(filename)
    if folder:
        os.makedirs(folder, exist_ok=True)
    fig.savefig(filename, dpi=80 if len(items) > 2 else 100)
    plt.close(fig)


# ----------------------------------------------------------------------------
# Comparison with the simulator's trajectory_truth.csv.

def compare_with_truth(path, csv_path):
    """Largest horizontal/vertical deviation (m) between the path and the
    samples of a trajectory_truth.csv, and the last sample time."""
    try:
        data = np.genfromtxt(csv_path, delimiter=",", names=True)
    except (OSError, ValueError) as e:
        raise ProblemError(f"{csv_path}: cannot read: {e}") from e
    needed = ("time_s", "east_m", "north_m", "up_m")
    if data.dtype.names is None or any(k not in data.dtype.names
                                       for k in needed):
        raise ProblemError(f"{csv_path}: needs columns {', '.join(needed)}")
    data = np.atleast_1d(data)
    pos, _ = path_state(path, data["time_s"])
    truth = np.column_stack([data["east_m"], data["north_m"], data["up_m"]])
    return float(np.abs(pos - truth).max()), float(data["time_s"][-1])


def parse_args(argv):
    parser = argparse.ArgumentParser(
        description="Plot and measure the routes of radarcal problem files.")
    parser.add_argument("problems", nargs="+", help="problem files (*.json)")
    parser.add_argument("--output_dir",
                        help="write one DIR/<name>.png per problem")
    parser.add_argument("--combined",
                        help="write all given problems side by side into "
                             "this PNG")
    parser.add_argument("--columns", type=int, default=3,
                        help="panels per row of --combined (default 3)")
    parser.add_argument("--truth_csv",
                        help="compare the (single) problem's path with this "
                             "trajectory_truth.csv from radarcal simulate")
    args = parser.parse_args(argv)
    if args.truth_csv and len(args.problems) != 1:
        parser.error("--truth_csv needs exactly one problem file")
    if args.columns < 1:
        parser.error("--columns must be >= 1")
    return args


def main(argv):
    args = parse_args(argv)
    items = []
    try:
        for filename in args.problems:
            problem = load_problem(filename)
            try:
                path = build_path(problem["route"])
            except ProblemError as e:
                raise ProblemError(f"{filename}: {e}") from e
            items.append((problem, path, route_statistics(problem, path)))
        for problem, _, stats in items:
            print(format_table(problem, stats))
        if args.truth_csv:
            deviation, last = compare_with_truth(items[0][1], args.truth_csv)
            print(f"truth {args.truth_csv}: largest deviation "
                  f"{1000 * deviation:.3f} mm, last sample at {last:.3f} s "
                  f"(path duration {items[0][2]['duration_s']:.3f} s)")
            if deviation > TRUTH_TOLERANCE_M:
                print("error: the path disagrees with the simulator",
                      file=sys.stderr)
                return 1
        if args.output_dir:
            for item in items:
                save_figure([item], os.path.join(
                    args.output_dir, item[0]["name"] + ".png"), 1)
        if args.combined:
            save_figure(items, args.combined, args.columns)
    except ProblemError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
