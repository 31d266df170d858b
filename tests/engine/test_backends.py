"""`auto` picks the engine by the size of the job, and the result says which one ran."""

from __future__ import annotations

import subprocess
import sys

import pytest

from rewardlab import train
from rewardlab.agents import runner
from rewardlab.errors import ConfigError


def test_a_small_job_runs_on_python() -> None:
    assert train("chapter", episodes=500, seed=0).backend == "python"


def test_a_large_job_runs_on_numba() -> None:
    episodes = runner.NUMBA_THRESHOLD_STEPS // 100 + 1
    assert train("chapter", episodes=episodes, seed=0).backend == "numba"


def test_an_unknown_backend_names_the_choices() -> None:
    with pytest.raises(ConfigError, match="auto, python, numba"):
        train("chapter", backend="gpu")


def test_compile_time_is_not_training_time() -> None:
    # A fresh process: its first numba run must not count loading the kernel.
    code = (
        "from rewardlab import train; from rewardlab.engine import warm_up_seconds;"
        "r = train('chapter', episodes=50, backend='numba');"
        "print(r.seconds, warm_up_seconds())"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    seconds, warm_up = (float(x) for x in out.stdout.split())
    assert seconds < warm_up
