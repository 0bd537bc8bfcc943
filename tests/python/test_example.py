"""examples/stripes_order.py runs (its short default: a 20 x 10 cm tray, 2 s) and writes its PNG and CSV."""
import csv
import os
import subprocess
import sys

import numpy as np

from conftest import BUILD, REPO


def test_stripes_order_example_writes_its_plot(tmp_path):
    out = tmp_path / "order.png"
    r = subprocess.run([sys.executable, str(REPO / "examples" / "stripes_order.py"), "--out", str(out),
                        "--threads", "2"],
                       capture_output=True, text=True, timeout=600, env=dict(os.environ, TRAYSEG_BUILD=str(BUILD)))
    assert r.returncode == 0, r.stderr
    import matplotlib.image
    img = matplotlib.image.imread(out)  # 12 x 4 in at 100 dpi
    assert img.shape[:2] == (400, 1200)
    assert img[:, :, :3].std() > 0.05  # not a blank canvas
    rows = list(csv.DictReader(open(out.with_suffix(".csv"))))
    t = np.array([float(x["time"]) for x in rows])
    order = np.array([float(x["order"]) for x in rows])
    # A sample every 2 drive periods (1/6 s at 12 Hz) from 0 to 2 s, on the step grid of dt = 2.5e-5 s.
    assert len(rows) == 13 and t[0] == 0 and abs(t[-1] - 2.0) < 1e-9
    assert np.allclose(np.diff(t), 1 / 6, atol=2.5e-5)
    # The mixed start is far from segregated; the big discs begin to gather within the 2 s
    # (seed 3: 0.14 at t = 0, 0.36 at t = 2 s).
    assert np.isfinite(order).all() and (order <= 1).all()
    assert order[0] < 0.2 and order[-1] > order[0] + 0.1
