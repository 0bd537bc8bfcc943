#!/usr/bin/python3
"""The Fig. 1 sweep at stationarity over seeds: one row per grid point.

Usage: ensemble.py OUT.csv SEED1.csv SEED2.csv [...]

Each SEEDk.csv is a phase_diagram.csv written by `trayseg sweep` (or its
--no-run) for one seed. Writes OUT.csv and prints a Markdown table with,
per (Phi_s, Phi_b): each seed's class, the class the seeds share (or
"split"), each seed's real-space band count, the mean order_cg with its
standard error (for two seeds: half their difference), how many seeds are
stationary by the 500-s rule, the mean MSD over the last 10 s (D_b^2) and
each seed's tray time at its reading (s: t_end, or tray_time of a table
written by continued.py).
Points that are refused or not completed in a seed are counted as missing
and listed as such; nothing is filled in.
"""
import csv
import math
import pathlib
import sys


def read(path):
    rows = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            key = (r["species.small.area_fraction"], r["species.big.area_fraction"])
            rows[key] = r
    return rows


def mean_sem(values):
    n = len(values)
    if n == 0:
        return math.nan, math.nan
    m = sum(values) / n
    if n < 2:
        return m, math.nan
    var = sum((v - m) ** 2 for v in values) / (n - 1)
    return m, math.sqrt(var / n)


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    out = pathlib.Path(sys.argv[1])
    seeds = [read(p) for p in sys.argv[2:]]
    keys = sorted(set().union(*seeds), key=lambda k: (float(k[1]), float(k[0])))
    table = []
    for k in keys:
        done = [s[k] for s in seeds if k in s and s[k]["status"] == "completed"]
        statuses = sorted({s[k]["status"] for s in seeds if k in s and s[k]["status"] != "completed"})
        classes = [r["class"] for r in done]
        shared = classes[0] if classes and len(set(classes)) == 1 else ("split" if classes else "-")
        order_m, order_e = mean_sem([float(r["order_cg"]) for r in done])
        msd_m, _ = mean_sem([float(r["msd_over_Db2"]) for r in done])
        table.append({
            "Phi_s": k[0], "Phi_b": k[1],
            "seeds_completed": len(done), "seeds": len(seeds), "other_status": "/".join(statuses),
            "classes": "/".join(classes), "class": shared,
            "bands": "/".join(r["stripe_count_rs"] for r in done),
            "m_star": "/".join(r["m_star"] for r in done),
            "order_cg_mean": f"{order_m:.3f}", "order_cg_sem": "-" if math.isnan(order_e) else f"{order_e:.3f}",
            "stationary": sum(int(r["stationary"]) for r in done),
            "msd_mean": f"{msd_m:.3g}",
            "tray_time": "/".join(f"{float(r.get('tray_time') or r['t_end']):g}" for r in done),
        })
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    print("| (Phi_s, Phi_b) | seeds | class per seed | class | bands per seed | m* per seed "
          "| order_cg (mean +- s.e.) | stationary | MSD (D_b^2, mean) | tray time (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for t in table:
        if not t["seeds_completed"]:
            print(f"| ({t['Phi_s']}, {t['Phi_b']}) | 0 of {t['seeds']} ({t['other_status']}) | | | | | | | | |")
            continue
        print(f"| ({t['Phi_s']}, {t['Phi_b']}) | {t['seeds_completed']} of {t['seeds']} | {t['classes']} "
              f"| {t['class']} | {t['bands']} | {t['m_star']} | {t['order_cg_mean']} +- {t['order_cg_sem']} "
              f"| {t['stationary']} of {t['seeds_completed']} | {t['msd_mean']} | {t['tray_time']} |")
    agree = sum(1 for t in table if t["class"] not in ("split", "-") and t["seeds_completed"] == len(seeds))
    full = sum(1 for t in table if t["seeds_completed"] == len(seeds))
    print(f"\n{full} points with every seed completed; the seeds share the class at {agree} of them.")


if __name__ == "__main__":
    main()
