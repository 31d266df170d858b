"""rewardlab: a hands-on reinforcement-learning lab.

Importing the package registers the Gymnasium ids ``rewardlab/GridWorld-v0`` and
``rewardlab/LineWorld-v0``.
"""

from rewardlab.agents import TDConfig, TrainResult, train
from rewardlab.agents.saving import load_run, save_run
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
)
from rewardlab.planning import PlanResult, policy_evaluation, policy_iteration, value_iteration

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
