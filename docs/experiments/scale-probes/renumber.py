#!/usr/bin/python3
# Throwaway probe (issue 20, 2026-12-21): particle-steps per second of the
# stripes scene packed on a tray F times the area, 0.2 s after the packing,
# with the discs numbered as the packer numbered them, renumbered by 1 cm
# columns, and shuffled (the state is the same; only the caller's numbers
# change, which key the noise and order each disc's force sum). Run from the
# repository root after the main build:
#   taskset -c 0 /usr/bin/python3 docs/experiments/scale-probes/renumber.py 16
import sys, time
import numpy as np
sys.path.insert(0, 'build/app/python')
import trayseg

sc = 'scenarios/stripes.toml'
f = float(sys.argv[1]); s = f ** 0.5
ov = {"run.dt": 6e-6, "tray.Lx": 40.0 * s, "tray.Ly": 20.0 * s}
sim = trayseg.Simulation(sc, threads=1, progress=False, set=ov)
sim.advance(0.2)
d = sim.state().to_dict()

def rate(t):
    m = trayseg.Simulation(sc, threads=1, progress=False, state=t, set=ov)
    n = len(t['x']); m.advance(20 * 6e-6); best = 0
    steps = max(50, int(3e8 / n))
    for _ in range(3):
        t0 = time.perf_counter(); m.advance(steps * 6e-6); dt = time.perf_counter() - t0
        best = max(best, n * steps / dt)
    return best

r0 = rate(d)
key = np.floor(d['x']).astype(np.int64) * 100000 + np.floor(d['y']).astype(np.int64)
r1 = rate({k: v[np.argsort(key, kind='stable')] for k, v in d.items()})
r2 = rate({k: v[np.random.default_rng(2).permutation(len(d['x']))] for k, v in d.items()})
print(f"F {f}: packer's numbers {r0:.3g}, by column {r1:.3g} (cost x{r0 / r1:.2f}), shuffled {r2:.3g} (x{r0 / r2:.2f})")
