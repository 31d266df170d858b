"""rewardlab: a hands-on reinforcement-learning lab.

Importing the package registers the Gymnasium ids ``rewardlab/GridWorld-v0`` and
``rewardlab/LineWorld-v0``: at once if Gymnasium is already imported, otherwise the moment
it is (see :mod:`rewardlab._gym_hook`). Nothing heavy is imported here: the worlds,
learners and planners load on first use (PEP 562), so that ``import rewardlab`` and
``rewardlab --help`` start quickly, without NumPy or Gymnasium.
"""

import importlib as _importlib
import typing as _typing

from rewardlab import _gym_hook

if _typing.TYPE_CHECKING:
    from rewardlab._gym_hook import register_envs as register_envs
    from rewardlab.agents import TDConfig, TrainResult, train
    from rewardlab.agents.saving import load_run, save_run
    from rewardlab.envs import (
        Action,
        DangerMode,
        Ending,
        GridWorld,
        LineAction,
        LineWorld,
        Rewards,
        Shaping,
        TabularMDP,
        load_map,
    )
    from rewardlab.errors import (
        ConfigError,
        ConvergenceError,
        LayoutError,
        MapNotFoundError,
        RewardLabError,
        RunFileError,
        StoreSchemaError,
    )
    from rewardlab.planning import (
        PlanResult,
        policy_evaluation,
        policy_iteration,
        value_iteration,
    )

_SOURCES = {
    "rewardlab.envs": (
        "Action",
        "DangerMode",
        "Ending",
        "GridWorld",
        "LineAction",
        "LineWorld",
        "Rewards",
        "Shaping",
        "TabularMDP",
        "load_map",
    ),
    "rewardlab.errors": (
        "ConfigError",
        "ConvergenceError",
        "LayoutError",
        "MapNotFoundError",
        "RewardLabError",
        "RunFileError",
        "StoreSchemaError",
    ),
    "rewardlab.agents": ("TDConfig", "TrainResult", "train"),
    "rewardlab.agents.saving": ("load_run", "save_run"),
    "rewardlab.planning": (
        "PlanResult",
        "policy_evaluation",
        "policy_iteration",
        "value_iteration",
    ),
    "rewardlab._gym_hook": ("register_envs",),
}
_LAZY = {name: module for module, names in _SOURCES.items() for name in names}
"""Where each public name lives; imported on first access and then kept here."""


def __getattr__(name: str) -> _typing.Any:
    if name in _LAZY:
        value = getattr(_importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'rewardlab' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


__version__ = "0.1.0"

__all__ = [
    "Action",
    "ConfigError",
    "ConvergenceError",
    "DangerMode",
    "Ending",
    "GridWorld",
    "LayoutError",
    "LineAction",
    "LineWorld",
    "MapNotFoundError",
    "PlanResult",
    "RewardLabError",
    "Rewards",
    "RunFileError",
    "Shaping",
    "StoreSchemaError",
    "TDConfig",
    "TabularMDP",
    "TrainResult",
    "__version__",
    "load_map",
    "load_run",
    "policy_evaluation",
    "policy_iteration",
    "save_run",
    "train",
    "value_iteration",
]

_gym_hook.install()
