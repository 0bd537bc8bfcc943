"""The GIL is released while the engine steps; Ctrl-C stops an advance after its piece."""
import hashlib
import os
import signal
import threading
import time

import numpy as np
import pytest

import trayseg
from conftest import STRIPES

# The stripes scene, 993 discs: about 0.7 s of CPU time per second of tray time on one core.
SCENE = {"run.dt": 2.5e-5}


def make(seed=1):
    return trayseg.Simulation(STRIPES, set=dict(SCENE, **{"run.seed": seed}), threads=1, progress=False)


def test_python_runs_while_the_engine_steps():
    # Held by advance(), the GIL would stop this loop for the whole call.
    sim = make()
    done = threading.Event()
    ticks = []

    def work():
        sim.advance(1.0)
        done.set()

    t0 = time.perf_counter()
    worker = threading.Thread(target=work)
    worker.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    wall = time.perf_counter() - t0
    gaps = np.diff([t0] + ticks)
    print(f"measured: advance {wall:.2f} s, {len(ticks)} ticks, longest gap {gaps.max() * 1e3:.0f} ms")
    assert wall > 0.3  # long enough to tell
    # This thread sleeps 1 ms per tick: its longest pause is far below the advance.
    assert gaps.max() < 0.25 * wall


def sequential_and_parallel(prepare):
    """Wall time (s) of a() then b() in this thread, and of a fresh a() and b() in two threads at once;

    prepare() returns the pair (a, b)."""
    a, b = prepare()
    t0 = time.perf_counter()
    a()
    b()
    sequential = time.perf_counter() - t0
    threads = [threading.Thread(target=f) for f in prepare()]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return sequential, time.perf_counter() - t0


def hashing():
    # sha256 of 512 MiB: hashlib releases the GIL while it hashes a buffer over 2 KiB.
    h = hashlib.sha256()
    for _ in range(64):
        h.update(BUFFER)


BUFFER = bytes(8 << 20)


def test_two_simulations_in_two_threads_run_in_parallel():
    if (os.cpu_count() or 1) < 2:
        pytest.skip("needs 2 cores")
    seconds = 1.0  # tray time per simulation (s)
    ratios, baseline = [], []
    for attempt in range(3):  # up to 3: other work on the machine only makes a ratio worse
        # What the machine gives two threads now: a workload known to release the GIL.
        seq, par = sequential_and_parallel(lambda: (hashing, hashing))
        baseline.append(par / seq)
        sims = []

        def pair():
            sims[:] = [make(1), make(2)]
            return [lambda s=s: s.advance(seconds) for s in sims]

        seq, par = sequential_and_parallel(pair)
        assert sims[0].step == sims[1].step == round(seconds / sims[0].dt)  # the pair run in threads
        ratios.append(par / seq)
        print(f"measured: sequential {seq:.2f} s, two threads {par:.2f} s, ratio {ratios[-1]:.2f} "
              f"(hashlib's {baseline[-1]:.2f})")
        if ratios[-1] < 0.85:
            break
    # 1.0 with the GIL held (one engine at a time), 0.5 on two free cores; 0.85 leaves room for a
    # machine shared with other work.
    if min(ratios) >= 0.85 and min(baseline) >= 0.85:
        # The scheduler gave this process one core's worth (e.g. other sessions' autogroups busy):
        # even hashlib's threads did not run at once, so this run cannot tell.
        pytest.skip(f"the machine ran no two threads at once (hashlib ratios {baseline}; ours {ratios})")
    assert min(ratios) < 0.85, (ratios, baseline)


def test_one_simulation_is_used_by_one_thread_at_a_time():
    sim = make()
    worker = threading.Thread(target=sim.advance, args=(0.1,))
    worker.start()
    refused = None
    while worker.is_alive() and refused is None:
        try:
            sim.state()
        except RuntimeError as e:
            refused = e
        time.sleep(0.005)
    worker.join()
    assert refused is not None and "busy in another thread" in str(refused)
    assert sim.step == 4000 and sim.state().step == 4000  # usable again


def test_ctrl_c_raises_keyboard_interrupt_and_the_simulation_stays_usable():
    sim = make()
    # A process started in the background by a non-interactive shell (as CI
    # may be) inherits SIGINT ignored, and Python then leaves it ignored:
    # install Python's own handler, as an interactive session has it.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.4, os.kill, (os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.advance(1000.0)  # hours: only the signal ends it
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    wall = time.perf_counter() - t0
    print(f"measured: interrupted after {wall:.2f} s at step {sim.step}")
    assert wall < 0.4 + 2.0  # within a piece (~0.2 s of wall time) of the signal
    step = sim.step
    assert 0 < step < sim.model.dt ** -1 * 1000
    st = sim.state()  # the end of a piece: checked by the guard
    assert st.step == step and np.isfinite(st.x).all()
    sim.advance(0.01)
    assert sim.step == step + 400
