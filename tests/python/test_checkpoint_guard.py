"""Checkpoints (resume continues bit-identically on the reference backend) and the failure guard."""
import numpy as np
import pytest

import trayseg
from conftest import STRIPES

# A dump frame every drive period (1/12 s).
SCENE = {"species.big.count": 60, "species.small.count": 140, "run.dt": 2.5e-5, "run.dump_interval": 1 / 12,
         "run.seed": 5}
# Soft contacts: the guard stops the run at step 300 (an overlap above 0.5 D).
SOFT = ["contact.kn=10", "run.dt=1e-4", "run.duration=5"]


def bits(st):
    return b"".join(getattr(st, k).tobytes() for k in ("x", "y", "vx", "vy"))


def test_resume_continues_bit_identically(tmp_path):
    a = trayseg.Simulation(STRIPES, set=SCENE, threads=2, progress=False)
    a.record_dump(tmp_path / "a.lammpstrj")
    a.advance(0.25)  # 10000 steps, off the dump grid
    a.save_checkpoint(tmp_path / "run.ckpt")
    a.advance(0.35)
    b = trayseg.Simulation.resume(tmp_path / "run.ckpt", threads=1, progress=False)
    assert b.step == 10000 and b.scenario == a.scenario and b.discs == a.discs
    b.record_dump(tmp_path / "b.lammpstrj", append=True)
    b.advance(0.35)
    assert b.step == a.step == 24000
    assert bits(b.state()) == bits(a.state())
    # The dump continued after the resume equals the frames the uninterrupted run wrote after 0.25 s.
    whole = (tmp_path / "a.lammpstrj").read_text()
    tail = (tmp_path / "b.lammpstrj").read_text()
    assert tail.count("ITEM: TIMESTEP") == 4 and whole.endswith(tail)
    # A resumed simulation writes checkpoints too.
    b.save_checkpoint(tmp_path / "again.ckpt")
    c = trayseg.Simulation.resume(tmp_path / "again.ckpt", progress=False)
    assert c.step == 24000 and bits(c.state()) == bits(b.state())


def test_refused_checkpoint_has_the_cli_message(cli, tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    (run / "checkpoint.bin").write_bytes(b"TRAYSGCK" + bytes(40))
    r = cli(["resume", run])
    assert r.returncode == 2
    with pytest.raises(trayseg.CheckpointError) as e:
        trayseg.Simulation.resume(run / "checkpoint.bin")
    assert isinstance(e.value, ValueError)
    assert "error: " + str(e.value) + "\n" in r.stderr
    with pytest.raises(trayseg.CheckpointError, match="cannot open|no such|missing"):
        trayseg.Simulation.resume(tmp_path / "nothing.ckpt")


def test_guard_stop_has_the_cli_message_and_step(cli, tmp_path):
    r = cli(["run", STRIPES], out=tmp_path / "cli", overrides=SOFT)
    assert r.returncode == 1
    sim = trayseg.Simulation(STRIPES, set=SOFT, threads=2, progress=False)
    with pytest.raises(trayseg.SimulationError) as e:
        sim.advance_to(sim.duration)
    err = e.value
    assert isinstance(err, RuntimeError)
    assert "error: " + str(err) + "\n" in r.stderr
    assert err.status == "stopped" and err.step == 300 and f"at step {err.step} " in str(err)
    assert err.disc is not None and "overlaps disc" in err.what and "contacts too soft" in err.cause
    assert err.state.step == 300 and len(err.state) == sim.discs
    # Back at the last state that passed the guard, and usable: the same failure again.
    assert sim.step == err.back_at_step < err.step
    st = sim.state()
    assert st.step == sim.step and np.isfinite(st.x).all()
    with pytest.raises(trayseg.SimulationError) as again:
        sim.advance(1.0)
    assert str(again.value) == str(err)


def test_resume_of_the_cli_checkpoint_meets_the_cli_failure(cli, tmp_path):
    # trayseg run leaves the checkpoint of the last good state; resumed from Python, the same failure.
    r = cli(["run", STRIPES], out=tmp_path / "cli", overrides=SOFT)
    assert r.returncode == 1
    sim = trayseg.Simulation.resume(tmp_path / "cli" / "checkpoint.bin", progress=False)
    with pytest.raises(trayseg.SimulationError) as e:
        sim.advance_to(sim.duration)
    assert "error: " + str(e.value) + "\n" in r.stderr
