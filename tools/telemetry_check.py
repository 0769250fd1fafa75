#!/usr/bin/python3
"""Batch error with and without a drone log, over N simulated flights.

For seeds 1..N: `radarcal simulate --drone_log_sigma_m=S
--drone_log_clock_offset_s=C` (a 5 Hz GNSS log; --no_log_sigmas leaves the
fixes' sigmas out of it, for calibrate to estimate), then `radarcal
calibrate` with and without `--drone_log`. Prints, per mode, the flights
calibrated and refused, the RMS over radars and flights of error /
(sigma_A / sqrt(N_radar)) (the azimuth-only floor, with the drawn sigma and
the radar's detections) and that RMS per radar, the NEES of the reported sigma, the recovered clock
offset's mean and standard deviation and, when calibrate estimated the
fixes' sigma, its mean and standard deviation.

usage: tools/telemetry_check.py PROBLEM RUNS WORKDIR [--log_sigma=S (3)]
    [--clock=C (10)] [--no_log_sigmas] [--modes=log,nolog] [--jobs=J (2)]
    [calibrate flags...]
(radarcal from $RADARCAL, else build/radarcal; a single-radar problem is
refused without the log: those flights count as refused)
"""
import concurrent.futures
import json
import math
import os
import subprocess
import sys

import pandas as pd


def parse(argv):
    opts = dict(log_sigma=3.0, clock=10.0, log_sigmas=True,
                modes=["log", "nolog"], jobs=2, extra=[])
    for a in argv:
        if a.startswith("--log_sigma="):
            opts["log_sigma"] = float(a.split("=", 1)[1])
        elif a.startswith("--clock="):
            opts["clock"] = float(a.split("=", 1)[1])
        elif a == "--no_log_sigmas":
            opts["log_sigmas"] = False
        elif a.startswith("--modes="):
            opts["modes"] = a.split("=", 1)[1].split(",")
        elif a.startswith("--jobs="):
            opts["jobs"] = int(a.split("=", 1)[1])
        else:
            opts["extra"].append(a)
    return opts


def one_flight(exe, problem, seed, out, opts):
    d = f"{out}/s{seed}"
    subprocess.run([exe, "simulate", f"--problem={problem}",
                    f"--seed={seed}", f"--output_dir={d}",
                    f"--drone_log_sigma_m={opts['log_sigma']}",
                    f"--drone_log_clock_offset_s={opts['clock']}",
                    f"--drone_log_write_sigmas={str(opts['log_sigmas']).lower()}"],
                   check=True, capture_output=True)
    truth = json.load(open(f"{d}/truth.json"))
    counts = pd.read_csv(f"{d}/measurements.csv").radar_id.value_counts()
    rows = []
    for mode in opts["modes"]:
        args = [exe, "calibrate", f"--network={d}/network.json",
                f"--measurements={d}/measurements.csv",
                f"--output_dir={d}/{mode}"] + opts["extra"]
        if mode == "log":
            args.append(f"--drone_log={d}/drone_log.csv")
        if subprocess.run(args, capture_output=True).returncode != 0:
            rows.append(dict(seed=seed, mode=mode, refused=True))
            continue
        cal = json.load(open(f"{d}/{mode}/calibration.json"))["results"][0]
        log = cal.get("drone_log", {})
        for rc, rt in zip(cal["radars"], truth["radars"]):
            if rt["radar_id"] not in counts:
                continue
            err = (rc["azimuth_correction_deg"] -
                   rt["expected_correction_deg"] + 180) % 360 - 180
            floor = rt["azimuth_sigma_deg"] / math.sqrt(counts[rt["radar_id"]])
            rows.append(dict(seed=seed, mode=mode, refused=False,
                             radar=rt["radar_id"], err=err,
                             floor=floor,
                             sigma=rc["azimuth_correction_sigma_deg"],
                             clock=log.get("clock_offset_s", math.nan),
                             fix_sigma_h=log.get("fix_sigma_h_m", math.nan),
                             fix_sigma_v=log.get("fix_sigma_v_m", math.nan)))
    return rows


def main():
    exe = os.environ.get("RADARCAL", "build/radarcal")
    problem, runs, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    opts = parse(sys.argv[4:])
    rows = []
    with concurrent.futures.ThreadPoolExecutor(opts["jobs"]) as pool:
        for r in pool.map(lambda s: one_flight(exe, problem, s, out, opts),
                          range(1, runs + 1)):
            rows += r
    df = pd.DataFrame(rows)
    for mode, g in df.groupby("mode"):
        refused = g[g.refused].seed.nunique()
        g = g[~g.refused]
        line = f"{mode}: {g.seed.nunique()} flights ({refused} refused)"
        if len(g):
            per_flight = g.groupby("seed").first()
            line += (f", RMS err/floor {((g.err / g.floor) ** 2).mean() ** 0.5:.3f}"
                     f", NEES {((g.err / g.sigma) ** 2).mean():.3f}"
                     f", clock offset {per_flight.clock.mean():.4f} +- "
                     f"{per_flight.clock.std():.4f} s")
            per_radar = g.groupby("radar").apply(
                lambda r: ((r.err / r.floor) ** 2).mean() ** 0.5)
            line += ", per radar " + " ".join(
                f"{k} {v:.3f}" for k, v in per_radar.items())
            if per_flight.fix_sigma_h.notna().any():
                line += (f", fix sigma h {per_flight.fix_sigma_h.mean():.4f} +- "
                         f"{per_flight.fix_sigma_h.std():.4f} m, v "
                         f"{per_flight.fix_sigma_v.mean():.4f} +- "
                         f"{per_flight.fix_sigma_v.std():.4f} m")
        print(line)


if __name__ == "__main__":
    main()
