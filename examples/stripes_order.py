#!/usr/bin/env python3
"""The stripes scene driven from Python: the segregation order parameter
against time, and the final state, plotted with matplotlib into a PNG.

By default a short, small version (CI runs it): a 20 x 10 cm tray at the
scene's area fractions (about 250 discs), 2 s of tray time at dt = 2.5e-5 s,
which takes a few seconds. Stripes need far longer; the full scene of the
paper (40 x 20 cm, 993 discs, 100 s at the scenario's dt = 6e-6 s, several
minutes on 2 cores) is

    /usr/bin/python3 examples/stripes_order.py --full --out stripes_order.png

The module is taken from $TRAYSEG_BUILD/app/python when TRAYSEG_BUILD is
set, else from where `cmake --install` put it, else from the repository's
build/app/python (after `cmake --build build`). Writes OUT (PNG) and OUT
with .csv (time s, order, m_star: one row per sample).
"""
import argparse
import os
import pathlib
import sys

REPO = pathlib.Path(__file__).resolve().parents[1]
if "TRAYSEG_BUILD" in os.environ:  # this build tree's module first
    sys.path.insert(0, str(pathlib.Path(os.environ["TRAYSEG_BUILD"]) / "app" / "python"))
try:
    import trayseg
except ImportError:  # not installed: the repository's build tree
    sys.path.insert(0, str(REPO / "build" / "app" / "python"))
    import trayseg

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def parse():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="stripes_order.png", help="the PNG to write (default: %(default)s)")
    p.add_argument("--full", action="store_true", help="the scene as the scenario file has it: 40 x 20 cm, 100 s")
    p.add_argument("--duration", type=float, help="tray time to run (s); default 2, or 100 with --full")
    p.add_argument("--periods", type=int, help="drive periods between two samples of the order parameter "
                   "(a whole number: every sample sees the drive at the same phase); default 2, or 12 with --full")
    p.add_argument("--seed", type=int, default=3, help="run.seed (default: %(default)s)")
    p.add_argument("--threads", type=int, default=0, help="worker threads, 0 = all cores (default: %(default)s)")
    return p.parse_args()


def main():
    a = parse()
    duration = a.duration if a.duration is not None else (100.0 if a.full else 2.0)  # (s)
    overrides = {"run.seed": a.seed}
    if not a.full:
        # Half the tray each way at the same area fractions: a quarter of the discs.
        overrides.update({"tray.Lx": 20.0, "tray.Ly": 10.0, "run.dt": 2.5e-5})
    sim = trayseg.Simulation(REPO / "scenarios" / "stripes.toml", set=overrides, threads=a.threads,
                             progress=False)
    print(f"{sim!r}, dt = {sim.dt} s, {duration} s of tray time", file=sys.stderr)

    periods = a.periods if a.periods is not None else (12 if a.full else 2)
    every = periods / sim.model.frequency  # (s)
    times = [k * every for k in range(int(duration / every + 1e-9) + 1)]  # (s)
    if duration - times[-1] > 0.5 * sim.dt:
        times.append(duration)
    samples = []  # (time s, order, m_star)
    for t in times:
        sim.advance_to(t)  # the nearest step: the grid `trayseg run` samples on
        m = trayseg.analyze(sim.state(), sim.model)
        samples.append((m["time"], m["order"], m["m_star"]))
    st = sim.state()

    out = pathlib.Path(a.out)
    with open(out.with_suffix(".csv"), "w") as f:
        f.write("time,order,m_star\n")
        for t, order, m_star in samples:
            f.write(f"{t!r},{order!r},{m_star!r}\n")

    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4), gridspec_kw={"width_ratios": [1, 2]})
    t, order, _ = zip(*samples)
    left.plot(t, order, "o-", ms=3)
    left.set_xlabel("t (s)")
    left.set_ylabel("order parameter (0 mixed, 1 segregated)")
    left.set_ylim(min(0.0, min(order)), max(0.1, 1.1 * max(order)))
    left.grid(alpha=0.3)
    colours = ["tab:blue", "tab:orange"]  # big, small
    discs = [Circle((x, y), d / 2) for x, y, d in zip(st.x, st.y, st.diameter)]
    right.add_collection(PatchCollection(discs, facecolors=[colours[s] for s in st.species], linewidths=0))
    right.set_xlim(0, st.Lx)
    right.set_ylim(0, st.Ly)
    right.set_aspect("equal")
    right.set_xlabel("x (cm), the drive's direction (periodic)")
    right.set_ylabel("y (cm)")
    big = int((st.species == 0).sum())
    right.set_title(f"t = {st.time:.2f} s: {big} big (blue), {len(st) - big} small (orange)")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"wrote {out} and {out.with_suffix('.csv')}: order {order[0]:.3f} at t = 0, "
          f"{order[-1]:.3f} at t = {t[-1]:.2f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
