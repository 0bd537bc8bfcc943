#!/usr/bin/python3
"""How far the strongest big-rich and small-rich regions of a run's last
frame stand out in the real-space stripe profile, in its standard errors.

Usage: band_peaks.py RUN_DIR [RUN_DIR ...]

For each RUN_DIR/dump.lammpstrj, the last frame's profile is computed as
stripe_profile does it (physics/analysis/analysis.hpp: bins of 0.25 cm
along x over the full height, periodic Gaussian smoothing of 1 cm; f_j the
smoothed big number fraction, e_j its binomial standard error for labels
at random, x = N_b / N) and printed: x, max (f_j - x) / e_j (the strongest
big-rich region), min (f_j - x) / e_j (the strongest small-rich one), the
share of the ring that is big-rich, and the largest peak a pure big region
(f = 1) could reach at the tray's mean disc density, sqrt(n_eff (1 - x) / x)
with n_eff = (sum_k K_k n)^2 / sum_k K_k^2 n for a uniform n. A band whose
peak is below the significance of 4 merges into its neighbours, so where a
pure big band cannot reach 4 the real-space count cannot see it.
"""
import math
import pathlib
import sys

import numpy as np


def last_frame(path):
    lines = pathlib.Path(path).read_text().splitlines()
    starts = [i for i, line in enumerate(lines) if line.strip() == "ITEM: TIME"]
    i = starts[-1]
    n = int(lines[i + 5])
    lx = float(lines[i + 7].split()[1])
    ly = float(lines[i + 8].split()[1])
    cols = lines[i + 10].split()[2:]  # ITEM: ATOMS id type radius x y ...
    rows = np.array([[float(v) for v in line.split()] for line in lines[i + 11:i + 11 + n]])
    return float(lines[i + 1]), lx, ly, {c: rows[:, k] for k, c in enumerate(cols)}


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for run in sys.argv[1:]:
        t, lx, _, a = last_frame(pathlib.Path(run) / "dump.lammpstrj")
        nbins = max(1, round(lx / 0.25))
        w = lx / nbins
        big = a["type"] == 1
        b = np.minimum((np.mod(a["x"], lx) / w).astype(int), nbins - 1)
        n = np.bincount(b, minlength=nbins).astype(float)
        nb = np.bincount(b, weights=big, minlength=nbins)
        reach = int(4 * 1.0 / w)
        shifts = range(-reach, reach + 1)
        kernel = {k: math.exp(-(k * w) ** 2 / 2.0) for k in shifts}

        def smooth(v, power=1):
            return sum(kernel[k] ** power * np.roll(v, -k) for k in shifts)

        sn = smooth(n)
        x = big.mean()
        f = smooth(nb) / sn
        e = np.sqrt(x * (1 - x) * smooth(n, 2)) / sn
        z = (f - x) / e
        uniform = n.mean()
        n_eff = (sum(kernel.values()) * uniform) ** 2 / (sum(v * v for v in kernel.values()) * uniform)
        print(f"{pathlib.Path(run).name} (t = {t:g} s): x = {x:.3f}, strongest big-rich {z.max():.2f}, "
              f"small-rich {z.min():.2f} standard errors; big-rich share of the ring {np.mean(f > x):.2f}; "
              f"a pure big region could reach {math.sqrt(n_eff * (1 - x) / x):.2f}")


if __name__ == "__main__":
    main()
