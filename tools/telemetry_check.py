#!/usr/bin/python3
"""Batch error with and without a drone log, over N simulated flights.

For seeds 1..N: `radarcal simulate --drone_log_sigma_m=3
--drone_log_clock_offset_s=10` (a 5 Hz GNSS log), then `radarcal calibrate`
with and without `--drone_log`. Prints, per mode, the RMS over radars and
flights of error / (sigma_A / sqrt(N_radar)) (the azimuth-only floor, with
the drawn sigma and the radar's detections), the NEES of the reported
sigma, and the recovered clock offset's mean and standard deviation.

usage: tools/telemetry_check.py PROBLEM RUNS WORKDIR [calibrate flags...]
(radarcal from $RADARCAL, else build/radarcal)
"""
import json
import math
import os
import subprocess
import sys

import pandas as pd


def main():
    exe = os.environ.get("RADARCAL", "build/radarcal")
    problem, runs, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    extra = sys.argv[4:]
    rows = []
    for seed in range(1, runs + 1):
        d = f"{out}/s{seed}"
        subprocess.run([exe, "simulate", f"--problem={problem}",
                        f"--seed={seed}", f"--output_dir={d}",
                        "--drone_log_sigma_m=3",
                        "--drone_log_clock_offset_s=10"],
                       check=True, capture_output=True)
        truth = json.load(open(f"{d}/truth.json"))
        counts = pd.read_csv(f"{d}/measurements.csv").radar_id.value_counts()
        for mode in ("log", "nolog"):
            args = [exe, "calibrate", f"--network={d}/network.json",
                    f"--measurements={d}/measurements.csv",
                    f"--output_dir={d}/{mode}"] + extra
            if mode == "log":
                args.append(f"--drone_log={d}/drone_log.csv")
            if subprocess.run(args, capture_output=True).returncode != 0:
                continue
            cal = json.load(open(f"{d}/{mode}/calibration.json"))["results"][0]
            clock = cal.get("drone_log", {}).get("clock_offset_s", math.nan)
            for rc, rt in zip(cal["radars"], truth["radars"]):
                err = (rc["azimuth_correction_deg"] -
                       rt["expected_correction_deg"] + 180) % 360 - 180
                floor = rt["azimuth_sigma_deg"] / math.sqrt(counts[rt["radar_id"]])
                rows.append(dict(seed=seed, mode=mode, err=err, floor=floor,
                                 sigma=rc["azimuth_correction_sigma_deg"],
                                 clock=clock))
    df = pd.DataFrame(rows)
    for mode, g in df.groupby("mode"):
        print(f"{mode}: {g.seed.nunique()} flights, RMS err/floor "
              f"{((g.err / g.floor) ** 2).mean() ** 0.5:.3f}, NEES "
              f"{((g.err / g.sigma) ** 2).mean():.3f}, clock offset "
              f"{g.clock.mean():.4f} +- {g.clock.std():.4f} s")


if __name__ == "__main__":
    main()
