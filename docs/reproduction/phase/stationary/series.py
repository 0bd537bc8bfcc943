#!/usr/bin/python3
"""The Fig. 1 sweep at stationarity: every point's series, thinned.

Usage: series.py SWEEP_DIR OUT.csv [STEP_S]

Reads SWEEP_DIR/pNNN/series.csv and scenario overrides from
SWEEP_DIR/pNNN/summary.json of every completed point and writes one CSV of
(point, Phi_s, Phi_b, t, order_cg, stripe_count_rs, m_star, big_band_mean)
every STEP_S seconds of tray time (default 10 s), so that the committed
file shows how each point got to its final state without its dump.
"""
import csv
import json
import math
import pathlib
import sys


HEADER = ["point", "phi_s", "phi_b", "t", "order_cg", "stripe_count_rs", "m_star", "big_band_mean"]


def thinned(series_csv, step, offset=0.0):
    """A run's series.csv every `step` s: [t + offset, order_cg, stripe_count_rs, m_star, big_band_mean]."""
    rows, next_t = [], 0.0
    with open(series_csv) as f:
        for r in csv.DictReader(f):
            t = float(r["t"])
            if t + 1e-9 < next_t:
                continue
            rows.append([f"{offset + t:g}", r["order_cg"], r["stripe_count_rs"], r["m_star"],
                         "" if math.isnan(float(r["big_band_mean"] or "nan")) else r["big_band_mean"]])
            next_t = round(t / step) * step + step
    return rows


def write(out, rows):
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(HEADER)
        w.writerows(rows)


def main():
    sweep = pathlib.Path(sys.argv[1])
    out = pathlib.Path(sys.argv[2])
    step = float(sys.argv[3]) if len(sys.argv) > 3 else 10.0
    rows = []
    for p in sorted(sweep.glob("p[0-9][0-9][0-9]")):
        summary = p / "summary.json"
        if not summary.exists():
            continue
        s = json.loads(summary.read_text())
        if s.get("status") != "completed":
            continue
        over = dict(o.split("=", 1) for o in s["overrides"])
        phi_s = over["species.small.area_fraction"]
        phi_b = over["species.big.area_fraction"]
        rows += [[p.name, phi_s, phi_b] + r for r in thinned(p / "series.csv", step)]
    write(out, rows)
    print(f"{out}: {len(rows)} rows from {len({r[0] for r in rows})} points")


if __name__ == "__main__":
    main()
