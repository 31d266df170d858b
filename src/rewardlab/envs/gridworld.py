"""The chapter's grid world (8.4, 8.5, 8.9) with its rules made exact.

A robot moves UP/RIGHT/DOWN/LEFT. Entering a normal cell pays ``step``; bumping into a
wall or the edge pays ``wall`` and leaves the robot where it was; entering danger pays
``danger`` and then carries on, ends the episode or restarts (see :class:`DangerMode`);
reaching a goal pays ``goal`` and ends the episode. With ``slip`` > 0 a move goes to one
of the two perpendicular directions instead (half the slip each).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, ClassVar, Self

import numpy as np
from numpy.typing import NDArray

from rewardlab.checks import unit_interval, whole
from rewardlab.envs.actions import Action
from rewardlab.envs.display import world_html, world_repr
from rewardlab.envs.layout import DANGER, GOAL, SMALL_GOAL, WALL, Layout, parse_layout
from rewardlab.envs.mdp import Event, TabularMDP
from rewardlab.envs.render import draw_grid
from rewardlab.envs.rewards import DangerMode, Rewards, Shaping, parse_choice
from rewardlab.envs.rules import RULES, refuse_unknown, rule_changes
from rewardlab.errors import ConfigError
from rewardlab.limits import DEFAULT_MAX_STEPS


@dataclass(frozen=True, kw_only=True)
class GridWorld:
    """A grid map plus the rules that turn it into an MDP.

    Build one with :func:`rewardlab.load_map` (a built-in name or a file) or
    :meth:`from_text`; call :meth:`mdp` for the model that planners and learners read.
    It answers the :class:`~rewardlab.envs.maps.World` protocol.
    """

    KIND: ClassVar[str] = "grid"
    """What :meth:`spec` records, so that :func:`~rewardlab.envs.maps.world_from_spec` finds it."""

    layout: Layout
    rewards: Rewards = field(default_factory=Rewards)
    slip: float = 0.0
    """Probability that a move goes sideways instead; FrozenLake's ``is_slippery`` is 2/3."""
    danger: DangerMode = DangerMode.CONTINUE
    shaping: Shaping = Shaping.NONE
    shaping_gamma: float = 0.9
    """The γ that potential-based shaping is built for (match the learner's γ)."""
    max_steps: int = DEFAULT_MAX_STEPS
    """Time limit: episodes are truncated (not terminated) after this many steps."""
    name: str = "custom"

    def __post_init__(self) -> None:
        object.__setattr__(self, "danger", parse_choice(DangerMode, self.danger, "danger"))
        object.__setattr__(self, "shaping", parse_choice(Shaping, self.shaping, "shaping"))
        if isinstance(self.rewards, dict):
            object.__setattr__(self, "rewards", Rewards.from_dict(self.rewards))
        if not isinstance(self.rewards, Rewards):
            raise ConfigError(
                f"rewards must be a reward table, got {self.rewards!r}", field="rewards"
            )
        if not unit_interval(self.slip, "slip") < 1.0:
            raise ConfigError("slip must be below 1 (at 1 a move never goes its way)", field="slip")
        unit_interval(self.shaping_gamma, "shaping_gamma")
        whole(self.max_steps, "max_steps", 1)

    @classmethod
    def from_text(cls, text: str, **settings: Any) -> GridWorld:
        """A world from map text; ``settings`` are this class's other fields."""
        return cls(layout=parse_layout(text), **settings)

    @classmethod
    def from_spec(cls, spec: Mapping[str, Any]) -> GridWorld:
        """The world :meth:`spec` described.

        Raises:
            ConfigError: a key that is no setting of a grid world, or no ``map`` text.
        """
        settings = {key: value for key, value in spec.items() if key not in ("kind", "map")}
        # dataclasses.fields leaves out ClassVars: KIND is no setting.
        own = {f.name for f in dataclasses.fields(cls)} - {"layout"}
        refuse_unknown(settings, own, "a grid world")
        if not isinstance(spec.get("map"), str):
            raise ConfigError("a grid world's spec needs its map text under 'map'", field="map")
        return cls.from_text(spec["map"], **settings)

    def replace(self, **changes: Any) -> Self:
        """A copy with some settings changed (``None`` values keep the current setting)."""
        return dataclasses.replace(self, **{k: v for k, v in changes.items() if v is not None})

    def rules(self) -> dict[str, Any]:
        """The rules of this world and their values: all of :data:`~rewardlab.envs.rules.RULES`."""
        return {"danger": self.danger.value, "slip": float(self.slip)}

    def with_rules(self, **rules: Any) -> Self:
        """A copy with some rules changed (``None`` keeps one); see :meth:`rules`."""
        return self.replace(**rule_changes(rules, RULES, f"the grid map {self.name!r}"))

    def spec(self) -> dict[str, Any]:
        """Plain JSON that :meth:`from_spec` rebuilds this world from (run files keep it)."""
        return {
            "kind": self.KIND,
            "name": self.name,
            "map": self.layout.to_text(),
            "rewards": self.rewards.as_dict(),
            "slip": self.slip,
            "danger": self.danger.value,
            "shaping": self.shaping.value,
            "shaping_gamma": self.shaping_gamma,
            "max_steps": self.max_steps,
        }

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

    @property
    def arrows(self) -> tuple[str, ...]:
        """The arrow of each action, in action order: ``↑ → ↓ ←``."""
        return tuple(action.arrow for action in Action)

    @property
    def deltas(self) -> tuple[tuple[int, int], ...]:
        """The (row, column) change each action asks for, in action order."""
        return tuple(action.delta for action in Action)

    def __repr__(self) -> str:
        return world_repr(self)

    def _repr_html_(self) -> str:
        """The map as a picture, with its rules, when it is a notebook cell's value."""
        return world_html(self)

    def rows(self) -> tuple[str, ...]:
        """The map's cell characters (``S G g X # .``), one string per row."""
        return self.layout.rows

    def cell(self, state: int) -> str:
        """The map character of the cell that is ``state``."""
        return self.layout.cell(state)

    def mdp(self) -> TabularMDP:
        """The world as a :class:`TabularMDP` (built once, then cached)."""
        return self._mdp

    def draw(self, *, robot: int | None = None, policy: Sequence[int | None] | None = None) -> str:
        """The grid as emoji text, with the robot at ``robot`` and ``policy``'s arrows."""
        return draw_grid(self.layout.rows, robot=robot, policy=policy, arrows=self.arrows)

    def render(self, state: int | None = None) -> str:
        """The grid as text with emoji, the robot at ``state`` (the start by default)."""
        return self.draw(robot=self.start_state if state is None else state)

    @cached_property
    def _mdp(self) -> TabularMDP:
        return self._build_mdp()

    def _build_mdp(self) -> TabularMDP:
        # (Not the cached property itself: mutmut leaves decorated functions alone.)
        # Built with whole-array operations, one move direction at a time, so a
        # 1,000 × 1,000 grid takes well under a second instead of a Python loop per state.
        layout = self.layout
        n_rows, n_cols = layout.n_rows, layout.n_cols
        n_states, n_actions = layout.n_states, len(Action)
        n_outcomes = 3 if self.slip > 0 else 1
        shape = (n_states, n_actions, n_outcomes)
        cells = np.frombuffer("".join(layout.rows).encode("ascii"), dtype=np.uint8)
        wall, goal, small_goal, danger = (ord(c) for c in (WALL, GOAL, SMALL_GOAL, DANGER))
        blocked = cells == wall
        goal_cell, small_goal_cell = cells == goal, cells == small_goal
        ends_in_danger = (cells == danger) & (self.danger is DangerMode.END)
        terminal = goal_cell | small_goal_cell | ends_in_danger
        acting = ~(blocked | terminal)
        here = np.arange(n_states, dtype=np.int64)
        row, col = np.divmod(here, n_cols)
        reward_of_cell = np.full(n_states, self.rewards.step)
        reward_of_cell[cells == goal] = self.rewards.goal
        reward_of_cell[cells == small_goal] = self.rewards.small_goal
        reward_of_cell[cells == danger] = self.rewards.danger
        distance = (
            np.array([np.nan if d is None else d for d in layout.goal_distance])
            if (self.shaping is not Shaping.NONE)
            else np.zeros(n_states)
        )
        next_state = np.repeat(here, n_actions * n_outcomes).reshape(shape)
        prob = np.zeros(shape)
        prob[:, :, 0] = 1.0
        reward = np.zeros(shape)
        terminated = np.zeros(shape, dtype=bool)
        terminated[terminal] = True
        event = np.full(shape, Event.STAY, dtype=np.int8)
        slipped = np.zeros(shape, dtype=bool)
        for action in Action:
            moves = [(action, 1.0 - self.slip, False)]
            if self.slip > 0:
                moves += [(side, self.slip / 2, True) for side in action.perpendicular]
            for k, (move, p, is_slip) in enumerate(moves):
                d_row, d_col = move.delta
                r, c = row + d_row, col + d_col
                inside = (r >= 0) & (r < n_rows) & (c >= 0) & (c < n_cols)
                target = np.where(inside, r * n_cols + c, here)
                moved = inside & ~blocked[target]
                target = np.where(moved, target, here)
                ends = moved & terminal[target] & ~blocked[target]
                is_danger = moved & (cells[target] == danger)
                s2 = target
                if self.danger is DangerMode.RESTART:
                    s2 = np.where(is_danger, layout.start, target)
                r_move = np.where(moved, reward_of_cell[target], self.rewards.wall)
                what = np.select(
                    [~moved, goal_cell[target], small_goal_cell[target], is_danger],
                    [Event.WALL, Event.GOAL, Event.SMALL_GOAL, Event.DANGER],
                    Event.MOVE,
                )
                r_move = r_move + self._shaping_bonus(distance, here, s2, ends)
                index = (acting, action, k)
                next_state[index] = s2[acting]
                prob[index] = p
                reward[index] = r_move[acting]
                terminated[index] = ends[acting]
                event[index] = what[acting]
                slipped[index] = is_slip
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
            rows=self.rows(),
            deltas=self.deltas,
            name=self.name,
        )

    def _shaping_bonus(
        self,
        distance: NDArray[np.float64],
        state: NDArray[np.int64],
        next_state: NDArray[np.int64],
        terminated: NDArray[np.bool_],
    ) -> NDArray[np.float64] | float:
        """The shaping reward of each move; ``distance`` is NaN where no goal can be reached."""
        if self.shaping is Shaping.NONE:
            return 0.0
        before, after = distance[state], distance[next_state]
        if self.shaping is Shaping.CLOSER:
            # NaN compares False, so a move from or into a cut-off cell earns nothing.
            return np.where(after < before, self.rewards.closer, 0.0)
        potential = np.where(np.isnan(distance), 0.0, -self.rewards.closer * distance)
        # Terminal states have potential 0, which keeps the optimal policy unchanged.
        potential_after = np.where(terminated, 0.0, potential[next_state])
        bonus: NDArray[np.float64] = self.shaping_gamma * potential_after - potential[state]
        return bonus
