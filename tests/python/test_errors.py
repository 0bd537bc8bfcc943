"""Bad input: the Python exceptions carry the CLI's messages, and nothing is made or written."""
import os

import numpy as np
import pytest

import trayseg
from conftest import STRIPES

# --set items the CLI refuses before any work starts (exit 2).
BAD_SETS = [
    ["run.dtt=1"],                          # unknown key
    ["run.dt=-1.0"],                        # a value out of bounds
    ["run.dt"],                             # not key=value
    ["run.backend=bullet"],                 # a name not allowed
    ["tray.Lx=abc"],                        # a string where a number goes
    ["species.big.area_fraction=0.9"],      # valid keys that do not go together
    ["run.dt=0.01"],                        # above the stability limit of the stiffest contact
]


@pytest.mark.parametrize("items", BAD_SETS, ids=lambda s: s[0])
def test_bad_override_has_the_cli_message(cli, tmp_path, items):
    r = cli(["run", STRIPES], out=tmp_path / "out", overrides=items)
    assert r.returncode == 2, r.stderr
    assert not (tmp_path / "out").exists()
    with pytest.raises(trayseg.ScenarioError) as e:
        trayseg.Simulation(STRIPES, set=items, progress=False)
    assert isinstance(e.value, ValueError)
    assert "error: " + str(e.value) + "\n" in r.stderr
    assert os.listdir(tmp_path) == []  # the module writes nothing


def test_dict_values_are_the_cli_text(cli, tmp_path):
    # A float goes in as its repr: {"run.dt": -1.0} is --set run.dt=-1.0.
    r = cli(["run", STRIPES], out=tmp_path / "o", overrides=["run.dt=-1.0"])
    with pytest.raises(trayseg.ScenarioError) as e:
        trayseg.Simulation(STRIPES, set={"run.dt": -1.0}, progress=False)
    assert "error: " + str(e.value) + "\n" in r.stderr


def test_combination_error_is_a_scenario_error():
    with pytest.raises(trayseg.ScenarioCombinationError) as e:
        trayseg.Simulation(STRIPES, set={"species.big.area_fraction": 0.9}, progress=False)
    assert isinstance(e.value, trayseg.ScenarioError)


@pytest.mark.parametrize("text", ["[run]\ndt = \n", "[run]\nbogus = 1\n", "[tray]\nLx = -4.0\n"])
def test_bad_file_has_the_cli_message(cli, tmp_path, text):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    r = cli(["run", f], out=tmp_path / "out")
    assert r.returncode == 2
    with pytest.raises(trayseg.ScenarioError) as e:
        trayseg.Simulation(f, progress=False)
    assert "error: " + str(e.value) + "\n" in r.stderr


def test_missing_file_has_the_cli_message(cli, tmp_path):
    f = tmp_path / "missing.toml"
    r = cli(["run", f], out=tmp_path / "out")
    with pytest.raises(trayseg.ScenarioError) as e:
        trayseg.Simulation(str(f), progress=False)
    assert "error: " + str(e.value) + "\n" in r.stderr


@pytest.mark.parametrize("bad, kind", [
    ({"run.dt": object()}, TypeError),
    ({1: 2}, TypeError),
    ("run.dt=1e-5", TypeError),
    ([3], TypeError),
])
def test_set_of_the_wrong_type(bad, kind):
    with pytest.raises(kind):
        trayseg.Simulation(STRIPES, set=bad, progress=False)


def test_negative_threads():
    with pytest.raises(ValueError, match="threads = -1"):
        trayseg.Simulation(STRIPES, threads=-1, progress=False)


def test_bad_arguments_leave_the_simulation_as_it_was():
    sim = trayseg.Simulation(STRIPES, set={"species.big.count": 10, "species.small.count": 20}, progress=False)
    before = sim.state().x.copy()
    for call in (lambda: sim.advance(-1.0), lambda: sim.advance(float("nan")), lambda: sim.advance_to(float("inf")),
                 lambda: sim.render(color="rainbow"), lambda: sim.render(view="side"),
                 lambda: sim.render(pixels_per_cm=0), lambda: sim.record_dump("/nonexistent/dir/d.lammpstrj"),
                 lambda: sim.record_dump(os.devnull, interval=0.0)):
        with pytest.raises((ValueError, RuntimeError)):
            call()
    assert sim.step == 0
    assert np.array_equal(sim.state().x, before)
    sim.advance(0.01)
    assert sim.step == round(0.01 / sim.dt)
