"""The GIL is released while the engine steps; Ctrl-C stops an advance after its piece."""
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


def busy(sim):
    """Whether sim is inside an advance() in another thread (state() refuses then)."""
    try:
        sim.state()
        return False
    except RuntimeError as e:
        assert "busy in another thread" in str(e)
        return True


def test_two_simulations_advance_at_the_same_time():
    # Both calls in progress at one moment: neither waits for the other to finish, as it would
    # if advance() held the GIL or the module had one lock for all engines. (Whether two cores
    # then halve the wall time is the machine's business, not a unit test's.)
    sims = [make(1), make(2)]
    workers = [threading.Thread(target=s.advance, args=(1.0,)) for s in sims]
    for w in workers:
        w.start()
    both = False
    while not both and any(w.is_alive() for w in workers):
        both = all(busy(s) for s in sims)
        time.sleep(0.001)
    for w in workers:
        w.join()
    assert both
    assert sims[0].step == sims[1].step == round(1.0 / sims[0].dt)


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
