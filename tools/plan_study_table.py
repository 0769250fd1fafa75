"""Check planned flights against studies of them: one row per PLAN_DIR=STUDY_DIR.

PLAN_DIR is what `radarcal plan` wrote (plan.json), STUDY_DIR a
`radarcal study --problem=PLAN_DIR/problem.json` of it (runs.csv). Per plan it
prints the flight, floor and transit times, flight / (floor + transit), the
worst radar's |predicted bound / RMS of the per-run CRLB - 1|, the worst
radar's batch RMS error / tau and the batch runs that did not converge.

Usage: /usr/bin/python3 tools/plan_study_table.py PLAN_DIR=STUDY_DIR ...
"""
import json
import sys

import numpy as np
import pandas as pd


def row(plan_dir, study_dir):
    with open(plan_dir + "/plan.json") as f:
        plan = json.load(f)
    tau = plan["target_sigma_deg"]
    runs = pd.read_csv(study_dir + "/runs.csv")
    batch = runs[runs.estimator == "batch"]
    predicted = {r["radar_id"]: r["crlb_deg"] for r in plan["radars"]}
    worst_prediction = worst_batch = 0.0
    for radar_id, g in batch.groupby("radar_id"):
        crlb_rms = np.sqrt(np.mean(g.crlb_deg ** 2))
        batch_rms = np.sqrt(np.mean(g.error_deg ** 2))
        worst_prediction = max(worst_prediction,
                               abs(predicted[radar_id] / crlb_rms - 1.0))
        worst_batch = max(worst_batch, batch_rms / tau)
    return {
        "plan": plan_dir.rstrip("/").split("/")[-1],
        "tau_deg": tau,
        "flight_s": round(plan["flight_s"]),
        "floor_s": round(plan["floor_s"]),
        "transit_s": round(plan["transit_s"]),
        "flight/(floor+transit)": round(
            plan["flight_s"] / (plan["floor_s"] + plan["transit_s"]), 3),
        "runs": batch.run.nunique(),
        "worst |pred/crlb_rms-1|": "%.1f%%" % (100 * worst_prediction),
        "worst batch_rms/tau": round(worst_batch, 3),
        "not converged": int((batch.status != "converged").sum()),
    }


def main():
    if len(sys.argv) < 2 or any("=" not in a for a in sys.argv[1:]):
        sys.stderr.write(__doc__)
        return 2
    table = pd.DataFrame([row(*a.split("=", 1)) for a in sys.argv[1:]])
    print(table.to_string(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
