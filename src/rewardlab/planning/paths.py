"""Walking a greedy policy from the start: the learned path, with a cap and loop detection."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.mdp import Ending, Event, TabularMDP, place
from rewardlab.limits import step_cap
from rewardlab.planning.greedy import optimal_action_mask


def _steps(n: int) -> str:
    return f"{n} step" if n == 1 else f"{n} steps"


@dataclass(frozen=True)
class Rollout:
    """One greedy walk: each move's intended outcome (else its most likely one)."""

    states: list[int]
    """Visited states, starting with the start state."""
    actions: list[int] = field(default_factory=list)
    rewards: list[float] = field(default_factory=list)
    events: list[str] = field(default_factory=list)
    terminated: bool = False
    ending: Ending = Ending.TIME_LIMIT
    """How the walk ended (:class:`~rewardlab.envs.mdp.Ending`); ``TIME_LIMIT`` when it did
    not end: it loops or reached the step cap."""
    loop: bool = False
    """The walk came back to a state it had already left: a deterministic greedy policy loops."""
    stochastic: bool = False
    """Moves can end elsewhere (slips): the walk shows intentions, not a sure outcome."""
    exact: bool = False
    """The policy is a planner's optimum, not something learned."""
    shape: tuple[int, int] | None = None
    """The grid the states are cells of, to name them (``row 5, column 3``)."""
    line: bool = False
    """The states are positions on the chapter's line."""

    @property
    def steps(self) -> int:
        return len(self.actions)

    @property
    def total_reward(self) -> float:
        return float(sum(self.rewards))

    @property
    def reached_goal(self) -> bool:
        """Whether the walk reached the goal (the small goal is no success)."""
        return self.ending is Ending.GOAL

    def place(self, state: int) -> str:
        return place(self.shape, state, line=self.line)

    def verdict(self) -> str:
        """One sentence: where the walk ended and why."""
        total = f"total reward {self.total_reward:+g}"
        if self.ending is Ending.GOAL:
            text = f"reached the goal in {_steps(self.steps)} ({total})"
        elif self.ending is Ending.SMALL_GOAL:
            text = f"reached the small goal, not the goal, in {_steps(self.steps)} ({total})"
        elif self.terminated:
            text = (
                f"{self.ending.words} at {self.place(self.states[-1])} after "
                f"{_steps(self.steps)} ({total}) without reaching the goal"
            )
        elif self.loop and self.stochastic:
            return (
                f"if every move went where it was aimed, the walk would be back at "
                f"{self.place(self.states[-1])} after {_steps(self.steps)}; moves slip, so a "
                "good policy can count on slipping: judge it by how often it arrives"
            )
        elif self.loop:
            why = "; with these rewards not finishing pays best" if self.exact else ""
            text = (
                f"goes round in a loop after {_steps(self.steps)} (back at "
                f"{self.place(self.states[-1])}) and never reaches the goal{why}"
            )
        else:
            text = f"stopped at the step cap ({_steps(self.steps)}) without reaching the goal"
        if self.stochastic:
            text += " when every move goes where it is meant to (moves may slip)"
        return text

    def to_dict(self) -> dict[str, Any]:
        return {
            "path": self.states,
            "actions": self.actions,
            "rewards": self.rewards,
            "events": self.events,
            "steps": self.steps,
            "total_reward": self.total_reward,
            "ending": self.ending.label,
            "reached_goal": self.reached_goal,
            "loop": self.loop,
            "stochastic": self.stochastic,
            "verdict": self.verdict(),
        }


def greedy_rollout(
    mdp: TabularMDP,
    q: NDArray[np.float64],
    *,
    max_steps: int | None = None,
    rng: np.random.Generator | None = None,
    exact: bool = False,
) -> Rollout:
    """Follow the greedy action of ``q`` from the start, each move going where it is meant to.

    On slippery worlds that is the outcome that did not slip; for models without slip
    labels (Gymnasium's), the likeliest outcome. Ties among equally good actions are
    broken with ``rng`` (the first one without it); ``exact`` says ``q`` is a planner's.
    The walk stops at a terminal step, at the step cap (``max_steps``, else the MDP's time
    limit, see :func:`rewardlab.limits.step_cap`), or as soon as it returns to an earlier
    state, which for a deterministic policy means it would loop forever.
    """
    cap = step_cap(max_steps, mdp.max_steps)
    best = optimal_action_mask(q)
    state = mdp.start_state
    states: list[int] = [state]
    actions: list[int] = []
    rewards: list[float] = []
    events: list[str] = []
    chosen: dict[int, int] = {}
    seen = {state}
    terminated = loop = False
    ending = Ending.TIME_LIMIT
    while len(actions) < cap:
        if state not in chosen:
            candidates = np.flatnonzero(best[state])
            chosen[state] = int(candidates[0] if rng is None else rng.choice(candidates))
        action = chosen[state]
        if mdp.slipped is not None:
            k = int(np.argmax(~mdp.slipped[state, action] & (mdp.prob[state, action] > 0)))
        else:
            k = int(np.argmax(mdp.prob[state, action]))
        next_state = int(mdp.next_state[state, action, k])
        event = Event(int(mdp.event[state, action, k])) if mdp.event is not None else None
        actions.append(action)
        rewards.append(float(mdp.reward[state, action, k]))
        events.append(event.label if event is not None else "")
        states.append(next_state)
        if mdp.terminated[state, action, k]:
            terminated = True
            ending = Ending(int(mdp.endings[state, action, k]))
            break
        if next_state in seen:
            loop = True
            break
        seen.add(next_state)
        state = next_state
    stochastic = bool(np.any(mdp.prob.max(axis=2) < 1.0))
    return Rollout(
        states, actions, rewards, events, terminated, ending, loop, stochastic, exact,
        mdp.shape, mdp.line,
    )
