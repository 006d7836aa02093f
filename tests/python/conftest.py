# Shared fixtures of the Python tests (ctest python_*, tests/python/CMakeLists.txt): the built
# command line, the source tree, and a simulated trace of the paper's scenario.
import os
import pathlib
import subprocess
import threading

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("RKSE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
RKSE_CLI = pathlib.Path(os.environ.get("RKSE_CLI", SOURCE_DIR / "build" / "bin" / "rkse"))
PAPER = SOURCE_DIR / "scenarios" / "paper.toml"


def cli(*args, check=True):
    """Runs the rkse command line; returns the CompletedProcess (text)."""
    return subprocess.run([str(RKSE_CLI), *map(str, args)], capture_output=True, text=True, check=check)


def cli_error(*args):
    """The one-line message of a command that must fail with exit code 2, without 'rkse: error: '."""
    p = cli(*args, check=False)
    assert p.returncode == 2, (p.returncode, p.stderr)
    line = p.stderr.strip()
    assert line.startswith("rkse: error: ") and "\n" not in line, line
    return line[len("rkse: error: "):]


def ticks_while(call, repeat):
    """How often a Python loop goes round while another thread makes `call()` `repeat` times:
    thousands when the call releases the GIL, a handful when it holds it."""
    done = threading.Event()
    ticks = 0

    def work():
        for _ in range(repeat):
            call()
        done.set()

    th = threading.Thread(target=work)
    th.start()
    while not done.is_set():
        ticks += 1
    th.join()
    return ticks


@pytest.fixture(scope="session")
def paper_trace():
    import rkse
    return rkse.simulate(PAPER)
