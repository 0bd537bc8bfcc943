#!/usr/bin/python3
"""Fig. 1 with its continued points: one seed's table at the end of its runs.

Usage: continued.py OUT.csv SERIES_OUT.csv BASE.csv CONT_DIR [CONT_DIR ...]

BASE.csv is a seed's phase_diagram.csv (the 1000-s sweep); each CONT_DIR is
a `trayseg sweep --from` folder that continued some of its points from their
last frames, given in the order they ran (a later one may continue an
earlier one's point). Writes OUT.csv: BASE's rows, each continued point's
row replaced by its last continuation's (its class, measures and
stationarity are that run's, read at its end), with two added columns:
tray_time (s: the time since BASE's start, BASE's t_end plus every
continuation's) and continued_in (the last CONT_DIR, or empty).
SERIES_OUT.csv: every continued point's real-space count, m*, order_cg and
mean big-band width every 10 s of each continuation, on that tray time.
Nothing is filled in: a continued point that is not completed keeps its
status, without a class.
"""
import csv
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from series import thinned, write  # noqa: E402  (the same thinning as series.py)

STEP = 10.0  # s between the series' rows


def key_of(row):
    return (float(row["species.small.area_fraction"]), float(row["species.big.area_fraction"]))


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    out, series_out, base_csv = (pathlib.Path(a) for a in sys.argv[1:4])
    conts = [pathlib.Path(a) for a in sys.argv[4:]]
    with open(base_csv) as f:
        base = list(csv.DictReader(f))
    fields = list(base[0]) + ["tray_time", "continued_in"]
    by_key = {key_of(r): r for r in base}
    replaced = {}
    series = []
    for d in conts:
        with open(d / "phase_diagram.csv") as f:
            for r in csv.DictReader(f):
                k = key_of(r)
                if k not in by_key:
                    sys.exit(f"{d}: point {k} is not in {base_csv}")
                prev = replaced.get(k, by_key[k])
                offset = float(prev.get("tray_time", prev["t_end"]))
                run_dir = d / r["point"]
                r = dict(r)
                # The base's labels of the grid values ("0.40", not "0.4").
                r["species.small.area_fraction"] = by_key[k]["species.small.area_fraction"]
                r["species.big.area_fraction"] = by_key[k]["species.big.area_fraction"]
                r["point"] = by_key[k]["point"]
                r["tray_time"] = f"{offset + float(r['t_end']):g}" if r["t_end"] != "nan" else "nan"
                r["continued_in"] = f"{d.parent.name}/{d.name}"
                replaced[k] = r
                if r["status"] != "completed":
                    continue
                series += [[r["point"], r["species.small.area_fraction"], r["species.big.area_fraction"]] + q
                           for q in thinned(run_dir / "series.csv", STEP, offset)]
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in base:
            k = key_of(r)
            row = replaced.get(k, dict(r, tray_time=r["t_end"], continued_in=""))
            w.writerow({x: row.get(x, "") for x in fields})
    write(series_out, series)
    print(f"wrote {out} ({len(replaced)} of {len(base)} points continued) and {series_out} ({len(series)} rows)")


if __name__ == "__main__":
    main()
