"""The chapter's one-dimensional robot (8.10, 8.11, 8.13): positions 0…n−1 on a line.

Actions are numbered as in the chapter's code, ``0=LEFT, 1=RIGHT``. Reaching the goal
pays ``goal`` and ends the episode; every other move pays ``step`` (bumping into an end
of the line pays ``wall``, which is the chapter's −1 by default); an optional danger
position pays ``danger`` and the robot carries on, as in 8.10.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from rewardlab.checks import whole
from rewardlab.envs.actions import LineAction
from rewardlab.envs.mdp import Event, TabularMDP
from rewardlab.envs.rewards import Rewards
from rewardlab.errors import ConfigError


def _chapter_rewards() -> Rewards:
    return Rewards(wall=-1.0)


@dataclass(frozen=True, kw_only=True)
class LineWorld:
    """A robot on a line of ``n_states`` positions, starting at ``start``."""

    n_states: int = 5
    goal: int = 4
    danger: int | None = None
    start: int = 0
    rewards: Rewards = field(default_factory=_chapter_rewards)
    max_steps: int = 100
    name: str = "line"

    def __post_init__(self) -> None:
        if isinstance(self.rewards, dict):
            object.__setattr__(self, "rewards", Rewards.from_dict(self.rewards))
        if not isinstance(self.rewards, Rewards):
            raise ConfigError(
                f"rewards must be a reward table, got {self.rewards!r}", field="rewards"
            )
        whole(self.n_states, "n_states", 2, 10_000)
        for name in ("goal", "start") + (("danger",) if self.danger is not None else ()):
            whole(getattr(self, name), name, 0, self.n_states - 1)
        if self.start == self.goal:
            raise ConfigError("start and goal must be different positions", field="start")
        if self.danger in (self.goal, self.start):
            raise ConfigError("danger must not be the start or the goal", field="danger")
        whole(self.max_steps, "max_steps", 1)

    def replace(self, **changes: Any) -> LineWorld:
        """A copy with some settings changed (``None`` values keep the current setting)."""
        return dataclasses.replace(self, **{k: v for k, v in changes.items() if v is not None})

    @property
    def shape(self) -> tuple[int, int]:
        return (1, self.n_states)

    @property
    def n_actions(self) -> int:
        return len(LineAction)

    @property
    def start_state(self) -> int:
        return self.start

    def mdp(self) -> TabularMDP:
        """The line as a :class:`TabularMDP` (built once, then cached)."""
        return self._mdp

    def render(self, state: int | None = None) -> str:
        """The line as text with emoji, the robot at ``state`` (the start by default)."""
        from rewardlab.envs.render import draw_line

        return draw_line(self, robot=self.start if state is None else state)

    @cached_property
    def _mdp(self) -> TabularMDP:
        n = self.n_states
        shape = (n, 2, 1)
        next_state = np.zeros(shape, dtype=np.int64)
        reward = np.zeros(shape)
        terminated = np.zeros(shape, dtype=bool)
        event = np.full(shape, Event.STAY, dtype=np.int8)
        terminal = np.zeros(n, dtype=bool)
        terminal[self.goal] = True
        for state in range(n):
            if state == self.goal:
                next_state[state] = state
                terminated[state] = True
                continue
            for action, delta in ((LineAction.LEFT, -1), (LineAction.RIGHT, 1)):
                target = state + delta
                if not 0 <= target < n:
                    outcome = (state, self.rewards.wall, False, Event.WALL)
                elif target == self.goal:
                    outcome = (target, self.rewards.goal, True, Event.GOAL)
                elif target == self.danger:
                    outcome = (target, self.rewards.danger, False, Event.DANGER)
                else:
                    outcome = (target, self.rewards.step, False, Event.MOVE)
                s2, r, ended, what = outcome
                next_state[state, action, 0] = s2
                reward[state, action, 0] = r
                terminated[state, action, 0] = ended
                event[state, action, 0] = what
        start = np.zeros(n)
        start[self.start] = 1.0
        return TabularMDP(
            next_state=next_state,
            prob=np.ones(shape),
            reward=reward,
            terminated=terminated,
            start=start,
            event=event,
            slipped=np.zeros(shape, dtype=bool),
            terminal=terminal,
            shape=self.shape,
            action_names=("left", "right"),
            max_steps=self.max_steps,
            name=self.name,
        )
