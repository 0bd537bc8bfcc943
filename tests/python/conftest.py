"""Shared set-up of the Python tests (issue 22).

The module is imported from the build tree: TRAYSEG_BUILD (default: the
repository's build/) holds build/app/python/trayseg.*.so and build/trayseg,
the command line the tests compare against. Run with Debian's interpreter:

    /usr/bin/python3 -m pytest tests/python
"""
import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("TRAYSEG_BUILD", REPO / "build")).resolve()
sys.path.insert(0, str(BUILD / "app" / "python"))

try:
    import trayseg  # noqa: F401
except ImportError as e:  # pragma: no cover - a set-up error, not a test result
    raise ImportError(f"cannot import trayseg from {BUILD / 'app' / 'python'} ({e}); build it with "
                      "cmake --build build (option TRAYSEG_PYTHON, needs pybind11-dev and python3-dev) or set "
                      "TRAYSEG_BUILD") from e

BINARY = BUILD / "trayseg"
STRIPES = REPO / "scenarios" / "stripes.toml"

# A small stripes scene: 100 discs, 1 s at dt = 2.5e-5 s, a dump frame every 0.25 s.
SMALL = ["species.big.count=30", "species.small.count=70", "run.dt=2.5e-5", "run.dump_interval=0.25",
         "run.duration=1"]


def run_cli(args, out=None, overrides=(), threads=1, video=False, timeout=300):
    """Runs build/trayseg ARGS [--out OUT] [--no-progress --threads N --no-video] --set ...

    and returns the CompletedProcess (text); the bracketed flags for run and resume."""
    cmd = [str(BINARY)] + [str(a) for a in args]
    if out is not None:
        cmd += ["--out", str(out)]
    if args[0] in ("run", "resume"):
        cmd += ["--no-progress", "--threads", str(threads)]
        if not video:
            cmd.append("--no-video")
    for o in overrides:
        cmd += ["--set", o]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def error_line(stderr):
    """The text after "error: " of the CLI's first error line."""
    for line in stderr.splitlines():
        if line.startswith("error: "):
            return line[len("error: "):]
    raise AssertionError(f"no error line in: {stderr!r}")


@pytest.fixture
def cli():
    if not BINARY.exists():
        pytest.fail(f"{BINARY} is missing: build the command line first")
    return run_cli
