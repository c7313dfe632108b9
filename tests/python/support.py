"""Paths and helpers of the Python tests (run by ctest with Debian's /usr/bin/python3)."""

import os
import pathlib
import subprocess
import tempfile

SOURCE = pathlib.Path(os.environ.get("RAILFLEX_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("RAILFLEX_CLI", str(SOURCE / "build/release/railflex"))
RIGID = SOURCE / "cases/examples/rigid-irr1-300-model4.toml"
SLEEPER1 = SOURCE / "cases/paper/sleeper-300-model1.toml"
WHEELSET = SOURCE / "cases/wheelsets/crh380a.toml"
TRACK = SOURCE / "cases/tracks/zhai-ballasted-0.6.toml"


def cli(*args, check=True):
    """`railflex ARGS`: the completed process (text stdout and stderr)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"railflex {' '.join(map(str, args))} exited {p.returncode}:\n"
                             f"{p.stderr}")
    return p


def cli_error(*args):
    """The message of a failing `railflex ARGS` (its stderr without the "railflex: error: ")."""
    p = cli(*args, check=False)
    if p.returncode != 2:
        raise AssertionError(f"railflex {' '.join(map(str, args))}: exit {p.returncode}, not 2")
    return p.stderr.strip().removeprefix("railflex: error: ")


def scratch():
    return tempfile.TemporaryDirectory(prefix="railflex-pytest-")
