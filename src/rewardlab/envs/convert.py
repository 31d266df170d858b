"""Turn whatever a user hands us (a world, a map name, a Gymnasium env) into a TabularMDP."""

from __future__ import annotations

from typing import Any

import numpy as np

from rewardlab.envs.mdp import TabularMDP, mdp_from_transitions
from rewardlab.errors import ConfigError


def has_model(env: Any) -> bool:
    """Whether ``env`` is or carries a known model (a ``TabularMDP``, one of our worlds or
    envs, or a toy-text ``P`` table)."""
    if isinstance(env, TabularMDP):
        return True
    unwrapped = getattr(env, "unwrapped", env)
    return hasattr(unwrapped, "mdp") or hasattr(unwrapped, "P")


def as_mdp(model: Any) -> TabularMDP:
    """The :class:`TabularMDP` behind ``model``.

    Args:
        model: a ``TabularMDP``; a rewardlab world (anything with ``.mdp()``); a map name
            or path; a rewardlab Gymnasium env; or a Gymnasium toy-text env with a ``P``
            table (FrozenLake, CliffWalking, Taxi).

    Raises:
        ConfigError: when ``model`` has no known model (use a learner's ``env.step`` loop).
    """
    if isinstance(model, TabularMDP):
        return model
    if isinstance(model, str):
        from rewardlab.envs.maps import load_map

        return load_map(model).mdp()
    if callable(getattr(model, "mdp", None)):
        mdp: TabularMDP = model.mdp()
        return mdp
    unwrapped = getattr(model, "unwrapped", None)
    inner = getattr(unwrapped, "mdp", None)
    if isinstance(inner, TabularMDP):
        return inner
    if unwrapped is not None and hasattr(unwrapped, "P"):
        return _from_toy_text(model, unwrapped)
    raise ConfigError(
        f"{type(model).__name__} has no known model: pass a TabularMDP, a map name, a "
        "rewardlab world, or a Gymnasium env with a P table (FrozenLake, CliffWalking, Taxi)"
    )


TOY_TEXT_ACTIONS = {
    "FrozenLakeEnv": ("left", "down", "right", "up"),
    "CliffWalkingEnv": ("up", "right", "down", "left"),
    "TaxiEnv": ("south", "north", "east", "west", "pickup", "dropoff"),
}
"""Gymnasium's own action numbering for its toy-text envs, so we can name and draw them."""


def _from_toy_text(env: Any, unwrapped: Any) -> TabularMDP:
    start = getattr(unwrapped, "initial_state_distrib", None)
    shape: tuple[int, int] | None = None
    if hasattr(unwrapped, "nrow") and hasattr(unwrapped, "ncol"):
        shape = (int(unwrapped.nrow), int(unwrapped.ncol))
    elif isinstance(getattr(unwrapped, "shape", None), tuple) and len(unwrapped.shape) == 2:
        shape = (int(unwrapped.shape[0]), int(unwrapped.shape[1]))
    spec = getattr(env, "spec", None)
    name = spec.id if spec is not None else type(unwrapped).__name__
    max_steps = spec.max_episode_steps if spec is not None else None
    return mdp_from_transitions(
        unwrapped.P,
        start=None if start is None else np.asarray(start, dtype=np.float64),
        name=name,
        action_names=TOY_TEXT_ACTIONS.get(type(unwrapped).__name__, ()),
        shape=shape,
        max_steps=max_steps,
    )
