"""rewardlab: a hands-on reinforcement-learning lab.

Importing the package registers the Gymnasium ids ``rewardlab/GridWorld-v0`` and
``rewardlab/LineWorld-v0``. The learners and planners load on first use, so that
``rewardlab --help`` and the worlds alone start quickly.
"""

import importlib as _importlib
import typing as _typing

from rewardlab.envs import (
    Action,
    DangerMode,
    GridWorld,
    LineAction,
    LineWorld,
    Rewards,
    Shaping,
    TabularMDP,
    load_map,
)
from rewardlab.envs.gym_adapter import register_envs
from rewardlab.errors import (
    ConfigError,
    ConvergenceError,
    LayoutError,
    MapNotFoundError,
    RewardLabError,
    RunFileError,
    StoreSchemaError,
)

if _typing.TYPE_CHECKING:
    from rewardlab.agents import TDConfig, TrainResult, train
    from rewardlab.agents.saving import load_run, save_run
    from rewardlab.planning import (
        PlanResult,
        policy_evaluation,
        policy_iteration,
        value_iteration,
    )

_LAZY = {
    "TDConfig": "rewardlab.agents",
    "TrainResult": "rewardlab.agents",
    "train": "rewardlab.agents",
    "load_run": "rewardlab.agents.saving",
    "save_run": "rewardlab.agents.saving",
    "PlanResult": "rewardlab.planning",
    "policy_evaluation": "rewardlab.planning",
    "policy_iteration": "rewardlab.planning",
    "value_iteration": "rewardlab.planning",
}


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

register_envs()
