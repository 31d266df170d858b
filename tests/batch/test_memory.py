"""Memory grows with states × actions only: a 10⁶-state maze trains well within 1 GiB."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).parents[2] / "benchmarks" / "bench_memory.py"


@pytest.mark.slow
def test_a_million_state_maze_trains_within_one_gibibyte() -> None:
    done = subprocess.run(
        [sys.executable, str(BENCH), "1000"],
        capture_output=True,
        text=True,
        check=True,
        timeout=600,
    )
    line = done.stdout.strip().splitlines()[-1]
    assert line.startswith("maze 1000×1000: 1000000 states")
    peak_mib = float(line.rsplit("peak memory ", 1)[1].split()[0])
    assert peak_mib < 1024, line
