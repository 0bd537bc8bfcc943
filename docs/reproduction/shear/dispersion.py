#!/usr/bin/env python3
"""Dispersion relation of the layered state (Fig. 4, issue 21): the growth
rate of each Fourier mode of the interface in its early, linear regime,
averaged over runs with different seeds, from `trayseg analyze` of each run.

    docs/reproduction/shear/dispersion.py RUN_DIR... \
        [--trayseg build/trayseg] [--out docs/reproduction/shear/dispersion] \
        [--from 0] [--to 40] [--modes 40] [--group 4]

For each run folder (dump.lammpstrj + scenario.toml of the shear scene) it
runs `trayseg analyze` into a temporary folder, reads the interface
spectrum |h_m|(t) (m = 1..80: wavelength Lx / m), and fits ln|h_m| = a +
sigma_m t by least squares over [--from, --to] (s). Into --out it writes:
  dispersion.csv  per mode m <= --modes: wavelength (cm), k = 2 pi m / Lx
                  (1/cm), the mean sigma over the runs (1/s), its standard
                  error, and each run's sigma
  dispersion_grouped.csv  the same for groups of --group neighbouring modes
                  (each run's sigma averaged over the group first): a single
                  mode's rate is a noisy measure, a group's less so
  fastest.txt     the mode and the group of the largest mean sigma, and each
                  run's own fastest mode
  dispersion.gp / dispersion.png   sigma against k with error bars (gnuplot)
Only the Python standard library and gnuplot are needed.
"""
import argparse
import csv
import math
import os
import statistics
import subprocess
import sys
import tempfile


def spectrum(trayseg, run):
    """(Lx, times, {m: [|h_m|]}) of one run folder."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "analysis.csv")
        subprocess.run([trayseg, "analyze", run, "--out", out], check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(tmp, "analysis_interface_spectrum.csv")) as f:
            rows = list(csv.DictReader(f))
    lx = None
    with open(os.path.join(run, "scenario.toml")) as f:
        section = ""
        for line in f:
            line = line.split("#")[0].strip()
            if line.startswith("["):
                section = line
            elif section == "[tray]" and line.startswith("Lx"):
                lx = float(line.split("=")[1])
    t = [float(r["t"]) for r in rows]
    modes = {}
    for key in rows[0]:
        if key.startswith("h"):
            modes[int(key[1:])] = [float(r[key]) for r in rows]
    return lx, t, modes


def slope(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("runs", nargs="+")
    p.add_argument("--trayseg", default="build/trayseg")
    p.add_argument("--out", default="docs/reproduction/shear/dispersion")
    p.add_argument("--from", dest="t0", type=float, default=0.0)
    p.add_argument("--to", dest="t1", type=float, default=40.0)
    p.add_argument("--modes", type=int, default=40)
    p.add_argument("--group", type=int, default=4)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)

    runs = []
    for run in a.runs:
        lx, t, modes = spectrum(a.trayseg, run)
        keep = [k for k, tk in enumerate(t) if a.t0 - 1e-9 <= tk <= a.t1 + 1e-9]
        if len(keep) < 3:
            sys.exit("%s: fewer than 3 frames in [%g, %g] s" % (run, a.t0, a.t1))
        sig = {}
        for m, h in modes.items():
            if m > a.modes:
                continue
            pts = [(t[k], math.log(h[k])) for k in keep if h[k] > 0]
            sig[m] = slope([q[0] for q in pts], [q[1] for q in pts]) if len(pts) >= 3 else math.nan
        runs.append({"name": os.path.basename(os.path.normpath(run)), "Lx": lx, "sigma": sig,
                     "frames": len(keep)})
    lx = runs[0]["Lx"]
    if any(r["Lx"] != lx for r in runs):
        sys.exit("the runs have different tray lengths")

    rows = []
    for m in sorted(runs[0]["sigma"]):
        vals = [r["sigma"][m] for r in runs]
        mean = statistics.fmean(vals)
        se = statistics.stdev(vals) / math.sqrt(len(vals)) if len(vals) > 1 else math.nan
        rows.append((m, lx / m, 2 * math.pi * m / lx, mean, se, vals))
    with open(os.path.join(a.out, "dispersion.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["m", "wavelength_cm", "k_per_cm", "sigma_mean", "sigma_se"] +
                   ["sigma_" + r["name"] for r in runs])
        for m, lam, k, mean, se, vals in rows:
            w.writerow([m, "%.4g" % lam, "%.5g" % k, "%.5g" % mean, "%.3g" % se] + ["%.5g" % v for v in vals])

    groups = []
    ms = sorted(runs[0]["sigma"])
    for g0 in range(0, len(ms), a.group):
        gm = ms[g0:g0 + a.group]
        vals = [statistics.fmean(r["sigma"][m] for m in gm) for r in runs]
        mean = statistics.fmean(vals)
        se = statistics.stdev(vals) / math.sqrt(len(vals)) if len(vals) > 1 else math.nan
        kmid = statistics.fmean(2 * math.pi * m / lx for m in gm)
        groups.append((gm[0], gm[-1], kmid, 2 * math.pi / kmid, mean, se, vals))
    with open(os.path.join(a.out, "dispersion_grouped.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["m_from", "m_to", "k_mean_per_cm", "wavelength_cm", "sigma_mean", "sigma_se"] +
                   ["sigma_" + r["name"] for r in runs])
        for m0, m1, k, lam, mean, se, vals in groups:
            w.writerow([m0, m1, "%.5g" % k, "%.4g" % lam, "%.5g" % mean, "%.3g" % se] + ["%.5g" % v for v in vals])
    gbest = max(groups, key=lambda g: g[4])

    best = max(rows, key=lambda r: r[3])
    own = []
    for r in runs:
        m = max(r["sigma"], key=lambda q: r["sigma"][q])
        own.append("%s m = %d (%.3g cm, sigma %.4f 1/s)" % (r["name"], m, lx / m, r["sigma"][m]))
    # Modes whose mean is within one standard error of the largest: the
    # resolution of the maximum with this many runs.
    near = [r[0] for r in rows if math.isfinite(r[4]) and r[3] + r[4] >= best[3] - best[4]] or [best[0]]
    with open(os.path.join(a.out, "fastest.txt"), "w") as f:
        f.write("runs: %s; fit window [%g, %g] s, %d frames each\n" % (
            " ".join(r["name"] for r in runs), a.t0, a.t1, runs[0]["frames"]))
        f.write("fastest mean growth: m = %d, wavelength %.3g cm, k = %.4g 1/cm, sigma = %.4f +- %.4f 1/s\n" % (
            best[0], best[1], best[2], best[3], best[4]))
        f.write("modes within one standard error of it: %s (wavelengths %.3g-%.3g cm)\n" % (
            " ".join(str(m) for m in near), lx / max(near), lx / min(near)))
        f.write("fastest group of %d modes: m = %d-%d (wavelengths %.3g-%.3g cm), sigma = %.4f +- %.4f 1/s\n" % (
            a.group, gbest[0], gbest[1], lx / gbest[1], lx / gbest[0], gbest[4], gbest[5]))
        f.write("each run's fastest: %s\n" % "; ".join(own))

    gp = os.path.join(a.out, "dispersion.gp")
    with open(gp, "w") as f:
        f.write("set terminal pngcairo size 900,600\nset output 'dispersion.png'\n"
                "set datafile separator ','\nset key top right\n"
                "set xlabel 'k = 2 pi m / L_x (1/cm)'\nset ylabel 'growth rate sigma (1/s)'\n"
                "set title 'layered state: interface growth rate per mode, %d runs, fit over %g-%g s'\n"
                "set x2tics ('80 cm' %g, '40' %g, '20' %g, '13.3' %g, '10' %g, '8' %g)\n"
                "set link x2\nset grid x2tics\nset zeroaxis\n" % (
                    len(runs), a.t0, a.t1, 2 * math.pi / 80, 2 * math.pi / 40, 2 * math.pi / 20,
                    2 * math.pi / 13.333, 2 * math.pi / 10, 2 * math.pi / 8))
        plots = ["'dispersion.csv' using 3:%d with points pt 7 ps 0.4 lc rgb '#c0c0c0' notitle" % (6 + k)
                 for k in range(len(runs))]
        plots.append("'dispersion.csv' using 3:4 with linespoints lc rgb '#8080ff' pt 7 ps 0.6 "
                     "title 'per mode, mean over the runs'")
        plots.append("'dispersion_grouped.csv' using 3:5:6 with yerrorlines lc rgb 'black' lw 2 pt 7 "
                     "title 'groups of %d modes, mean +- standard error'" % a.group)
        f.write("plot " + ", \\\n     ".join(plots) + "\n")
    subprocess.run(["gnuplot", "dispersion.gp"], cwd=a.out, check=True)
    with open(os.path.join(a.out, "fastest.txt")) as f:
        sys.stdout.write(f.read())


if __name__ == "__main__":
    main()
