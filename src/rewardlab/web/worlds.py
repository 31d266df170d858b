"""Turn request bodies into rewardlab worlds (their tables: :mod:`rewardlab.envs.tables`)."""

from __future__ import annotations

from typing import Any

from rewardlab.envs import GridWorld, Rewards, World, load_map
from rewardlab.envs.layout import parse_layout
from rewardlab.envs.maps import map_names, map_summary
from rewardlab.errors import ConfigError, LayoutError
from rewardlab.limits import WEB_MAX_SIDE, WEB_MIN_SIDE
from rewardlab.web.schemas import CompileIn, DesignIn, WorldIn


def builtin(name: str) -> World:
    """A built-in map by name only: the web lab never opens files named by a request."""
    if name not in map_names():
        raise ConfigError(
            f"no built-in map named {name!r}; choose one of {', '.join(map_names())}",
            field="map",
        )
    return load_map(name)


def designed(spec: WorldIn | CompileIn | DesignIn, name: str = "custom") -> GridWorld:
    """A world from a request's designed map text and rules, held to the web lab's sides."""
    assert spec.text is not None, "only called for a request that carries map text"
    try:
        layout = parse_layout(spec.text, min_side=WEB_MIN_SIDE, max_side=WEB_MAX_SIDE)
    except LayoutError as error:
        raise LayoutError(str(error), field="text") from None
    table = Rewards(**spec.rewards.model_dump()) if spec.rewards is not None else Rewards()
    rules: dict[str, Any] = {"danger": spec.danger, "slip": spec.slip, "max_steps": spec.max_steps}
    return GridWorld(
        layout=layout,
        rewards=table,
        name=name,
        **{key: value for key, value in rules.items() if value is not None},
    )


def world_from(spec: WorldIn) -> World:
    """The world a solve or train request asks for."""
    if spec.text is not None:
        return designed(spec, "design")
    world = builtin(spec.map).with_rules(danger=spec.danger, slip=spec.slip)
    rewards = Rewards(**spec.rewards.model_dump()) if spec.rewards is not None else None
    return world.replace(rewards=rewards, max_steps=spec.max_steps)


def compiled(spec: CompileIn) -> GridWorld:
    return designed(spec, spec.name)


def listing() -> dict[str, Any]:
    names = map_names()
    maps = []
    for name in names:
        n_rows, n_cols = load_map(name).shape
        maps.append(
            {"name": name, "summary": map_summary(name), "n_rows": n_rows, "n_cols": n_cols}
        )
    return {"names": names, "maps": maps}
