"""Draw the figures of a `radarcal study` as PNG files, as in the paper.

Nowak et al. (Remote Sens. 2019) illustrate their Monte Carlo study with
histograms (Figs 8-14).  This tool draws their equivalents from a study folder
written by `radarcal study`, always for BOTH estimators (batch and the paper's
epoch_average), so that the two can be compared:

  before_after.png    Figs 8-11: per radar (one row each), the constant azimuth
                      error before calibration (1 deg bins; the true bias of
                      every run, failed ones included, the same for both
                      estimators) and, on its own zoomed x-axis (the same for
                      all radars), the error after calibration of each
                      estimator (overlaid step histograms).
  improvement.png     Fig 12: per radar (rows) and estimator (columns), the
                      histogram of the improvement (|before| - |after|) /
                      |before| * 100 in 10 % bins; bins <= 0 % (the radar got
                      worse) are drawn in red and their share is printed.
  worse_initial.png   Fig 13: initial |error| (0.5 deg bins) of the runs whose
                      radar got worse by more than 0 / 50 / 100 % (rows), per
                      estimator (columns), stacked by radar.
  better_initial.png  Fig 14: the same for the runs that improved by more than
                      0 / 50 / 80 %.
  error_vs_crlb.png   Not in the paper: per radar and estimator, the error after
                      calibration divided by that run's Cramer-Rao bound, as a
                      density histogram with the N(0, 1) density overlaid.  An
                      efficient estimator gives a standard normal histogram;
                      each panel also prints the efficiency of summary.json
                      (RMS error / RMS bound; 1 = efficient).

The primary data is runs.csv (one row per run x radar x estimator); study.json
(or summary.json) supplies the problem name and the number of runs, and
summary.json the paper's reported numbers when present.  Failed runs (status
"failed", empty error_deg) are excluded; their count is stated under every
figure title.  "Got worse by more than X %" means improvement < -X %, "improved
by more than X %" means improvement > X %, as in histograms.csv.

Usage (run with /usr/bin/python3; needs numpy, pandas and matplotlib):
  /usr/bin/python3 tools/plot_study.py STUDY_DIR [--output_dir DIR]
The figures go to STUDY_DIR/figures unless --output_dir is given.
Exit status: 0 ok, 2 bad input (missing folder, missing or malformed runs.csv,
output folder that cannot be written).
"""

import argparse
import json
import math
import os
import sys

import numpy as np
import pandas as pd
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)
from matplotlib.ticker import MaxNLocator  # noqa: E402

DPI = 110
PROGRAM = "plot_study.py"
REQUIRED_COLUMNS = ("run", "radar_id", "estimator", "true_bias_deg",
                    "error_deg", "improvement_pct", "crlb_deg", "status")

ESTIMATOR_ORDER = ("batch", "epoch_average")
ESTIMATOR_COLOURS = {"batch": "#1f6fb4", "epoch_average": "#e07b00"}
OTHER_COLOURS = ("#2ca02c", "#9467bd", "#8c564b", "#17becf")
RADAR_COLOURS = plt.get_cmap("tab10").colors
WORSE_COLOUR = "#c8283c"

BEFORE_BIN_DEG = 1.0        # Figs 8-11: 1 degree bins before calibration
AFTER_TARGET_BINS = 40      # the zoomed "after" axis gets about this many bins
AFTER_QUANTILE = 0.995      # ...and spans this quantile of |error after|
MIN_ZOOM_RATIO = 1.5        # "ZOOMED" when the before axis is this much wider
NICE_MANTISSAS = (1.0, 2.0, 2.5, 5.0)
IMPROVEMENT_EDGES = np.arange(-210.0, 101.0, 10.0)  # first bin: <= -200 %
IMPROVEMENT_FLOOR = -205.0  # values below are counted in the first bin
INITIAL_BIN_DEG = 0.5       # Figs 13-14: 0.5 degree bins of |initial error|
WORSE_THRESHOLDS_PCT = (0, 50, 100)
BETTER_THRESHOLDS_PCT = (0, 50, 80)
Z_LIMIT = 5.0               # error / CRLB histogram spans +-Z_LIMIT...
Z_BIN = 0.25                # ...in bins this wide (outliers in the edge bins)
MAX_OUTLINED_BINS = 80      # bars of histograms with more bins get no outline
TEXT_BOX = dict(boxstyle="round,pad=0.3", facecolor="white", alpha=0.85,
                edgecolor="#bbbbbb")


class StudyError(Exception):
    """A study folder that cannot be read or plotted."""


# ----------------------------------------------------------------------------
# Reading the study.

def read_json(path):
    """The JSON object in path, or None when absent or unreadable."""
    try:
        with open(path, encoding="utf-8") as f:
            value = json.load(f)
    except (OSError, ValueError):
        return None
    return value if isinstance(value, dict) else None


def ordered_estimators(names):
    """Estimator names: batch, epoch_average, then any others alphabetically."""
    known = [e for e in ESTIMATOR_ORDER if e in names]
    return known + sorted(e for e in names if e not in ESTIMATOR_ORDER)


def estimator_colour(study, estimator):
    """The colour of an estimator, the same in every figure."""
    if estimator in ESTIMATOR_COLOURS:
        return ESTIMATOR_COLOURS[estimator]
    others = [e for e in study["estimators"] if e not in ESTIMATOR_COLOURS]
    return OTHER_COLOURS[others.index(estimator) % len(OTHER_COLOURS)]


def load_study(study_dir):
    """Reads runs.csv and the metadata of study_dir into a dict."""
    if not os.path.isdir(study_dir):
        raise StudyError(f"study folder not found: {study_dir}")
    runs_path = os.path.join(study_dir, "runs.csv")
    if not os.path.isfile(runs_path):
        raise StudyError(f"no runs.csv in study folder {study_dir}")
    try:
        runs = pd.read_csv(runs_path, dtype={"radar_id": str, "estimator": str,
                                             "status": str})
    except (OSError, ValueError) as e:
        raise StudyError(f"cannot read {runs_path}: {e}") from e
    missing = [c for c in REQUIRED_COLUMNS if c not in runs.columns]
    if missing:
        raise StudyError(f"{runs_path} lacks column(s) {', '.join(missing)}")
    if runs.empty:
        raise StudyError(f"{runs_path} has no rows")
    for column in ("true_bias_deg", "error_deg", "improvement_pct",
                   "crlb_deg"):
        runs[column] = pd.to_numeric(runs[column], errors="coerce")
    runs["ok"] = ((runs["status"] == "converged")
                  & runs["error_deg"].notna())

    meta = read_json(os.path.join(study_dir, "study.json")) or {}
    summary = read_json(os.path.join(study_dir, "summary.json")) or {}
    problem = meta.get("problem") or summary.get("problem") or \
        os.path.basename(os.path.normpath(study_dir))
    n_runs = meta.get("runs") or summary.get("runs") or runs["run"].nunique()

    estimators = ordered_estimators(set(runs["estimator"]))
    failed = {e: int(runs.loc[(runs["estimator"] == e) & ~runs["ok"], "run"]
                     .nunique()) for e in estimators}
    return {
        "runs": runs,
        "problem": problem,
        "n_runs": int(n_runs),
        "estimators": estimators,
        "radars": list(pd.unique(runs["radar_id"])),
        "failed": failed,
        "paper": summary.get("paper") if isinstance(summary.get("paper"),
                                                    dict) else None,
    }


def converged(study, estimator, radar=None):
    """The converged rows of one estimator (and radar, when given)."""
    runs = study["runs"]
    mask = (runs["estimator"] == estimator) & runs["ok"]
    if radar is not None:
        mask &= runs["radar_id"] == radar
    return runs[mask]


def paper_value(study, key, radar_index):
    """The paper's value of summary.json paper[key][radar_index], or None."""
    values = (study["paper"] or {}).get(key)
    if not isinstance(values, list) or radar_index >= len(values):
        return None
    value = values[radar_index]
    return value if isinstance(value, (int, float)) else None


# ----------------------------------------------------------------------------
# Small helpers.

def nice_ceil(x):
    """The smallest 'nice' number (1, 2, 2.5, 5 x 10^k) >= x > 0."""
    exponent = math.floor(math.log10(x))
    for mantissa in NICE_MANTISSAS + (10.0,):
        value = mantissa * 10.0 ** exponent
        if value >= x * (1 - 1e-9):
            return value
    return 10.0 ** (exponent + 1)


def nice_floor(x):
    """The largest 'nice' number (1, 2, 2.5, 5 x 10^k) <= x > 0."""
    exponent = math.floor(math.log10(x))
    for mantissa in reversed(NICE_MANTISSAS):
        value = mantissa * 10.0 ** exponent
        if value <= x * (1 + 1e-9):
            return value
    return 10.0 ** exponent


def format_deg(value):
    """A degree value with as many decimals as its size needs."""
    size = abs(value)
    if size == 0:
        return "0\N{DEGREE SIGN}"
    decimals = 0 if size >= 10 else 1 if size >= 1 else 2 if size >= 0.1 \
        else 3 if size >= 0.01 else 4
    return f"{value:.{decimals}f}\N{DEGREE SIGN}"


def percent(count, total):
    """count / total in per cent (0 when total is 0)."""
    return 100.0 * count / total if total else 0.0


def new_figure(study, rows, columns, what, panel_size=(5.2, 2.3)):
    """A rows x columns figure titled with the problem, the runs and `what`."""
    fig, axes = plt.subplots(
        rows, columns, squeeze=False, layout="constrained",
        figsize=(panel_size[0] * columns, panel_size[1] * rows + 0.9))
    failed = ", ".join(f"{e} {n}" for e, n in study["failed"].items())
    fig.suptitle(f"{study['problem']}, {study['n_runs']} runs \N{EM DASH} "
                 f"{what}\nfailed runs (excluded): {failed}", fontsize=11)
    return fig, axes


def save_figure(fig, path):
    """Writes fig to path as PNG, closes it and returns path."""
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def no_runs(ax, text):
    """Writes text in the middle of an empty panel."""
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center",
            fontsize=10, color="#666666")


def bar_edge_width(edges):
    """White bar outlines separate wide bars but would hide narrow ones."""
    return 0.5 if len(edges) <= MAX_OUTLINED_BINS + 1 else 0.0


def clipped_histogram(values, edges):
    """Counts of values in edges, values outside counted in the edge bins."""
    values = np.clip(np.asarray(values, dtype=float), edges[0], edges[-1])
    return np.histogram(values, bins=edges)[0]


# ----------------------------------------------------------------------------
# Figures 8-11: before and after calibration.

def after_axis(study):
    """Half-width and bin width of the zoomed 'after' axis (deg), shared by all
    radars and estimators so that their rows can be compared."""
    errors = study["runs"].loc[study["runs"]["ok"], "error_deg"].abs()
    if errors.empty or not errors.max() > 0:
        return 1.0, 0.05
    half = nice_ceil(1.05 * float(np.quantile(errors, AFTER_QUANTILE)))
    return half, nice_floor(2.0 * half / AFTER_TARGET_BINS)


def plot_before_after(study, path):
    """Figs 8-11: per radar, before (left) and after calibration (right)."""
    radars, estimators = study["radars"], study["estimators"]
    runs = study["runs"]
    before_all = runs.loc[runs["estimator"] == estimators[0]]
    half_before = max(BEFORE_BIN_DEG,
                      math.ceil(before_all["true_bias_deg"].abs().max()))
    before_edges = np.arange(-half_before, half_before + BEFORE_BIN_DEG / 2,
                             BEFORE_BIN_DEG)
    half_after, after_bin = after_axis(study)
    after_edges = np.linspace(-half_after, half_after,
                              int(round(2 * half_after / after_bin)) + 1)
    ratio = half_before / half_after

    fig, axes = new_figure(
        study, len(radars), 2,
        "constant azimuth error before and after calibration (Figs 8-11)",
        panel_size=(6.0, 2.3))
    for row, radar in enumerate(radars):
        ax = axes[row, 0]
        before = before_all.loc[before_all["radar_id"] == radar,
                                "true_bias_deg"]
        ax.hist(before, bins=before_edges, color="#8c8c8c", edgecolor="white",
                linewidth=bar_edge_width(before_edges))
        ax.set_xlim(-half_before, half_before)
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_ylabel(f"{radar}\nruns")
        ax.set_title(f"{radar}: BEFORE calibration, x \u00b1"
                     f"{format_deg(half_before)}, {BEFORE_BIN_DEG:g}"
                     "\N{DEGREE SIGN} bins (same for both estimators)",
                     fontsize=9)
        ax.text(0.99, 0.95, f"n = {len(before)} (all runs)\n"
                f"std {format_deg(before.std())}", transform=ax.transAxes,
                ha="right", va="top", fontsize=8, bbox=TEXT_BOX)

        ax = axes[row, 1]
        notes, n_used = [], []
        for estimator in estimators:
            after = converged(study, estimator, radar)["error_deg"]
            colour = estimator_colour(study, estimator)
            counts = clipped_histogram(after, after_edges)
            ax.stairs(counts, after_edges, fill=True, color=colour, alpha=0.25)
            label = (f"{estimator}: mean {format_deg(after.mean())}, "
                     f"std {format_deg(after.std())}" if len(after) > 1 else
                     f"{estimator}: {len(after)} converged run(s)")
            ax.stairs(counts, after_edges, color=colour, linewidth=1.4,
                      label=label)
            n_used.append(str(len(after)))
            outside = int((after.abs() > half_after).sum())
            if outside:
                notes.append(f"{estimator}: {outside} beyond "
                             f"\u00b1{format_deg(half_after)} (in edge bins)")
        notes.insert(0, "n = " + " / ".join(n_used))
        paper_std = paper_value(study, "std_deg", row)
        if paper_std is not None:
            paper_mean = paper_value(study, "mean_deg", row)
            notes.append("paper: " + (f"mean {format_deg(paper_mean)}, "
                                      if paper_mean is not None else "")
                         + f"std {format_deg(paper_std)}"
                         + (" (far off this axis)"
                            if paper_std > half_after else ""))
        ax.text(0.99, 0.95, "\n".join(notes), transform=ax.transAxes,
                ha="right", va="top", fontsize=7, bbox=TEXT_BOX)
        ax.legend(loc="upper left", fontsize=7)
        ax.set_xlim(-half_after, half_after)
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_ylim(0, ax.get_ylim()[1] * 1.5)  # room for legend and notes
        scale = (f"ZOOMED x \u00b1{format_deg(half_after)} ({ratio:.0f}"
                 "\u00d7 narrower than before)" if ratio >= MIN_ZOOM_RATIO else
                 f"x \u00b1{format_deg(half_after)} (before: \u00b1"
                 f"{format_deg(half_before)})")
        ax.set_title(f"{radar}: AFTER calibration, {scale}, "
                     f"{format_deg(after_bin)} bins", fontsize=9)
    axes[-1, 0].set_xlabel("constant azimuth error before calibration [deg]")
    axes[-1, 1].set_xlabel("error after calibration, estimated - true bias "
                           f"[deg] (x-axis \u00b1{format_deg(half_after)})")
    return save_figure(fig, path)


# ----------------------------------------------------------------------------
# Figure 12: improvement.

def paper_worse_shares(study):
    """{radar id: share} of the paper's quoted 'got worse' shares."""
    shares = {}
    for quote in (study["paper"] or {}).get("quoted", []) or []:
        what = str(quote.get("what", ""))
        if "worse" not in what or not isinstance(quote.get("share"),
                                                 (int, float)):
            continue
        for radar in study["radars"]:
            if radar in what.replace("(", " ").replace(")", " ").split():
                shares[radar] = quote["share"]
    return shares


def plot_improvement(study, path):
    """Fig 12: improvement histograms, radars in rows, estimators in
    columns."""
    radars, estimators = study["radars"], study["estimators"]
    paper_worse = paper_worse_shares(study)
    centres = (IMPROVEMENT_EDGES[:-1] + IMPROVEMENT_EDGES[1:]) / 2
    fig, axes = new_figure(
        study, len(radars), len(estimators),
        "improvement (|before| - |after|) / |before| of each radar (Fig 12)")
    for row, radar in enumerate(radars):
        for column, estimator in enumerate(estimators):
            ax = axes[row, column]
            improvement = converged(study, estimator, radar)[
                "improvement_pct"].dropna()
            counts = np.histogram(np.clip(improvement, IMPROVEMENT_FLOOR,
                                          IMPROVEMENT_EDGES[-1]),
                                  bins=IMPROVEMENT_EDGES)[0]
            colours = [WORSE_COLOUR if c < 0 else
                       estimator_colour(study, estimator) for c in centres]
            ax.bar(centres, counts, width=9.0, color=colours)
            for x, count in zip(centres, counts):
                if count:
                    ax.text(x, count, str(count), ha="center", va="bottom",
                            fontsize=6)
            ax.axvline(0.0, color="black", linewidth=0.8, linestyle="--")
            if improvement.empty:
                no_runs(ax, "no converged runs")
            if counts.any():
                ax.set_yscale("log")
                ax.set_ylim(0.7, max(2.0, counts.max()) * 6)
            else:
                ax.set_yticks([])
            ax.set_xlim(IMPROVEMENT_EDGES[0], IMPROVEMENT_EDGES[-1])
            ax.set_xticks([-200, -150, -100, -50, 0, 50, 100])
            ax.set_xticklabels(["\u2264-200", "-150", "-100", "-50", "0", "50",
                                "100"])
            worse = int((improvement <= 0).sum())
            share = percent(worse, len(improvement))
            text = (f"worse (\u2264 0 %): {share:.1f} % ({worse} of "
                    f"{len(improvement)})")
            if radar in paper_worse:
                text += f"\npaper (Fig 12): {100 * paper_worse[radar]:.1f} %"
            ax.text(0.02, 0.95, text, transform=ax.transAxes, ha="left",
                    va="top", fontsize=8, color=WORSE_COLOUR, bbox=TEXT_BOX)
            ax.set_title(f"{radar} \N{EM DASH} {estimator}", fontsize=9)
            if column == 0:
                ax.set_ylabel("runs (log scale)")
            if row == len(radars) - 1:
                ax.set_xlabel("improvement [%]  (red: deterioration, "
                              "\u2264 0 %; 10 % bins)")
    return save_figure(fig, path)


# ----------------------------------------------------------------------------
# Figures 13-14: initial errors of the runs that got worse / better.

def plot_initial(study, path, worse):
    """Fig 13 (worse=True) or Fig 14 (worse=False)."""
    radars, estimators = study["radars"], study["estimators"]
    thresholds = WORSE_THRESHOLDS_PCT if worse else BETTER_THRESHOLDS_PCT
    runs = study["runs"]
    top = max(INITIAL_BIN_DEG, math.ceil(runs["true_bias_deg"].abs().max()))
    edges = np.arange(0.0, top + INITIAL_BIN_DEG / 2, INITIAL_BIN_DEG)
    verb = "got worse" if worse else "improved"
    fig, axes = new_figure(
        study, len(thresholds), len(estimators),
        f"initial |error| of the radars that {verb} "
        + ("(Fig 13)" if worse else "(Fig 14)"),
        panel_size=(5.6, 2.4))
    for row, threshold in enumerate(thresholds):
        for column, estimator in enumerate(estimators):
            ax = axes[row, column]
            rows = converged(study, estimator)
            total = len(rows)
            improvement = rows["improvement_pct"]
            selected = rows[improvement < -threshold] if worse else \
                rows[improvement > threshold]
            ax.set_title(f"{estimator} \N{EM DASH} {verb} by > {threshold} %: "
                         f"{len(selected)} of {total} radar-runs "
                         f"({percent(len(selected), total):.1f} %)", fontsize=9)
            ax.set_xlim(0.0, top)
            ax.yaxis.set_major_locator(MaxNLocator(integer=True))
            if selected.empty:
                no_runs(ax, f"no runs {verb} by more than {threshold} %")
                ax.set_yticks([])
            else:
                bottom = np.zeros(len(edges) - 1)
                for index, radar in enumerate(radars):
                    values = selected.loc[selected["radar_id"] == radar,
                                          "true_bias_deg"].abs()
                    if values.empty:
                        continue
                    counts = clipped_histogram(values, edges)
                    ax.bar(edges[:-1], counts, width=INITIAL_BIN_DEG,
                           bottom=bottom, align="edge", edgecolor="white",
                           linewidth=bar_edge_width(edges),
                           color=RADAR_COLOURS[index % len(RADAR_COLOURS)],
                           label=f"{radar} ({len(values)})")
                    bottom += counts
                ax.legend(loc="upper right", fontsize=7, handlelength=1.0,
                          columnspacing=0.8, ncol=min(len(radars), 4),
                          title="radar (runs)", title_fontsize=7)
                largest = selected["true_bias_deg"].abs().max()
                ax.text(0.02, 0.95, "largest initial |error|: "
                        f"{format_deg(largest)}", transform=ax.transAxes,
                        ha="left", va="top", fontsize=8, bbox=TEXT_BOX)
                headroom = 1.45 if len(radars) <= 4 else 1.7  # for legend
                ax.set_ylim(0, bottom.max() * headroom)
            if column == 0:
                ax.set_ylabel("runs (stacked)")
            if row == len(thresholds) - 1:
                ax.set_xlabel("|constant azimuth error| before calibration "
                              f"[deg] ({INITIAL_BIN_DEG:g}\N{DEGREE SIGN} "
                              "bins)")
    return save_figure(fig, path)


# ----------------------------------------------------------------------------
# Error / CRLB (not in the paper).

def plot_error_vs_crlb(study, path):
    """Error / CRLB density histograms, radars in rows, estimators in
    columns."""
    radars, estimators = study["radars"], study["estimators"]
    edges = np.arange(-Z_LIMIT, Z_LIMIT + Z_BIN / 2, Z_BIN)
    grid = np.linspace(-Z_LIMIT, Z_LIMIT, 401)
    normal = np.exp(-0.5 * grid ** 2) / math.sqrt(2 * math.pi)
    fig, axes = new_figure(
        study, len(radars), len(estimators),
        "error after calibration / Cramer-Rao bound of the run "
        "(efficiency; not in the paper)")
    for row, radar in enumerate(radars):
        for column, estimator in enumerate(estimators):
            ax = axes[row, column]
            rows = converged(study, estimator, radar)
            rows = rows[rows["crlb_deg"] > 0]
            ax.set_title(f"{radar} \N{EM DASH} {estimator}", fontsize=9)
            ax.set_xlim(-Z_LIMIT, Z_LIMIT)
            if rows.empty:
                no_runs(ax, "no converged runs with a Cramer-Rao bound")
            else:
                z = rows["error_deg"] / rows["crlb_deg"]
                colour = estimator_colour(study, estimator)
                counts = clipped_histogram(z, edges)
                density = counts / (counts.sum() * Z_BIN)
                ax.stairs(density, edges, fill=True, color=colour, alpha=0.35,
                          label="error / CRLB")
                ax.stairs(density, edges, color=colour, linewidth=1.0)
                ax.plot(grid, normal, color="black", linewidth=1.2,
                        label="N(0, 1)")
                outside = int((z.abs() > Z_LIMIT).sum())
                efficiency = math.sqrt((rows["error_deg"] ** 2).mean()
                                       / (rows["crlb_deg"] ** 2).mean())
                text = (f"n {len(z)}, mean {z.mean():+.2f}, "
                        f"std {z.std():.2f}, "
                        f"RMS {math.sqrt((z ** 2).mean()):.2f}\n"
                        f"efficiency {efficiency:.2f} (RMS err / RMS CRLB)"
                        + (f"\n{outside} beyond \u00b1{Z_LIMIT:g} in edge bins"
                           if outside else ""))
                ax.text(0.02, 0.95, text, transform=ax.transAxes, ha="left",
                        va="top", fontsize=8, bbox=TEXT_BOX)
                ax.set_ylim(0, max(density.max(), normal.max()) * 1.4)
                ax.legend(loc="upper right", fontsize=7)
            if column == 0:
                ax.set_ylabel("probability density")
            if row == len(radars) - 1:
                ax.set_xlabel("(estimated - true bias) / crlb_deg "
                              f"[-] (bin width {Z_BIN:g})")
    return save_figure(fig, path)


# ----------------------------------------------------------------------------

def parse_args(argv):
    parser = argparse.ArgumentParser(
        prog=PROGRAM,
        description="Draw the paper-style figures (Figs 8-14) of a radarcal "
                    "study folder as PNG files.")
    parser.add_argument("study_dir", help="folder written by `radarcal study`")
    parser.add_argument("--output_dir", default=None,
                        help="where to write the PNGs (default: "
                             "STUDY_DIR/figures)")
    return parser.parse_args(argv)


def main(argv):
    args = parse_args(argv)
    try:
        study = load_study(args.study_dir)
        output_dir = args.output_dir or os.path.join(args.study_dir, "figures")
        try:
            os.makedirs(output_dir, exist_ok=True)
        except OSError as e:
            raise StudyError(f"cannot create output folder {output_dir}: "
                             f"{e.strerror}") from e
        written = [
            plot_before_after(study, os.path.join(output_dir,
                                                  "before_after.png")),
            plot_improvement(study, os.path.join(output_dir,
                                                 "improvement.png")),
            plot_initial(study, os.path.join(output_dir, "worse_initial.png"),
                         worse=True),
            plot_initial(study, os.path.join(output_dir, "better_initial.png"),
                         worse=False),
            plot_error_vs_crlb(study, os.path.join(output_dir,
                                                   "error_vs_crlb.png")),
        ]
    except StudyError as e:
        print(f"{PROGRAM}: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"{PROGRAM}: error: cannot write figure: {e}", file=sys.stderr)
        return 2
    print(f"{study['problem']}, {study['n_runs']} runs: wrote "
          f"{len(written)} figures to {output_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
