"""The public surface (docs/architecture.md, "Public surface"), and nothing that merely leaks."""

from __future__ import annotations

import subprocess
import sys

import pytest

import rewardlab

PUBLIC_NAMES = {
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
    assert set(rewardlab.__all__) >= PUBLIC_NAMES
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
        "engine",
        "limits",
        "batch",
        "notebook",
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


def run_python(probe: str) -> list[str]:
    """The lines ``probe`` prints in a fresh interpreter (so nothing is imported yet)."""
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=False, timeout=120
    )
    assert done.returncode == 0, done.stderr
    return done.stdout.strip().splitlines()


OUR_IDS = "['rewardlab/GridWorld-v0', 'rewardlab/LineWorld-v0']"
PRINT_OUR_IDS = "print(sorted(k for k in gym.registry if k.startswith('rewardlab/')))\n"


def test_importing_registers_the_gymnasium_ids() -> None:
    assert run_python("import gymnasium as gym, rewardlab\n" + PRINT_OUR_IDS) == [OUR_IDS]


def test_importing_rewardlab_imports_neither_numpy_nor_gymnasium() -> None:
    probe = (
        "import sys, rewardlab\n"
        "print([m for m in ('numpy', 'gymnasium', 'numba', 'rewardlab.envs') if m in sys.modules])"
    )
    assert run_python(probe) == ["[]"]


def test_ids_registered_when_gymnasium_is_imported_after_rewardlab() -> None:
    probe = (
        "import sys, rewardlab\n"
        "import gymnasium as gym\n"
        + PRINT_OUR_IDS
        + "env = gym.make('rewardlab/GridWorld-v0', map='chapter')\n"
        "state, info = env.reset(seed=0)\n"
        "print(type(env.unwrapped).__name__, state)\n"
        "print(type(gym.make('rewardlab/LineWorld-v0').unwrapped).__name__)\n"
        # The hook leaves no trace: off the meta path, Gymnasium's own loader on the module.
        "print([type(f).__name__ for f in sys.meta_path if 'rewardlab' in type(f).__module__])\n"
        "print(type(gym.__loader__).__module__, type(gym.__spec__.loader).__module__)"
    )
    lines = run_python(probe)
    assert lines[0] == OUR_IDS
    assert lines[1] == "GridWorldEnv 0"
    assert lines[2] == "LineWorldEnv"
    assert lines[3] == "[]"
    assert "rewardlab" not in lines[4]


def test_ids_registered_when_a_gymnasium_submodule_is_imported_first() -> None:
    probe = "import rewardlab\nfrom gymnasium import spaces\nimport gymnasium as gym\n"
    assert run_python(probe + PRINT_OUR_IDS) == [OUR_IDS]


def test_ids_registered_when_gymnasium_was_imported_first() -> None:
    probe = (
        "import gymnasium as gym\nimport rewardlab\n"
        + PRINT_OUR_IDS
        + "print(type(gym.make('rewardlab/GridWorld-v0').unwrapped).__name__)"
    )
    assert run_python(probe) == [OUR_IDS, "GridWorldEnv"]


def test_registering_again_is_harmless() -> None:
    probe = (
        "import rewardlab\nfrom rewardlab.envs.gym_adapter import register_envs\n"
        "import gymnasium as gym\nregister_envs(); rewardlab.register_envs()\n" + PRINT_OUR_IDS
    )
    assert run_python(probe) == [OUR_IDS]


def test_every_public_name_resolves_lazily_in_a_fresh_process() -> None:
    probe = (
        "import rewardlab\n"
        "missing = [n for n in rewardlab.__all__ if getattr(rewardlab, n, None) is None]\n"
        "print(missing)\n"
        "print(rewardlab.GridWorld.__name__, rewardlab.train.__module__)\n"
        "from rewardlab import load_map, value_iteration, ConfigError\n"
        "print(value_iteration(load_map('chapter'), gamma=0.9).policy_list()[0])\n"
        "print(issubclass(ConfigError, rewardlab.RewardLabError))"
    )
    lines = run_python(probe)
    assert lines[0] == "[]"
    assert lines[1] == "GridWorld rewardlab.agents.training"
    assert lines[2] in {str(int(a)) for a in rewardlab.Action}
    assert lines[3] == "True"


def test_dir_lists_every_public_name_before_any_is_loaded() -> None:
    probe = "import rewardlab\nprint(sorted(set(rewardlab.__all__) - set(dir(rewardlab))))"
    assert run_python(probe) == ["[]"]
    assert set(rewardlab.__all__) <= set(dir(rewardlab))


def test_an_unknown_name_is_an_attribute_error() -> None:
    with pytest.raises(AttributeError, match="has no attribute 'no_such_name'"):
        _ = rewardlab.no_such_name


def test_train_is_the_function_whatever_was_imported_first() -> None:
    # The learners load lazily; a submodule named like the function would shadow it as
    # soon as anything imported the submodule first (the web router then called a module).
    probe = (
        "import rewardlab.agents.training, rewardlab.agents.runner, rewardlab\n"
        "from rewardlab.agents import train\n"
        "print(callable(rewardlab.train), callable(train), train is rewardlab.train)"
    )
    assert run_python(probe) == ["True True True"]


def test_whole_numbers_are_checked_in_one_place() -> None:
    # checks.whole is the one check of a whole-number setting; inline copies drifted apart.
    import re
    from pathlib import Path

    inline = re.compile(r"isinstance\((\w+), bool\) or not isinstance\(\1, int( \| np\.integer)?\)")
    src = Path(rewardlab.__file__).parent
    copies = [
        str(path.relative_to(src))
        for path in sorted(src.rglob("*.py"))
        if path.name != "checks.py" and inline.search(path.read_text(encoding="utf-8"))
    ]
    assert copies == []
