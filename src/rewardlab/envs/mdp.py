"""The one model every environment compiles to: an explicit finite MDP.

Outcomes are stored per ``[state, action, k]``: taking ``action`` in ``state`` leads to
``next_state[s, a, k]`` with probability ``prob[s, a, k]``, paying ``reward[s, a, k]``;
``terminated[s, a, k]`` says the episode ends there. Deterministic worlds have one outcome
per pair (``k`` = 0), slippery ones three. Unused outcome slots have probability 0. No
dense ``S × A × S`` tensor is ever built: memory grows with states × actions only.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import IntEnum
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.actions import arrow_of
from rewardlab.envs.numbers import percent
from rewardlab.errors import ConfigError


class Event(IntEnum):
    """What one outcome means, so the lab can explain it."""

    MOVE = 0
    WALL = 1
    DANGER = 2
    GOAL = 3
    STAY = 4
    """A terminal or blocked state's self-loop: nothing happens."""
    SMALL_GOAL = 5
    """A map's small goal (``g``): it ends the episode for less than the goal pays."""

    @property
    def label(self) -> str:
        return self.name.lower()

    @property
    def message(self) -> str:
        """What the learner is told when a step has this outcome (the CLI, the page, ``info``)."""
        return _EVENT_MESSAGES[self]


_EVENT_MESSAGES = {
    Event.MOVE: "moved",
    Event.WALL: "hit the wall",
    Event.DANGER: "entered danger",
    Event.GOAL: "reached the goal",
    Event.STAY: "the episode is over",
    Event.SMALL_GOAL: "reached the small goal",
}
SLIP_PREFIX = "slipped and "
"""Put before an event's message when the move went sideways."""


class Ending(IntEnum):
    """How an episode ends: the lab's one vocabulary of outcomes.

    A success is reaching the goal, and only that. The small goal (a map's ``g``, or any
    other ending that pays more than nothing) is counted and said apart from it everywhere
    a success is. Code 0 on an outcome means it does not end the episode; on an episode,
    that the time limit cut it off.
    """

    TIME_LIMIT = 0
    GOAL = 1
    SMALL_GOAL = 2
    DANGER = 3
    """An ending danger cell (for a model without labels: an ending that pays nothing or less,
    such as FrozenLake's holes)."""

    @property
    def label(self) -> str:
        """Its name in JSON: ``goal``, ``small_goal``, ``danger``, ``time_limit``."""
        return self.name.lower()

    @property
    def words(self) -> str:
        """What the episode did, for sentences: ``reached the small goal``."""
        return _ENDING_WORDS[self]

    @property
    def noun(self) -> str:
        """The ending as a thing, for tables and legends: ``the small goal``."""
        return _ENDING_NOUNS[self]


_ENDING_WORDS = {
    Ending.TIME_LIMIT: "ran out of time",
    Ending.GOAL: "reached the goal",
    Ending.SMALL_GOAL: "reached the small goal",
    Ending.DANGER: "ended in danger",
}
_ENDING_NOUNS = {
    Ending.TIME_LIMIT: "the time limit",
    Ending.GOAL: "the goal",
    Ending.SMALL_GOAL: "the small goal",
    Ending.DANGER: "danger",
}
ENDINGS: tuple[Ending, ...] = tuple(Ending)
"""Every ending in code order: what per-ending counts and shares are indexed by."""


def ending_shares(codes: NDArray[np.integer] | Sequence[int]) -> dict[str, float]:
    """The share of episodes with each ending, by label: ``{"goal": 0.36, …}``."""
    counts = np.bincount(np.asarray(codes, dtype=np.int64), minlength=len(ENDINGS))
    total = max(1, int(counts.sum()))
    return {ending.label: float(counts[ending] / total) for ending in ENDINGS}


def endings_said(shares: Mapping[str, float], mdp: TabularMDP | None = None) -> str:
    """The shares of each ending in words, the goal first: ``36% reached the goal and 64%
    reached the small goal``. The goal is always said (it is the success), and so is every
    other way the model can end when ``mdp`` is given; the time limit when it happened."""
    possible = mdp.endings_present() if mdp is not None else set()
    parts = [
        f"{percent(shares.get(ending.label, 0.0))} {ending.words}"
        for ending in (Ending.GOAL, Ending.SMALL_GOAL, Ending.DANGER, Ending.TIME_LIMIT)
        if ending is Ending.GOAL
        or shares.get(ending.label, 0.0) > 0
        or (ending in possible and ending is not Ending.TIME_LIMIT)
    ]
    return parts[0] if len(parts) == 1 else f"{', '.join(parts[:-1])} and {parts[-1]}"


def place(shape: tuple[int, int] | None, state: int, *, line: bool = False) -> str:
    """A state as people read it: ``row 5, column 3`` (counted from 1) on a grid.

    The chapter's 1-D robot names its positions as the chapter's code numbers them
    (``position 0`` is the start of its line); a model whose states are no grid (Taxi)
    has only its state number.
    """
    if line:
        return f"position {state}"
    if shape is None:
        return f"state {state}"
    row, col = divmod(int(state), shape[1])
    return f"row {row + 1}, column {col + 1}"


RESTART_SUFFIX = ", back to the start"
"""Put after a danger step's words when danger sends the robot back to the start."""


def describe(
    event: Event,
    reward: float,
    slipped: bool = False,
    went: str | None = None,
    restarted: bool = False,
) -> str:
    """A learner-facing sentence for one step, e.g. ``'hit the wall: -5'``.

    A move names the direction ``went``, where the robot really went, when it is given:
    ``'slipped and moved left: -1'`` (the page's ``describe`` in world.js says the same);
    a danger step that sends the robot back to the start says so:
    ``'entered danger: -100, back to the start'``.
    """
    what = f"{event.message} {went}" if event is Event.MOVE and went else event.message
    back = RESTART_SUFFIX if restarted else ""
    return f"{SLIP_PREFIX if slipped else ''}{what}: {reward:+g}{back}"


@dataclass(frozen=True, eq=False)
class TabularMDP:
    """A finite MDP as outcome arrays shaped ``(n_states, n_actions, n_outcomes)``."""

    next_state: NDArray[np.int64]
    prob: NDArray[np.float64]
    reward: NDArray[np.float64]
    terminated: NDArray[np.bool_]
    start: NDArray[np.float64]
    """Start distribution over states, shape ``(n_states,)``; sums to 1."""
    event: NDArray[np.int8] | None = None
    """:class:`Event` code of each outcome, when the world knows it."""
    slipped: NDArray[np.bool_] | None = None
    """Whether each outcome is a slip away from the intended move."""
    terminal: NDArray[np.bool_] | None = None
    """States where an episode has already ended (goal cells): no action matters there."""
    blocked: NDArray[np.bool_] | None = None
    """States the agent can never occupy (wall cells)."""
    shape: tuple[int, int] | None = None
    """``(n_rows, n_cols)`` when the states are grid cells."""
    action_names: tuple[str, ...] = ()
    rows: tuple[str, ...] = ()
    """The map's cell characters (``S G g X # .``), one string per row, when the states are
    the cells of a rewardlab map: what a picture of the model draws."""
    deltas: tuple[tuple[int, int], ...] = ()
    """The (row, column) change each action asks for, when the states are grid cells."""
    max_steps: int | None = None
    """Steps after which an episode is truncated (never terminated)."""
    name: str = "mdp"
    line: bool = False
    """The states are positions on the chapter's line (named ``position p``, see :func:`place`)."""
    ending: NDArray[np.int8] | None = None
    """How each outcome ends the episode, an :class:`Ending` code (0: it goes on).

    Left out, it is worked out once: from the events where the world labels its outcomes
    (GOAL, SMALL_GOAL, DANGER), else by :func:`endings_by_reward` (FrozenLake's G,
    CliffWalking's goal and Taxi's drop-off are the goal). Outcomes of a state where the
    episode is already over end nothing: nobody acts there."""

    def __post_init__(self) -> None:
        shape = self.next_state.shape
        if len(shape) != 3:
            raise ConfigError(f"outcome arrays must be 3-D (state, action, k), got shape {shape}")
        for name in ("prob", "reward", "terminated"):
            if getattr(self, name).shape != shape:
                raise ConfigError(f"{name} has shape {getattr(self, name).shape}, expected {shape}")
        sums = self.prob.sum(axis=2)
        if not np.allclose(sums, 1.0, atol=1e-9):
            s, a = np.argwhere(~np.isclose(sums, 1.0, atol=1e-9))[0]
            raise ConfigError(f"outcome probabilities of state {s}, action {a} sum to {sums[s, a]}")
        if not np.isclose(self.start.sum(), 1.0):
            raise ConfigError(f"the start distribution sums to {self.start.sum()}, not 1")
        if not self.action_names:
            object.__setattr__(self, "action_names", tuple(str(a) for a in range(shape[1])))
        if self.ending is None:
            object.__setattr__(self, "ending", self._endings())
        elif self.ending.shape != shape:
            raise ConfigError(f"ending has shape {self.ending.shape}, expected {shape}")
        for array in (
            self.next_state,
            self.prob,
            self.reward,
            self.terminated,
            self.start,
            self.endings,
        ):
            array.setflags(write=False)

    def _endings(self) -> NDArray[np.int8]:
        ended = self.terminated & (self.prob > 0) & ~self.terminal_mask[:, None, None]
        if self.event is None:
            return endings_by_reward(self.reward, ended)
        codes = np.zeros(self.next_state.shape, dtype=np.int8)
        for event, ending in _EVENT_ENDINGS.items():
            codes[ended & (self.event == event)] = ending
        return codes

    @property
    def endings(self) -> NDArray[np.int8]:
        """:attr:`ending`, always filled in."""
        assert self.ending is not None, "filled in by __post_init__"
        return self.ending

    @cached_property
    def goal(self) -> NDArray[np.bool_]:
        """Which outcomes reach the goal: the lab's one meaning of success."""
        goal: NDArray[np.bool_] = np.asarray(self.endings == Ending.GOAL)
        goal.setflags(write=False)
        return goal

    def place(self, state: int) -> str:
        """State ``state`` as people read it (``row 5, column 3``); see :func:`place`."""
        return place(self.shape, state, line=self.line)

    def endings_present(self) -> set[Ending]:
        """The ways an episode can end in this model (the time limit always can)."""
        codes = np.unique(self.endings[self.prob > 0])
        return {Ending.TIME_LIMIT, *(Ending(int(code)) for code in codes)}

    @property
    def n_states(self) -> int:
        return int(self.next_state.shape[0])

    @property
    def n_actions(self) -> int:
        return int(self.next_state.shape[1])

    @property
    def n_outcomes(self) -> int:
        return int(self.next_state.shape[2])

    @property
    def terminal_mask(self) -> NDArray[np.bool_]:
        """States with nothing left to decide: terminal or blocked."""
        mask = np.zeros(self.n_states, dtype=bool)
        for extra in (self.terminal, self.blocked):
            if extra is not None:
                mask |= extra
        return mask

    @property
    def arrows(self) -> tuple[str, ...] | None:
        """How to draw each action, in action order, from its name (``up`` ↑, ``south`` ↓,
        Taxi's ``pickup`` P); ``None`` when some name is not one the lab can draw."""
        drawn = tuple(arrow for arrow in map(arrow_of, self.action_names) if arrow is not None)
        return drawn if len(drawn) == self.n_actions else None

    @property
    def start_state(self) -> int:
        """The most likely start state (the only one on grid maps)."""
        return int(np.argmax(self.start))

    def expected_reward(self) -> NDArray[np.float64]:
        """``r(s, a) = Σ_k p_k · r_k``, shape ``(n_states, n_actions)``."""
        return np.asarray((self.prob * self.reward).sum(axis=2))


_EVENT_ENDINGS = {Event.GOAL: Ending.GOAL, Event.SMALL_GOAL: Ending.SMALL_GOAL,
                  Event.DANGER: Ending.DANGER}


def endings_by_reward(reward: NDArray[np.float64], ended: NDArray[np.bool_]) -> NDArray[np.int8]:
    """How each of the ``ended`` steps ends, for a world that does not say: the ending that
    pays the most is the goal, any other that pays more than nothing a small goal, and the
    rest danger.

    It is right for Gymnasium's toy-text worlds (FrozenLake's G pays 1 and a hole 0,
    CliffWalking ends only at its goal, Taxi only at a right drop-off), and it is the rule
    model-free training applies to the episodes it saw end (see
    :func:`rewardlab.agents.gym_loop.train_by_stepping`).
    """
    codes = np.zeros(ended.shape, dtype=np.int8)
    if not ended.any():
        return codes
    best = reward >= reward[ended].max()
    codes[ended & (reward > 0)] = Ending.SMALL_GOAL
    codes[ended & (reward <= 0)] = Ending.DANGER
    codes[ended & best] = Ending.GOAL
    return codes


def mdp_from_transitions(
    table: Mapping[int, Mapping[int, Sequence[tuple[float, int, float, bool]]]],
    *,
    start: NDArray[np.float64] | None = None,
    name: str = "gymnasium",
    action_names: tuple[str, ...] = (),
    shape: tuple[int, int] | None = None,
    max_steps: int | None = None,
) -> TabularMDP:
    """Build a :class:`TabularMDP` from a Gymnasium toy-text ``P`` table.

    ``table[s][a]`` is a list of ``(prob, next_state, reward, terminated)``, as in
    FrozenLake, CliffWalking and Taxi. Outcomes with the same next state, reward and end
    flag are merged, so FrozenLake's slippery moves need at most three slots.

    Args:
        table: the ``P`` table.
        start: start distribution; uniform over all states when omitted.
        name: a label for display.
        action_names: names of the actions, for display.
        shape: ``(n_rows, n_cols)`` when states are grid cells.
        max_steps: the environment's time limit, if any.

    Returns:
        The same MDP as outcome arrays.
    """
    n_states = len(table)
    n_actions = len(table[0])
    merged: list[list[dict[tuple[int, float, bool], float]]] = []
    for s in range(n_states):
        row = []
        for a in range(n_actions):
            outcomes: dict[tuple[int, float, bool], float] = {}
            for p, s2, r, ended in table[s][a]:
                if p > 0:
                    key = (int(s2), float(r), bool(ended))
                    outcomes[key] = outcomes.get(key, 0.0) + float(p)
            row.append(outcomes)
        merged.append(row)
    n_outcomes = max(len(outcomes) for row in merged for outcomes in row)
    next_state = np.zeros((n_states, n_actions, n_outcomes), dtype=np.int64)
    prob = np.zeros((n_states, n_actions, n_outcomes))
    reward = np.zeros((n_states, n_actions, n_outcomes))
    terminated = np.zeros((n_states, n_actions, n_outcomes), dtype=bool)
    for s, row in enumerate(merged):
        for a, outcomes in enumerate(row):
            for k, ((s2, r, ended), p) in enumerate(outcomes.items()):
                next_state[s, a, k], prob[s, a, k] = s2, p
                reward[s, a, k], terminated[s, a, k] = r, ended
            next_state[s, a, len(outcomes) :] = next_state[s, a, 0]
    totals = prob.sum(axis=2, keepdims=True)
    if np.any(totals == 0):
        s, a, _ = np.argwhere(totals == 0)[0]
        raise ConfigError(f"state {s}, action {a} has no outcome with a probability above 0")
    prob /= totals
    if start is None:
        start = np.full(n_states, 1.0 / n_states)
    start = np.asarray(start, dtype=np.float64)
    possible = prob > 0
    absorbing = np.all((next_state == np.arange(n_states)[:, None, None]) | ~possible, axis=(1, 2))
    terminal = absorbing & np.all(terminated | ~possible, axis=(1, 2))
    # A state entered only by ending moves (CliffWalking's goal) is never acted in either.
    ends_in = np.bincount(next_state[possible & terminated], minlength=n_states)
    goes_on_in = np.bincount(next_state[possible & ~terminated], minlength=n_states)
    terminal |= (ends_in > 0) & (goes_on_in == 0) & (start == 0)
    return TabularMDP(
        next_state=next_state,
        prob=prob,
        reward=reward,
        terminated=terminated,
        start=start,
        terminal=terminal,
        shape=shape,
        action_names=action_names,
        max_steps=max_steps,
        name=name,
    )
