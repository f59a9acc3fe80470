"""What the Python suite's files share (docs/python.md).

Run by ctest (`ctest -R python`) with PYTHONPATH=build/python, GRASPCELL_EXE
(the graspcell program of the same build), GRASPCELL_SOURCE_DIR and
GRASPCELL_VERSION set.
"""
import copy
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

import graspcell

SOURCE = Path(os.environ["GRASPCELL_SOURCE_DIR"])
EXE = os.environ["GRASPCELL_EXE"]
DEMO = SOURCE / "scenes" / "demo.yaml"


def without_timing(record):
    """A copy of a grasps.json record without its wall time."""
    record = copy.deepcopy(record)
    del record["timing"]["ms"]
    return record


@pytest.fixture(scope="session")
def cli_run(tmp_path_factory):
    """`graspcell run` on the demo scene: what the module must reproduce."""
    out = tmp_path_factory.mktemp("cli")
    subprocess.run([EXE, "run", str(DEMO), "--out", str(out)], check=True, stdout=subprocess.DEVNULL)
    return out


@pytest.fixture(scope="session")
def result():
    """graspcell.run on the demo scene, every stage."""
    return graspcell.run(graspcell.load_scene(DEMO))


@pytest.fixture(scope="session")
def result_plan():
    """graspcell.run on the demo scene up to the plan (an executed plan also holds the
    wrench_quality of the grasps it lifted)."""
    return graspcell.run(graspcell.load_scene(DEMO), last="plan")


def runs_without_the_gil(call):
    """Runs call() on a worker thread with a switch interval longer than it
    takes: the worker keeps the GIL until it releases it, so the main thread
    runs again before the worker is done only if call() runs without the GIL.
    Returns (whether the main thread ran meanwhile, what call() returned)."""
    done = []
    worker = threading.Thread(target=lambda: done.append(call()))
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        worker.start()
        ran_meanwhile = not done
        worker.join()
    finally:
        sys.setswitchinterval(interval)
    return ran_meanwhile, done[0]
