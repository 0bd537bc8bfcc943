#!/usr/bin/env python3
"""Fig. 3 (issue 21): orientation of the big-disc clusters without noise,
per Phi_s over seeds, from `trayseg analyze` of each point of a sweep.

    docs/reproduction/no_noise/clusters.py SWEEP_DIR [--trayseg build/trayseg] \
        [--out docs/reproduction/no_noise] [--from 200] [--to 300]

For each completed point of the sweep (SWEEP_DIR/phase_diagram.csv gives its
Phi_s and seed) it runs `trayseg analyze` into a temporary folder and
averages the cluster measures over the frames in [--from, --to] s. Into
--out it writes:
  clusters.csv   per point: Phi_s, seed, the window, frames, the means of
                 cluster_elongation, cluster_cos2theta, cluster_anisotropy_x,
                 clusters and order, and the final frame's m* and S_x(m*)
  orientation.csv  per Phi_s: seeds, mean cos 2theta and its standard error,
                 seeds along the drive (cos 2theta > 0) and across (< 0), mean
                 elongation and G_xx/G_yy
Only the Python standard library is needed.
"""
import argparse
import csv
import math
import os
import statistics
import subprocess
import sys
import tempfile

MEASURES = ["cluster_elongation", "cluster_cos2theta", "cluster_anisotropy_x", "clusters", "order"]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("sweep")
    p.add_argument("--trayseg", default="build/trayseg")
    p.add_argument("--out", default="docs/reproduction/no_noise")
    p.add_argument("--from", dest="t0", type=float, default=200.0)
    p.add_argument("--to", dest="t1", type=float, default=300.0)
    a = p.parse_args()
    with open(os.path.join(a.sweep, "phase_diagram.csv")) as f:
        points = [r for r in csv.DictReader(f) if r["status"] == "completed"]
    if not points:
        sys.exit("%s: no completed point" % a.sweep)
    out_rows = []
    for pt in points:
        with tempfile.TemporaryDirectory() as tmp:
            csv_path = os.path.join(tmp, "analysis.csv")
            subprocess.run([a.trayseg, "analyze", os.path.join(a.sweep, pt["point"]), "--out", csv_path],
                           check=True, stdout=subprocess.DEVNULL)
            with open(csv_path) as f:
                rows = list(csv.DictReader(f))
        win = [r for r in rows if a.t0 - 1e-9 <= float(r["t"]) <= a.t1 + 1e-9]
        means = {}
        for m in MEASURES:
            vals = [float(r[m]) for r in win if r[m] not in ("", "nan") and math.isfinite(float(r[m]))]
            means[m] = statistics.fmean(vals) if vals else math.nan
        last = rows[-1]
        out_rows.append({"point": pt["point"], "Phi_s": float(pt["species.small.area_fraction"]),
                         "seed": int(float(pt["run.seed"])), "frames": len(win), **means,
                         "m_star_final": last["m_star"], "Sx_peak_final": float(last["Sx_peak"])})
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "clusters.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["point", "Phi_s", "seed", "t_from", "t_to", "frames"] + MEASURES[:2] +
                   ["cluster_anisotropy_x", "clusters", "order", "m_star_final", "Sx_peak_final"])
        for r in sorted(out_rows, key=lambda r: (r["Phi_s"], r["seed"])):
            w.writerow([r["point"], "%g" % r["Phi_s"], r["seed"], "%g" % a.t0, "%g" % a.t1, r["frames"],
                        "%.3f" % r["cluster_elongation"], "%.3f" % r["cluster_cos2theta"],
                        "%.3f" % r["cluster_anisotropy_x"], "%.3g" % r["clusters"], "%.3f" % r["order"],
                        r["m_star_final"], "%.1f" % r["Sx_peak_final"]])
    with open(os.path.join(a.out, "orientation.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["Phi_s", "seeds", "cos2theta_mean", "cos2theta_se", "seeds_along", "seeds_across",
                    "elongation_mean", "anisotropy_x_mean"])
        for phi in sorted({r["Phi_s"] for r in out_rows}):
            rs = [r for r in out_rows if r["Phi_s"] == phi]
            c = [r["cluster_cos2theta"] for r in rs]
            se = statistics.stdev(c) / math.sqrt(len(c)) if len(c) > 1 else math.nan
            w.writerow(["%g" % phi, len(rs), "%.3f" % statistics.fmean(c), "%.3f" % se,
                        sum(1 for x in c if x > 0), sum(1 for x in c if x < 0),
                        "%.3f" % statistics.fmean(r["cluster_elongation"] for r in rs),
                        "%.3f" % statistics.fmean(r["cluster_anisotropy_x"] for r in rs)])
    with open(os.path.join(a.out, "orientation.csv")) as f:
        sys.stdout.write(f.read())


if __name__ == "__main__":
    main()
