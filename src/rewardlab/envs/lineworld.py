"""The chapter's one-dimensional robot (8.10, 8.11, 8.13): positions 0…n−1 on a line.

Actions are numbered as in the chapter's code, ``0=LEFT, 1=RIGHT``. Reaching the goal
pays ``goal`` and ends the episode; every other move pays ``step`` (bumping into an end
of the line pays ``wall``, which is the chapter's −1 by default); an optional danger
position pays ``danger`` and the robot carries on, as in 8.10.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, ClassVar, Self

import numpy as np

from rewardlab.checks import whole
from rewardlab.envs.actions import LineAction
from rewardlab.envs.display import world_html, world_repr
from rewardlab.envs.layout import DANGER, EMPTY, GOAL, START
from rewardlab.envs.mdp import Event, TabularMDP
from rewardlab.envs.render import draw_line
from rewardlab.envs.rewards import Rewards
from rewardlab.envs.rules import refuse_unknown, rule_changes
from rewardlab.errors import ConfigError
from rewardlab.limits import DEFAULT_MAX_STEPS


def _chapter_rewards() -> Rewards:
    return Rewards(wall=-1.0)


@dataclass(frozen=True, kw_only=True)
class LineWorld:
    """A robot on a line of ``n_states`` positions, starting at ``start``.

    It answers the :class:`~rewardlab.envs.maps.World` protocol as a map of one row; it
    has none of the :data:`~rewardlab.envs.rules.RULES`.
    """

    KIND: ClassVar[str] = "line"
    """What :meth:`spec` records, so that :func:`~rewardlab.envs.maps.world_from_spec` finds it."""

    n_states: int = 5
    goal: int = 4
    danger: int | None = None
    start: int = 0
    rewards: Rewards = field(default_factory=_chapter_rewards)
    max_steps: int = DEFAULT_MAX_STEPS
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

    @classmethod
    def from_spec(cls, spec: Mapping[str, Any]) -> LineWorld:
        """The world :meth:`spec` described.

        Raises:
            ConfigError: a key that is no setting of the line world.
        """
        settings = {key: value for key, value in spec.items() if key != "kind"}
        refuse_unknown(settings, cls.__dataclass_fields__, "the line world")
        return cls(**settings)

    def replace(self, **changes: Any) -> Self:
        """A copy with some settings changed (``None`` values keep the current setting)."""
        return dataclasses.replace(self, **{k: v for k, v in changes.items() if v is not None})

    def rules(self) -> dict[str, Any]:
        """The rules of this world: none (danger here always lets the robot carry on)."""
        return {}

    def with_rules(self, **rules: Any) -> Self:
        """This world, refusing by name any rule that is set, since the line has none."""
        return self.replace(**rule_changes(rules, (), f"the 1-D map {self.name!r}"))

    def spec(self) -> dict[str, Any]:
        """Plain JSON that :meth:`from_spec` rebuilds this world from (run files keep it)."""
        return {
            "kind": self.KIND,
            "name": self.name,
            "n_states": self.n_states,
            "goal": self.goal,
            "danger": self.danger,
            "start": self.start,
            "rewards": self.rewards.as_dict(),
            "max_steps": self.max_steps,
        }

    @property
    def shape(self) -> tuple[int, int]:
        return (1, self.n_states)

    @property
    def n_actions(self) -> int:
        return len(LineAction)

    @property
    def start_state(self) -> int:
        return self.start

    @property
    def arrows(self) -> tuple[str, ...]:
        """The arrow of each action, in action order: ``← →``."""
        return tuple(action.arrow for action in LineAction)

    @property
    def deltas(self) -> tuple[tuple[int, int], ...]:
        """The (row, column) change each action asks for, on a map of one row."""
        return tuple(action.delta for action in LineAction)

    def __repr__(self) -> str:
        return world_repr(self)

    def _repr_html_(self) -> str:
        """The map as a picture, with its rules, when it is a notebook cell's value."""
        return world_html(self)

    def rows(self) -> tuple[str, ...]:
        """The line as one row of map characters, e.g. ``('S.X.G',)``."""
        return (self._cells,)

    def cell(self, state: int) -> str:
        """The map character of position ``state``."""
        return self._cells[state]

    def mdp(self) -> TabularMDP:
        """The line as a :class:`TabularMDP` (built once, then cached)."""
        return self._mdp

    def draw(self, *, robot: int | None = None, policy: Sequence[int | None] | None = None) -> str:
        """The line as emoji text numbered underneath, with the robot and ``policy``'s arrows."""
        # The chapter's line has no door: its start is drawn as a plain position.
        cells = self._cells.replace(START, EMPTY)
        return draw_line(cells, robot=robot, policy=policy, arrows=self.arrows)

    def render(self, state: int | None = None) -> str:
        """The line as text with emoji, the robot at ``state`` (the start by default)."""
        return self.draw(robot=self.start if state is None else state)

    @cached_property
    def _cells(self) -> str:
        cells = [EMPTY] * self.n_states
        if self.danger is not None:
            cells[self.danger] = DANGER
        cells[self.start], cells[self.goal] = START, GOAL
        return "".join(cells)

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
            for action in LineAction:
                target = state + action.delta[1]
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
            action_names=tuple(action.name.lower() for action in LineAction),
            max_steps=self.max_steps,
            rows=self.rows(),
            deltas=self.deltas,
            name=self.name,
            line=True,
        )
