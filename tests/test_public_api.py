"""The public surface DESIGN.md promises, and nothing that merely leaks."""

from __future__ import annotations

import subprocess
import sys

import rewardlab

DESIGN_NAMES = {
    "GridWorld",
    "LineWorld",
    "Rewards",
    "load_map",
    "value_iteration",
    "train",
    "TrainResult",
    "save_run",
    "load_run",
}


def test_all_lists_the_design_names_and_each_resolves() -> None:
    assert set(rewardlab.__all__) >= DESIGN_NAMES
    for name in rewardlab.__all__:
        assert getattr(rewardlab, name) is not None
    public = {n for n in vars(rewardlab) if not n.startswith("_")}
    modules = {
        "agents",
        "envs",
        "errors",
        "planning",
        "lessons",
        "fast",
        "cli",
        "plots",
        "web",
        "store",
        "checks",
        "jsonable",
    }
    assert public - modules - {"register_envs"} <= set(rewardlab.__all__)


def test_every_error_is_a_rewardlab_error() -> None:
    for name in (
        "LayoutError",
        "MapNotFoundError",
        "ConfigError",
        "ConvergenceError",
        "RunFileError",
        "StoreSchemaError",
    ):
        assert issubclass(getattr(rewardlab, name), rewardlab.RewardLabError)


def test_importing_registers_the_gymnasium_ids() -> None:
    probe = (
        "import gymnasium as gym, rewardlab\n"
        "print(sorted(k for k in gym.registry if k.startswith('rewardlab/')))"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "['rewardlab/GridWorld-v0', 'rewardlab/LineWorld-v0']"
