"""Worlds: map layouts, the grid and line worlds, the TabularMDP, Gymnasium adapters."""

from rewardlab.envs.actions import Action, LineAction
from rewardlab.envs.convert import as_mdp, has_model
from rewardlab.envs.gridworld import GridWorld
from rewardlab.envs.layout import Layout, parse_layout
from rewardlab.envs.lineworld import LineWorld
from rewardlab.envs.maps import (
    BUILTIN_MAPS,
    World,
    load_map,
    map_names,
    map_summary,
    world_from_spec,
)
from rewardlab.envs.mdp import Ending, Event, TabularMDP, mdp_from_transitions
from rewardlab.envs.rewards import DangerMode, Rewards, Shaping

__all__ = [
    "BUILTIN_MAPS",
    "Action",
    "DangerMode",
    "Ending",
    "Event",
    "GridWorld",
    "Layout",
    "LineAction",
    "LineWorld",
    "Rewards",
    "Shaping",
    "TabularMDP",
    "World",
    "as_mdp",
    "has_model",
    "load_map",
    "map_names",
    "map_summary",
    "mdp_from_transitions",
    "parse_layout",
    "world_from_spec",
]
