#!/usr/bin/env python3
"""Coarsening of the stripes (issue 21): stripe count, spacing and stationarity
of a set of runs of the stripes scene, from `trayseg analyze` of each run.

    docs/reproduction/coarsening/coarsening.py RUN_DIR... \
        [--trayseg build/trayseg] [--out docs/reproduction/coarsening] \
        [--fit-from 50] [--fit-to T] [--every 5]

For each run folder (dump.lammpstrj + scenario.toml) it runs `trayseg analyze`
into a temporary folder and writes, into --out:
  <run>.csv      every --every seconds of the stroboscopic frames: t (s),
                 stripe_count_rs, m_star, big_band_mean, small_band_mean (cm),
                 order_cg, order
  runs.csv       per run: the end time, analysis.json's stationarity (stationary,
                 since, stripe count, share of frames at it, window) and the
                 run's fitted coarsening exponent
  coarsening.csv the spacing Lx / n(t) averaged over the runs on a common time
                 grid (mean, standard error, runs counted)
  fit.txt        the coarsening law  spacing = c t^alpha  fitted to the run
                 mean over [--fit-from, --fit-to] (default: to the runs' common
                 end), alpha's error from a jackknife over the runs
  coarsening.gp / coarsening.png   the figure (gnuplot)
Only the Python standard library and gnuplot are needed.
"""
import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile


def analyze(trayseg, run):
    """analysis.csv rows (dicts) and analysis.json of one run folder."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "analysis.csv")
        subprocess.run([trayseg, "analyze", run, "--out", out], check=True,
                       stdout=subprocess.DEVNULL)
        with open(out) as f:
            rows = list(csv.DictReader(f))
        with open(os.path.join(tmp, "analysis.json")) as f:
            info = json.load(f)
    return rows, info


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def line_fit(xs, ys):
    """Least-squares slope and intercept of y = a + b x."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return b, my - b * mx


def power_fit(ts, ls, t0, t1):
    """alpha and c of l = c t^alpha over t0 <= t <= t1 (finite l > 0)."""
    pts = [(math.log(t), math.log(l)) for t, l in zip(ts, ls)
           if t0 <= t <= t1 and l > 0 and math.isfinite(l)]
    if len(pts) < 3:
        return math.nan, math.nan
    b, a = line_fit([p[0] for p in pts], [p[1] for p in pts])
    return b, math.exp(a)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="run folders of the stripes scene")
    ap.add_argument("--trayseg", default="build/trayseg", help="the trayseg binary")
    ap.add_argument("--out", default="docs/reproduction/coarsening", help="output folder")
    ap.add_argument("--fit-from", type=float, default=50.0,
                    help="start of the coarsening fit (s): once stripes have formed")
    ap.add_argument("--fit-to", type=float, default=math.inf,
                    help="end of the coarsening fit (s; default: the runs' common end)")
    ap.add_argument("--every", type=float, default=5.0, help="time between kept rows (s)")
    a = ap.parse_args()
    if not (a.fit_from > 0 and a.every > 0 and a.fit_to > a.fit_from):
        sys.exit("coarsening.py: --fit-from and --every must be > 0 (s), --fit-to above --fit-from")
    os.makedirs(a.out, exist_ok=True)

    runs = []
    for run in a.runs:
        rows, info = analyze(a.trayseg, run)
        name = os.path.basename(os.path.normpath(run))
        rows = [r for r in rows if r["stroboscopic"] == "1" and math.isfinite(number(r["t"]))]
        Lx = float(info["Lx"])
        t = [float(r["t"]) for r in rows]
        n = [int(float(r["stripe_count_rs"])) for r in rows]
        spacing = [Lx / k if k > 0 else math.nan for k in n]
        runs.append({"name": name, "t": t, "n": n, "spacing": spacing, "rows": rows,
                     "stat": info["stationarity"], "Lx": Lx})
        with open(os.path.join(a.out, name + ".csv"), "w", newline="") as f:
            w = csv.writer(f)
            cols = ["t", "stripe_count_rs", "m_star", "big_band_mean", "small_band_mean",
                    "order_cg", "order"]
            w.writerow(cols)
            next_t = 0.0
            for r in rows:
                if float(r["t"]) + 1e-9 >= next_t:
                    w.writerow([r[c] for c in cols])
                    next_t += a.every

    # The run mean of the spacing on a common grid (each run's last frame at
    # or before the grid time).
    end = min(r["t"][-1] for r in runs)
    grid = [k * a.every for k in range(int(end / a.every) + 1)]
    mean, sem, count = [], [], []
    for g in grid:
        vals = []
        for r in runs:
            k = max(i for i, t in enumerate(r["t"]) if t <= g + 1e-9) if r["t"][0] <= g + 1e-9 else None
            if k is not None and math.isfinite(r["spacing"][k]):
                vals.append(r["spacing"][k])
        count.append(len(vals))
        mean.append(statistics.fmean(vals) if vals else math.nan)
        sem.append(statistics.stdev(vals) / math.sqrt(len(vals)) if len(vals) > 1 else math.nan)
    with open(os.path.join(a.out, "coarsening.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "spacing_mean", "spacing_sem", "runs"])
        for row in zip(grid, mean, sem, count):
            w.writerow(["%g" % row[0], "%.4g" % row[1], "%.3g" % row[2], row[3]])

    since = [r["stat"]["since"] for r in runs if r["stat"]["stationary"]]
    t_fit = min(a.fit_to, end)
    alpha, c = power_fit(grid, mean, a.fit_from, t_fit)
    # Jackknife over runs: the fit of the mean of all runs but one.
    jack = []
    if len(runs) > 1:
        for leave in range(len(runs)):
            m = []
            for gi, g in enumerate(grid):
                vals = []
                for ri, r in enumerate(runs):
                    if ri == leave or r["t"][0] > g + 1e-9:
                        continue
                    k = max(i for i, t in enumerate(r["t"]) if t <= g + 1e-9)
                    if math.isfinite(r["spacing"][k]):
                        vals.append(r["spacing"][k])
                m.append(statistics.fmean(vals) if vals else math.nan)
            jack.append(power_fit(grid, m, a.fit_from, t_fit)[0])
    nj = len(jack)
    alpha_err = (math.sqrt((nj - 1) / nj * sum((j - statistics.fmean(jack)) ** 2 for j in jack))
                 if nj > 1 and all(math.isfinite(j) for j in jack) else math.nan)

    with open(os.path.join(a.out, "runs.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "t_end", "stationary", "since", "stripe_count", "share_at_count",
                    "order_cg_mean", "window", "alpha_run"])
        for r in runs:
            s = r["stat"]
            a_run = power_fit(r["t"], r["spacing"], a.fit_from, min(a.fit_to, r["t"][-1]))[0]
            w.writerow([r["name"], "%g" % r["t"][-1], int(s["stationary"]),
                        "" if s["since"] is None else "%g" % s["since"], s["stripe_count"],
                        "%.3f" % s["share_at_count"], "%.3f" % s["order_cg_mean"],
                        "%g" % s["window"], "%.3f" % a_run])

    counts = [r["stat"]["stripe_count"] for r in runs if r["stat"]["stationary"]]
    with open(os.path.join(a.out, "fit.txt"), "w") as f:
        f.write("runs: %s\n" % " ".join(r["name"] for r in runs))
        f.write("common end: %g s; stationary: %d of %d runs, since (s): %s\n" % (
            end, len(since), len(runs), " ".join("%g" % s for s in since)))
        f.write("stationary stripe counts: %s\n" % " ".join(str(k) for k in counts))
        f.write("spacing = c t^alpha over [%g, %g] s of the run mean: alpha = %.3f +- %.3f "
                "(jackknife over %d runs), c = %.3g cm\n" % (a.fit_from, t_fit, alpha, alpha_err, nj, c))

    gp = os.path.join(a.out, "coarsening.gp")
    with open(gp, "w") as f:
        f.write("set terminal pngcairo size 900,600\nset output 'coarsening.png'\n"
                "set datafile separator ','\nset logscale xy\nset key bottom right\n"
                "set xlabel 't (s)'\nset ylabel 'stripe spacing L_x / n (cm)'\n"
                "set title 'stripes scene: real-space stripe spacing, %d runs'\n" % len(runs))
        f.write("set xrange [%g:%g]\nset yrange [5:45]\nset ytics (5, 8, 10, 13.3, 20, 40)\n" % (a.every, max(r["t"][-1] for r in runs)))
        plots = ["'coarsening.csv' using 1:($2-$3):($2+$3) with filledcurves lc rgb '#d8d8ff' "
                 "title 'mean +- standard error'"]
        plots += ["'%s.csv' using 1:(column(2) > 0 ? %g/column(2) : 1/0) with steps lc rgb '#a0a0a0' "
                  "notitle" % (r["name"], r["Lx"]) for r in runs]
        plots.append("'coarsening.csv' using 1:2 with lines lc rgb 'black' lw 2 title 'mean of the runs'")
        if math.isfinite(alpha):
            plots.append("(x >= %g && x <= %g) ? %g*x**%g : 1/0 lc rgb 'red' lw 2 "
                         "title 'c t^{%.2f}'" % (a.fit_from, t_fit, c, alpha, alpha))
        f.write("plot " + ", \\\n     ".join(plots) + "\n")
    subprocess.run(["gnuplot", "coarsening.gp"], cwd=a.out, check=True)
    with open(os.path.join(a.out, "fit.txt")) as f:
        sys.stdout.write(f.read())


if __name__ == "__main__":
    main()
