"""A world as plain JSON tables: what the page and the notebook widgets draw and step.

The JavaScript views (``web/static/js``) read these; so the page steps its robot without
a round trip per move, and a widget draws the same grid as the page.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rewardlab.envs.maps import BUILTIN_MAPS, LINE_MAPS, World, map_summary
from rewardlab.envs.mdp import Event

__all__ = ["tables"]

_EVENT_LABELS = [event.label for event in sorted(Event)]


def _summary(world: World) -> str:
    if world.name in BUILTIN_MAPS or world.name in LINE_MAPS:
        return map_summary(world.name)
    return "Your own design."


def tables(world: World) -> dict[str, Any]:
    """Everything the page and the widgets need to draw ``world`` and step its robot."""
    mdp = world.mdp()
    n_rows, n_cols = world.shape
    events = mdp.event if mdp.event is not None else np.full(mdp.next_state.shape, Event.MOVE)
    slipped = mdp.slipped if mdp.slipped is not None else np.zeros(mdp.next_state.shape, bool)
    rules = world.rules()
    no_states = np.zeros(mdp.n_states, dtype=bool)
    return {
        "name": world.name,
        "summary": _summary(world),
        "rows": list(world.rows()),
        "n_rows": n_rows,
        "n_cols": n_cols,
        "start": mdp.start_state,
        "rewards": world.rewards.as_dict(),
        # A world without a rule (the line) reports no danger mode and never slips.
        "danger": rules.get("danger"),
        "slip": rules.get("slip", 0.0),
        "max_steps": world.max_steps,
        "action_names": list(mdp.action_names),
        "arrows": list(world.arrows),
        "next_state": mdp.next_state.tolist(),
        "prob": mdp.prob.tolist(),
        "reward": mdp.reward.tolist(),
        "terminated": mdp.terminated.tolist(),
        "event": [
            [[_EVENT_LABELS[code] for code in outcomes] for outcomes in row] for row in events
        ],
        "slipped": slipped.tolist(),
        "terminal": (mdp.terminal if mdp.terminal is not None else no_states).tolist(),
        "blocked": (mdp.blocked if mdp.blocked is not None else no_states).tolist(),
    }
