"""The chapter's grid world (8.4, 8.5, 8.9) with its rules made exact.

A robot moves UP/RIGHT/DOWN/LEFT. Entering a normal cell pays ``step``; bumping into a
wall or the edge pays ``wall`` and leaves the robot where it was; entering danger pays
``danger`` and then carries on, ends the episode or restarts (see :class:`DangerMode`);
reaching a goal pays ``goal`` and ends the episode. With ``slip`` > 0 a move goes to one
of the two perpendicular directions instead (half the slip each).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from rewardlab.envs.actions import Action
from rewardlab.envs.layout import DANGER, GOAL, SMALL_GOAL, WALL, Layout, parse_layout
from rewardlab.envs.mdp import Event, TabularMDP
from rewardlab.envs.rewards import DangerMode, Rewards, Shaping, parse_choice
from rewardlab.errors import ConfigError


@dataclass(frozen=True, kw_only=True)
class GridWorld:
    """A grid map plus the rules that turn it into an MDP.

    Build one with :func:`rewardlab.load_map` (a built-in name or a file) or
    :meth:`from_text`; call :meth:`mdp` for the model that planners and learners read.
    """

    layout: Layout
    rewards: Rewards = field(default_factory=Rewards)
    slip: float = 0.0
    """Probability that a move goes sideways instead; FrozenLake's ``is_slippery`` is 2/3."""
    danger: DangerMode = DangerMode.CONTINUE
    shaping: Shaping = Shaping.NONE
    shaping_gamma: float = 0.9
    """The γ that potential-based shaping is built for (match the learner's γ)."""
    max_steps: int = 100
    """Time limit: episodes are truncated (not terminated) after this many steps."""
    name: str = "custom"

    def __post_init__(self) -> None:
        object.__setattr__(self, "danger", parse_choice(DangerMode, self.danger, "danger"))
        object.__setattr__(self, "shaping", parse_choice(Shaping, self.shaping, "shaping"))
        if isinstance(self.rewards, dict):
            object.__setattr__(self, "rewards", Rewards.from_dict(self.rewards))
        if not 0.0 <= self.slip < 1.0:
            raise ConfigError(f"slip must be in [0, 1), got {self.slip!r}", field="slip")
        if not 0.0 <= self.shaping_gamma <= 1.0:
            raise ConfigError(
                f"shaping_gamma must be in [0, 1], got {self.shaping_gamma!r}",
                field="shaping_gamma",
            )
        if (
            isinstance(self.max_steps, bool)
            or not isinstance(self.max_steps, int)
            or self.max_steps < 1
        ):
            raise ConfigError(
                f"max_steps must be a whole number ≥ 1, got {self.max_steps!r}", field="max_steps"
            )

    @classmethod
    def from_text(cls, text: str, **settings: Any) -> GridWorld:
        """A world from map text; ``settings`` are this class's other fields."""
        return cls(layout=parse_layout(text), **settings)

    def replace(self, **changes: Any) -> GridWorld:
        """A copy with some settings changed (``None`` values keep the current setting)."""
        return dataclasses.replace(self, **{k: v for k, v in changes.items() if v is not None})

    @property
    def shape(self) -> tuple[int, int]:
        return (self.layout.n_rows, self.layout.n_cols)

    @property
    def n_states(self) -> int:
        return self.layout.n_states

    @property
    def n_actions(self) -> int:
        return len(Action)

    @property
    def start_state(self) -> int:
        return self.layout.start

    def mdp(self) -> TabularMDP:
        """The world as a :class:`TabularMDP` (built once, then cached)."""
        return self._mdp

    def render(self, state: int | None = None) -> str:
        """The grid as text with emoji, the robot at ``state`` (the start by default)."""
        from rewardlab.envs.render import draw_grid

        return draw_grid(self.layout, robot=self.start_state if state is None else state)

    def _reward_for(self, cell: str) -> float:
        if cell == GOAL:
            return self.rewards.goal
        if cell == SMALL_GOAL:
            return self.rewards.small_goal
        if cell == DANGER:
            return self.rewards.danger
        return self.rewards.step

    def _potential(self, state: int) -> float:
        distance = self.layout.goal_distance[state]
        return 0.0 if distance is None else -self.rewards.closer * distance

    def _shaping_bonus(self, state: int, next_state: int, terminated: bool) -> float:
        if self.shaping is Shaping.NONE:
            return 0.0
        if self.shaping is Shaping.CLOSER:
            before = self.layout.goal_distance[state]
            after = self.layout.goal_distance[next_state]
            closer = before is not None and after is not None and after < before
            return self.rewards.closer if closer else 0.0
        # Terminal states have potential 0, which keeps the optimal policy unchanged.
        potential_after = 0.0 if terminated else self._potential(next_state)
        return self.shaping_gamma * potential_after - self._potential(state)

    def _outcome(self, state: int, move: Action) -> tuple[int, float, bool, Event]:
        """Where ``move`` from ``state`` leads: next state, reward, terminated, event."""
        target = self.layout.neighbour(state, move.delta)
        if target is None:
            return state, self.rewards.wall, False, Event.WALL
        cell = self.layout.cell(target)
        reward = self._reward_for(cell)
        if cell in (GOAL, SMALL_GOAL):
            return target, reward, True, Event.GOAL
        if cell == DANGER:
            if self.danger is DangerMode.END:
                return target, reward, True, Event.DANGER
            if self.danger is DangerMode.RESTART:
                return self.layout.start, reward, False, Event.DANGER
            return target, reward, False, Event.DANGER
        return target, reward, False, Event.MOVE

    @cached_property
    def _mdp(self) -> TabularMDP:
        layout = self.layout
        n_states, n_actions = layout.n_states, len(Action)
        n_outcomes = 3 if self.slip > 0 else 1
        shape = (n_states, n_actions, n_outcomes)
        next_state = np.repeat(np.arange(n_states, dtype=np.int64), n_actions * n_outcomes)
        next_state = next_state.reshape(shape)
        prob = np.zeros(shape)
        prob[:, :, 0] = 1.0
        reward = np.zeros(shape)
        terminated = np.zeros(shape, dtype=bool)
        event = np.full(shape, Event.STAY, dtype=np.int8)
        slipped = np.zeros(shape, dtype=bool)
        terminal = np.zeros(n_states, dtype=bool)
        blocked = np.zeros(n_states, dtype=bool)
        ends_here = {GOAL, SMALL_GOAL} | ({DANGER} if self.danger is DangerMode.END else set())
        for state in range(n_states):
            cell = layout.cell(state)
            if cell == WALL:
                blocked[state] = True
                continue
            if cell in ends_here:
                terminal[state] = True
                terminated[state] = True
                continue
            for action in Action:
                moves = [(action, 1.0 - self.slip, False)]
                if self.slip > 0:
                    moves += [(side, self.slip / 2, True) for side in action.perpendicular]
                for k, (move, p, is_slip) in enumerate(moves):
                    s2, r, ended, what = self._outcome(state, move)
                    r += self._shaping_bonus(state, s2, ended)
                    next_state[state, action, k] = s2
                    prob[state, action, k] = p
                    reward[state, action, k] = r
                    terminated[state, action, k] = ended
                    event[state, action, k] = what
                    slipped[state, action, k] = is_slip
        start = np.zeros(n_states)
        start[layout.start] = 1.0
        return TabularMDP(
            next_state=next_state,
            prob=prob,
            reward=reward,
            terminated=terminated,
            start=start,
            event=event,
            slipped=slipped,
            terminal=terminal,
            blocked=blocked,
            shape=self.shape,
            action_names=tuple(a.name.lower() for a in Action),
            max_steps=self.max_steps,
            name=self.name,
        )
