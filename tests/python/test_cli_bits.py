"""A run driven from Python gives the bytes of `trayseg run`: the dump, the video frame, the measures."""
import numpy as np
import pytest

import trayseg
from conftest import STRIPES

# 320 discs, a dump frame every 0.25 s; Box2D picks its own dt (1e-3 s at this density).
SCENE = ["species.big.count=100", "species.small.count=220", "run.dt=2.5e-5", "run.dump_interval=0.25",
         "run.seed=3"]


@pytest.mark.parametrize("backend, duration", [("reference", 1.0), ("box2d", 4.0)])
def test_dump_equals_the_cli_dump(cli, tmp_path, backend, duration):
    items = SCENE + [f"run.backend={backend}", f"run.duration={duration}"]
    r = cli(["run", STRIPES], out=tmp_path / "cli", overrides=items, threads=1)
    assert r.returncode == 0, r.stderr
    expected = (tmp_path / "cli" / "dump.lammpstrj").read_bytes()
    assert expected.count(b"ITEM: TIMESTEP") == round(duration / 0.25) + 1
    # In one call, on two threads.
    sim = trayseg.Simulation(STRIPES, set=items, threads=2, progress=False)
    sim.record_dump(tmp_path / "one.lammpstrj")
    sim.advance_to(sim.duration)
    assert (tmp_path / "one.lammpstrj").read_bytes() == expected
    # In pieces that do not fall on the dump's grid.
    sim = trayseg.Simulation(STRIPES, set=items, threads=1, progress=False)
    sim.record_dump(tmp_path / "pieces.lammpstrj")
    while sim.time < sim.duration - 0.3:
        sim.advance(0.3)
    sim.advance_to(sim.duration)
    assert (tmp_path / "pieces.lammpstrj").read_bytes() == expected


def test_render_equals_the_cli_snapshot(cli, tmp_path):
    import matplotlib.image
    items = SCENE + ["run.duration=0.5", "video.snapshots=[0.5]", "video.pixels_per_cm=12"]
    r = cli(["run", STRIPES], out=tmp_path / "cli", overrides=items, video=True)
    assert r.returncode == 0, r.stderr
    png = matplotlib.image.imread(tmp_path / "cli" / "snapshot_0.5s.png")  # float32 RGB in [0, 1]
    sim = trayseg.Simulation(STRIPES, set=items, progress=False)
    sim.advance_to(0.5)
    img = sim.render()
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert img.shape == png.shape[:2] + (3,)
    assert np.array_equal(img, np.round(png[:, :, :3] * 255).astype(np.uint8))
    # Other options make another frame of the same state.
    assert sim.render(color="speed").shape == img.shape
    assert not np.array_equal(sim.render(color="speed"), img)
    assert sim.render(pixels_per_cm=30).shape[1] > 1200 > img.shape[1]  # 40 cm at 30 px/cm, and margins


def test_analyze_equals_trayseg_analyze(cli, tmp_path):
    items = SCENE + ["run.duration=0.5"]
    assert cli(["run", STRIPES], out=tmp_path / "cli", overrides=items).returncode == 0
    r = cli(["analyze", tmp_path / "cli"])
    assert r.returncode == 0, r.stderr
    lines = (tmp_path / "cli" / "analysis.csv").read_text().splitlines()
    header, last = lines[0].split(","), lines[-1].split(",")
    row = dict(zip(header, last))
    sim = trayseg.Simulation(STRIPES, set=items, progress=False)
    sim.advance_to(0.5)
    a = trayseg.analyze(sim.state(), sim.model)
    assert a["step"] == int(row["step"]) == 20000
    pairs = {"order": "order", "like": "like", "like_shuffled": "like_shuffled", "m_star": "m_star",
             "wavelength": "wavelength", "Sx_peak": "Sx_peak", "my_star": "my_star", "Sy_peak": "Sy_peak",
             "psi6_global": "psi6_global", "psi6_local": "psi6_local", "psi6_neighbours": "psi6_neighbours",
             "first_peak_r": "g_peak1_r", "first_peak_height": "g_peak1", "kT_big": "kT_big",
             "kT_small": "kT_small"}
    for mine, theirs in pairs.items():
        assert a[mine] == pytest.approx(float(row[theirs]), rel=1e-8), mine  # the CSV has 9 digits
    assert a["orientation"] == row["orientation"] and a["phase"] == row["structure"]
    assert a["Sx"][int(a["m_star"]) - 1] == pytest.approx(a["Sx_peak"])  # m_star: a float, NaN without big discs
    assert a["kx"][0] == pytest.approx(2 * np.pi / sim.model.Lx)
    # A dict of arrays with the model gives the same numbers.
    b = trayseg.analyze(sim.state().to_dict(), sim.model)
    assert b["order"] == a["order"] and np.array_equal(b["g"], a["g"])
    with pytest.raises(TypeError, match="needs the model"):
        trayseg.analyze(sim.state().to_dict())
