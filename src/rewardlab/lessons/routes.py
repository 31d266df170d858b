"""The exact route arithmetic behind the activity checkers' findings.

On a world whose moves go where they are aimed, the best robot's walk from the start is a
route: moves that end at the goal, at the small goal, in danger, or go round a loop. A
route's discounted return is exact arithmetic on its rewards, and it is linear in the
danger reward d (each step into danger pays d): ``return = A + d·B``. The optimal start
value is the largest of those lines, ``V*(d) = max over routes (A + d·B)``: convex and
piecewise linear in d. Here:

- :func:`intended` — each move's outcome when it goes where it is aimed;
- :func:`soonest_first` — among equally good moves, rank those that arrive in fewest moves;
- :func:`endings_along` — which endings the best robot can reach along its optimal moves,
  with and without stepping on danger on the way (that is how a tie is seen);
- :func:`best_without` — the best walk when some moves are forbidden (danger, or the goal);
- :func:`discounted` — a walk's exact discounted return, loops included;
- :func:`danger_threshold` — d*, the danger reward at which the best safe route and the
  best route through danger are equally good (Dinkelbach's method on ``V*(d) = V_safe``).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rewardlab.envs.maps import World
from rewardlab.envs.mdp import Ending, Event, TabularMDP
from rewardlab.errors import ConvergenceError
from rewardlab.planning import Rollout, greedy_rollout, optimal_action_mask, value_iteration
from rewardlab.planning.greedy import TIE_TOLERANCE
from rewardlab.planning.value_iteration import MAX_SWEEPS

ARRIVALS = (Ending.GOAL, Ending.SMALL_GOAL)
"""Endings where the robot arrives somewhere it was meant to go (only the goal is success)."""


@dataclass(frozen=True)
class Moves:
    """Each move's intended outcome, every array shaped ``(n_states, n_actions)``."""

    next_state: NDArray[np.int64]
    event: NDArray[Any]
    terminated: NDArray[np.bool_]
    ending: NDArray[np.int8]
    reward: NDArray[np.float64]

    @property
    def arrives(self) -> NDArray[np.bool_]:
        """Moves that end the episode at the goal or at the small goal."""
        return np.isin(self.ending, ARRIVALS)


def intended(mdp: TabularMDP) -> Moves:
    """Each move's outcome when it goes where it is aimed (as the greedy walk takes it)."""
    if mdp.slipped is not None:
        k = np.argmax(~mdp.slipped & (mdp.prob > 0), axis=2)
    else:
        k = np.argmax(mdp.prob, axis=2)
    pick = k[:, :, None]
    event = mdp.event if mdp.event is not None else np.full(mdp.next_state.shape, Event.MOVE)

    def taken(array: NDArray[Any]) -> NDArray[Any]:
        return np.take_along_axis(array, pick, axis=2)[:, :, 0]

    return Moves(
        taken(mdp.next_state),
        taken(event),
        taken(mdp.terminated),
        taken(mdp.endings),
        taken(mdp.reward),
    )


def is_deterministic(mdp: TabularMDP) -> bool:
    """Every move has one outcome, so a walk is a route and its return is exact."""
    return bool(np.all(mdp.prob.max(axis=2) == 1.0))


def soonest_first(mdp: TabularMDP, best: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Scores whose greedy actions are the ``best`` ones that arrive in fewest moves.

    With γ = 1 and free moves, or γ = 0, many moves are equally good and the first of
    them may go round in circles; ranking them keeps the walk an optimal one that arrives
    (at the goal or at the small goal, whichever the best moves lead to soonest).
    """
    moves = intended(mdp)
    arrives, ends = moves.arrives, moves.terminated
    moves_left = np.full(mdp.n_states, np.inf)
    # Backward relaxation along the best moves only, one more move per sweep.
    for _ in range(mdp.n_states):
        via = np.where(ends, np.inf, moves_left[moves.next_state])
        arrive = np.where(arrives, 1.0, 1.0 + via)
        updated = np.minimum(moves_left, np.where(best, arrive, np.inf).min(axis=1))
        if np.array_equal(updated, moves_left):
            break
        moves_left = updated
    never = mdp.n_states + 2.0
    after = np.where(ends, never, moves_left[moves.next_state])
    arrive_in = np.where(arrives, 1.0, 1.0 + after)
    return np.where(best, -np.minimum(arrive_in, never), -2 * never)


def soonest_walk(world: World, gamma: float) -> Rollout:
    """The best robot's walk: value iteration, then its optimal moves that arrive soonest.

    Raises:
        ConvergenceError: with γ = 1 the values do not settle.
    """
    mdp = world.mdp()
    best = value_iteration(world, gamma=gamma).optimal_actions()
    return greedy_rollout(mdp, soonest_first(mdp, best), exact=True)


def fewest_moves(mdp: TabularMDP, target: int | None, *, avoid_danger: bool) -> int | None:
    """Breadth-first search from the start to ``target`` (a goal or small goal cell), or
    with ``None`` to the nearest goal (not a small goal)."""
    moves = intended(mdp)
    arrives = moves.arrives if target is not None else moves.ending == Ending.GOAL
    start = mdp.start_state
    distance = {start: 0}
    goals: dict[int, int] = {}
    queue = deque([start])
    while queue:
        state = queue.popleft()
        for action in range(mdp.n_actions):
            if avoid_danger and moves.event[state, action] == Event.DANGER:
                continue
            there = int(moves.next_state[state, action])
            if arrives[state, action]:
                goals.setdefault(there, distance[state] + 1)
            elif not moves.terminated[state, action] and there not in distance:
                distance[there] = distance[state] + 1
                queue.append(there)
    if target is not None:
        return goals.get(target)
    return min(goals.values(), default=None)


def endings_along(mdp: TabularMDP, best: NDArray[np.bool_]) -> set[tuple[Ending, bool]]:
    """Every ``(ending, through_danger)`` a walk from the start can reach on ``best`` moves.

    Each pair is an ending some optimal route reaches, and whether that route stepped on
    danger on the way: ``(GOAL, True)`` and ``(GOAL, False)`` together mean a safe route
    and a route through danger to the goal are equally good, a tie.
    """
    moves = intended(mdp)
    first = (mdp.start_state, False)
    seen = {first}
    queue = deque([first])
    found: set[tuple[Ending, bool]] = set()
    while queue:
        state, crossed = queue.popleft()
        for action in np.flatnonzero(best[state]):
            now = crossed or bool(moves.event[state, action] == Event.DANGER)
            if moves.terminated[state, action]:
                found.add((Ending(int(moves.ending[state, action])), now))
                continue
            there = (int(moves.next_state[state, action]), now)
            if there not in seen:
                seen.add(there)
                queue.append(there)
    return found


def discounted(
    walk: Rollout, gamma: float, per_step: Sequence[float] | None = None
) -> float | None:
    """The walk's discounted return ``Σ γᵗ·rₜ``, exactly, from its own rewards.

    ``per_step`` replaces the rewards (e.g. 1 on each step into danger and 0 elsewhere, to
    get the coefficient of d). A walk that comes back to a cell goes round that loop for
    ever: its loop adds ``γ^first · loop / (1 − γ^length)``. ``None`` when the return has
    no value: a loop with γ = 1 that pays anything, or a walk cut off by the step cap.
    """
    values = list(walk.rewards if per_step is None else per_step)
    terms = [gamma**t * value for t, value in enumerate(values)]
    if walk.terminated:
        return math.fsum(terms)
    if not walk.loop:
        return None
    first = walk.states.index(walk.states[-1])
    head, loop = math.fsum(terms[:first]), math.fsum(terms[first:])
    if gamma == 1.0:
        return head if all(value == 0 for value in values[first:]) else None
    return head + loop / (1.0 - gamma ** (len(values) - first))


def best_without(mdp: TabularMDP, gamma: float, forbidden: NDArray[np.bool_]) -> Rollout | None:
    """The best robot's walk when the ``forbidden`` moves may never be taken.

    Value iteration (Sutton & Barto §4.4) over the moves left, on a world whose moves go
    where they are aimed; a state with no move left is worth −∞. Among equally good moves
    the walk takes those that arrive soonest. ``None`` when the start has no move left
    that avoids them, or the values do not settle (γ = 1 and wandering pays).
    """
    moves = intended(mdp)
    done = mdp.terminal_mask
    # Only the states the walk can reach matter; one shut in by forbidden moves, that can
    # only bump a wall, would sink for ever with γ = 1 and never let the values settle.
    reach, ends = _reachable(mdp, moves, ~forbidden)
    if gamma == 1.0 and not ends:
        return None  # nothing ends the episode: every walk goes on for ever, undiscounted
    v = np.zeros(mdp.n_states)
    for _ in range(MAX_SWEEPS):
        ahead = np.where(moves.terminated, 0.0, v[moves.next_state])
        # With γ = 0 the future counts for nothing, even a state with no move left (0·−∞).
        q = moves.reward + (gamma * ahead if gamma > 0 else 0.0)
        q[forbidden] = -np.inf
        new = q.max(axis=1)
        new[done] = 0.0
        if _settled(new[reach], v[reach]):
            break
        v = new
    else:
        return None
    if not np.isfinite(new[mdp.start_state]):
        return None
    return greedy_rollout(mdp, soonest_first(mdp, optimal_action_mask(q)), exact=True)


def _reachable(
    mdp: TabularMDP, moves: Moves, allowed: NDArray[np.bool_]
) -> tuple[NDArray[np.bool_], bool]:
    """The states the ``allowed`` moves reach from the start, and whether any of them ends."""
    reach = np.zeros(mdp.n_states, dtype=bool)
    reach[mdp.start_state] = True
    queue, ends = deque([mdp.start_state]), False
    while queue:
        state = queue.popleft()
        for action in np.flatnonzero(allowed[state]):
            if moves.terminated[state, action]:
                ends = True
                continue
            there = int(moves.next_state[state, action])
            if not reach[there]:
                reach[there] = True
                queue.append(there)
    return reach, ends


def _settled(new: NDArray[np.float64], old: NDArray[np.float64]) -> bool:
    finite = np.isfinite(new)
    if not np.array_equal(finite, np.isfinite(old)):
        return False
    return float(np.abs(new[finite] - old[finite]).max(initial=0.0)) <= 1e-10


def ties(value: float, other: float) -> bool:
    """Two returns equally good, within the tolerance the optimal moves are told apart by."""
    return abs(value - other) <= TIE_TOLERANCE * max(1.0, abs(value), abs(other))


@dataclass(frozen=True)
class DangerThreshold:
    """d*: where the best safe route and the best route through danger are equally good.

    Below ``danger`` the best robot keeps off danger (every route through danger is worth
    less than ``safe``); at exactly ``danger`` the two tie; above it a route through
    danger is worth more.
    """

    danger: float
    """d*, the danger reward of the tie."""
    safe: Rollout
    """The walk the best robot takes below d*, with danger moves forbidden."""
    safe_return: float
    """Its discounted return (the same whatever the danger reward: it never pays it)."""


def danger_threshold(world: World, gamma: float) -> DangerThreshold | None:
    """The danger reward d* at which a safe route and a route through danger tie.

    Exact, by Dinkelbach's method: start at the table's own danger reward d, where some
    best route goes through danger; that route's return is ``A + d·B``, and it ties with
    the best safe return ``V_safe`` (value iteration with danger moves forbidden) at
    ``d' = (V_safe − A) / B``. Solve again at ``d'``: if the best route there is worth no
    more than ``V_safe``, d' is d*; else that route steps on danger less (a flatter line,
    still above ``V_safe`` at d') and meets it lower down, at the next d'. Each step is
    exact arithmetic on a route's rewards, and there are finitely many routes.

    Only for a world whose moves go where they are aimed and where, under its own table,
    some best route steps on danger on its way to where the episode ends (the best robot
    goes through danger, or may: a tie); d* is then at or below the table's danger
    reward. ``None`` otherwise, or when no safe route exists.
    """
    mdp = world.mdp()
    if not is_deterministic(mdp):
        return None
    moves = intended(mdp)
    safe = best_without(mdp, gamma, moves.event == Event.DANGER)
    safe_return = None if safe is None else discounted(safe, gamma)
    if safe is None or safe_return is None:
        return None
    try:
        best = value_iteration(world, gamma=gamma).optimal_actions()
    except ConvergenceError:
        return None
    if not any(crossed for _, crossed in endings_along(mdp, best)):
        return None
    slope = (
        intended(_with_danger(world, 1.0).mdp()).reward
        - intended(_with_danger(world, 0.0).mdp()).reward
    )
    danger = world.rewards.danger
    # Each new line is less steep than the last, so no route comes back: a few rounds do.
    for _ in range(mdp.n_states * mdp.n_actions + 1):
        try:
            walk = soonest_walk(_with_danger(world, danger), gamma)
        except ConvergenceError:
            return None
        worth = discounted(walk, gamma)
        steep = discounted(
            walk, gamma, [slope[s, a] for s, a in zip(walk.states[:-1], walk.actions, strict=True)]
        )
        if worth is None or steep is None:
            return None
        if steep > 0 and not ties(worth, safe_return) and worth > safe_return:
            lower = (safe_return - (worth - danger * steep)) / steep
            if lower < danger:
                danger = lower
                continue
        return DangerThreshold(_short_decimal(danger), safe, safe_return)
    return None


def _with_danger(world: World, danger: float) -> World:
    return world.replace(rewards=replace(world.rewards, danger=danger))


def _short_decimal(value: float) -> float:
    # A route's arithmetic leaves float noise (−0.9999999999999998 for −1); ties are told
    # within TIE_TOLERANCE, so a value that close to a short decimal is that decimal.
    short = round(value, 6)
    return short if abs(short - value) <= TIE_TOLERANCE * max(1.0, abs(value)) else value
