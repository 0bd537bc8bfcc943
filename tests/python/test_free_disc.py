"""A free disc follows the tray (eq. 5 of physics.md), driven from Python with a custom initial state."""
import math

import numpy as np
import pytest

import trayseg
from conftest import STRIPES


def fit_sinusoid(t, v, w):
    """Least squares v = a sin(w t) + b cos(w t) + c: (amplitude, lag behind sin(w t) in rad)."""
    m = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    a, b, _ = np.linalg.lstsq(m, v, rcond=None)[0]
    return math.hypot(a, b), -math.atan2(b, a)


# physics.md, "Numbers that follow": velocity amplitude (cm/s), lag behind the tray velocity (deg).
@pytest.mark.parametrize("species, diameter, v_amp, lag_deg", [(1, 0.7, 13.45, 81.5), (0, 1.0, 0.336, 89.8)],
                         ids=["small", "big"])
def test_free_disc_follows_the_tray(species, diameter, v_amp, lag_deg):
    sim = trayseg.Simulation(STRIPES, set={"noise.Gamma": 0, "run.dt": 2.5e-5}, progress=False,
                             state=dict(x=np.array([20.0]), y=np.array([10.0]), diameter=np.array([diameter]),
                                        species=np.array([species])))
    m = sim.model
    tau = m.mass[species] / m.drag[species]  # (s)
    sim.advance(8 * tau)  # the start-up transient decays as exp(-t / tau): 3e-4 left
    w = 2 * math.pi * m.frequency
    per_sample = max(1, round(1 / m.frequency / 200 / sim.dt))  # 200 samples per period
    t, vx = [], []
    for _ in range(800):  # four periods
        sim.advance_steps(per_sample)
        st = sim.state()
        t.append(st.time)
        vx.append(st.vx[0])
        assert st.y[0] == 10.0 and st.vy[0] == 0.0  # no noise: it moves along x only
    amp, lag = fit_sinusoid(np.array(t), np.array(vx), w)
    print(f"measured: species {species}: velocity amplitude {amp:.5f} cm/s, lag {math.degrees(lag):.4f} deg")
    assert amp == pytest.approx(v_amp, rel=0.005)
    assert math.degrees(lag) == pytest.approx(lag_deg, rel=0.005)
    # The closed form, to the fit's precision: U = A w / sqrt(1 + (w tau)^2), lag = atan(w tau).
    assert amp == pytest.approx(m.amplitude * w / math.sqrt(1 + (w * tau) ** 2), rel=1e-3)
    assert lag == pytest.approx(math.atan(w * tau), abs=1e-3)
