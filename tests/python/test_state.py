"""Custom initial states from numpy (validated), and State snapshots whose views outlive the Simulation."""
import gc
import weakref

import numpy as np
import pytest

import trayseg
from conftest import STRIPES

SET = {"species.big.count": 20, "species.small.count": 40, "run.dt": 2.5e-5}


def two_discs(**over):
    d = dict(x=np.array([10.0, 30.0]), y=np.array([5.0, 15.0]), vx=np.array([1.0, -2.0]), vy=np.array([0.5, 0.0]),
             diameter=np.array([1.0, 0.7]), species=np.array([0, 1]))
    d.update(over)
    return d


def test_custom_state_is_taken_as_given():
    d = two_discs(fixed=np.array([False, True]))
    sim = trayseg.Simulation(STRIPES, set=SET, state=d, progress=False)
    st = sim.state()
    assert len(st) == 2 and sim.discs == 2 and st.step == 0
    for k in ("x", "y", "diameter"):
        assert np.array_equal(getattr(st, k), d[k]), k
    # A disc held fixed has velocity zero (Backend::set_fixed); the other keeps its own.
    assert st.vx.tolist() == [1.0, 0.0] and st.vy.tolist() == [0.5, 0.0]
    assert st.species.tolist() == [0, 1] and st.fixed.tolist() == [False, True]
    # Lists work (numpy.asarray); vx, vy, fixed default to 0.
    sim = trayseg.Simulation(STRIPES, set=SET, progress=False,
                             state=dict(x=[10.0], y=[5.0], diameter=[1.0], species=[1]))
    assert sim.state().vx.tolist() == [0.0]


def test_a_state_round_trips_through_to_dict():
    a = trayseg.Simulation(STRIPES, set=SET, progress=False)
    a.advance(0.05)
    d = a.state().to_dict()
    d["x"][0] = (d["x"][0] + 1.0) % a.model.Lx  # writable copies
    b = trayseg.Simulation(STRIPES, set=SET, state=d, progress=False)
    assert np.array_equal(b.state().x, d["x"]) and np.array_equal(b.state().vy, d["vy"])
    c = trayseg.Simulation(STRIPES, set=SET, state=a.state(), progress=False)  # a State itself
    assert np.array_equal(c.state().y, a.state().y)


BAD = [
    (dict(x=np.array([10, 30])), "state['x']: dtype int64; expected float64"),
    (dict(vx=np.array([1.0, 2.0], dtype=np.float32)), "state['vx']: dtype float32; expected float64"),
    (dict(y=np.array([[5.0, 15.0]])), "state['y']: shape (1, 2); expected a 1-D array"),
    (dict(vy=np.array([0.0, 0.0, 0.0])), "state: 'vy' has 3 entries, 'x' has 2"),
    (dict(species=np.array([0])), "state: 'species' has 1 entries, 'x' has 2"),
    (dict(x=np.array([10.0, np.nan])), r"state['x'][1] = nan: not finite"),
    (dict(vx=np.array([np.inf, 0.0])), r"state['vx'][0] = inf: not finite"),
    (dict(x=np.array([10.0, 40.0])), r"state['x'][1] = 40: outside the tray; x must lie in [0, Lx) = [0, 40) cm"),
    (dict(x=np.array([-0.5, 30.0])), r"state['x'][0] = -0.5: outside the tray"),
    (dict(y=np.array([5.0, 20.5])), r"state['y'][1] = 20.5: outside the tray; y must lie in [0, Ly] = [0, 20] cm"),
    (dict(diameter=np.array([1.0, 0.0])), r"state['diameter'][1] = 0: must be positive"),
    (dict(species=np.array([0, 2])), r"state['species'][1] = 2: must be 0 (big) or 1 (small)"),
    (dict(species=np.array([0.0, 1.0])), "state['species']: dtype float64; expected an integer or bool"),
    (dict(fixed=np.array([0, 3])), r"state['fixed'][1] = 3: must be 0 or 1"),
    (dict(vz=np.array([0.0, 0.0])), "state: unknown key 'vz'"),
    (dict(x=np.array([], dtype=float), y=np.array([], dtype=float), vx=np.array([], dtype=float),
          vy=np.array([], dtype=float), diameter=np.array([], dtype=float), species=np.array([], dtype=int)),
     "state: no discs"),
    # The guard of trayseg run: too fast, overlapping.
    (dict(vx=np.array([2e5, 0.0])), "state: the initial state is refused: disc 0 (dump id 1, big) at step 0"),
    (dict(x=np.array([10.0, 10.2]), y=np.array([5.0, 5.0])), "state: the initial state is refused: disc "),
]


@pytest.mark.parametrize("over, message", BAD, ids=[m for _, m in BAD])
def test_bad_state_is_refused_with_a_clear_value_error(over, message):
    with pytest.raises(ValueError) as e:
        trayseg.Simulation(STRIPES, set=SET, state=two_discs(**over), progress=False)
    assert str(e.value).startswith(message), str(e.value)


def test_missing_key_and_wrong_type():
    d = two_discs()
    del d["diameter"]
    with pytest.raises(ValueError, match="state: missing 'diameter'"):
        trayseg.Simulation(STRIPES, set=SET, state=d, progress=False)
    with pytest.raises(TypeError, match="state: expected a trayseg.State or a dict"):
        trayseg.Simulation(STRIPES, set=SET, state=[1.0, 2.0], progress=False)


def test_views_keep_their_snapshot_alive_after_the_simulation_is_gone():
    sim = trayseg.Simulation(STRIPES, set=SET, progress=False)
    sim.advance(0.02)
    st = sim.state()
    x, vy, species = st.x, st.vy, st.species
    copies = x.copy(), vy.copy(), species.copy()
    assert x.base is st and not x.flags.writeable
    with pytest.raises(ValueError):
        x[0] = 1.0  # read-only: writing would not change the simulation anyway
    sim.advance(0.02)  # a later step does not change the snapshot
    assert np.array_equal(x, copies[0])
    gone = weakref.ref(sim)
    del sim, st
    gc.collect()
    assert gone() is None
    junk = [np.full(len(x), 7.0) for _ in range(100)]  # reuse freed memory, if it were freed
    assert np.array_equal(x, copies[0]) and np.array_equal(vy, copies[1]) and np.array_equal(species, copies[2])
    assert x.sum() == copies[0].sum() and len(junk) == 100
    assert isinstance(x.base, trayseg.State) and x.base.step == 800
