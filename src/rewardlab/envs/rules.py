"""The rules a world may have, and the checks on names handed to a world.

A *rule* changes how moves play out without changing the map: ``danger`` (what entering
danger does, :class:`~rewardlab.envs.rewards.DangerMode`) and ``slip`` (the chance a move
goes sideways). Grid worlds have both; the chapter's line has neither (its danger position
always lets the robot carry on). Every world also has a reward table and a time limit
(``max_steps``), which are settings, changed with ``replace``.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, Mapping
from typing import Any

from rewardlab.errors import ConfigError

RULES = ("danger", "slip")
"""Every rule any world has, in the order the lab lists them."""


def rule_changes(changes: Mapping[str, Any], own: Collection[str], where: str) -> dict[str, Any]:
    """The rule changes that are set (not ``None``), refusing any rule ``where`` lacks.

    Args:
        changes: rule name → new value; ``None`` means "keep it".
        own: the rules the world has.
        where: the world, as the error should name it (e.g. ``"the 1-D map 'line'"``).

    Raises:
        ConfigError: naming a change that is not a rule, or a set rule the world lacks.
    """
    for name, value in changes.items():
        if name not in RULES:
            raise ConfigError(f"{name} is not a rule; the rules are {', '.join(RULES)}", field=name)
        if value is not None and name not in own:
            raise ConfigError(f"{name} does not apply to {where}; leave it out", field=name)
    return {name: value for name, value in changes.items() if value is not None}


def refuse_unknown(given: Iterable[str], allowed: Collection[str], where: str) -> None:
    """Refuse the first name in ``given`` that is not one of ``allowed`` settings of ``where``.

    Raises:
        ConfigError: naming the setting and listing the ones ``where`` has.
    """
    unknown = sorted(set(given) - set(allowed))
    if unknown:
        raise ConfigError(
            f"{unknown[0]} does not apply to {where}; its settings are "
            f"{', '.join(sorted(allowed))}",
            field=unknown[0],
        )
