"""The tabular TD learners' inner loop, written once for two engines.

Everything here is plain Python over flat sequences (index ``(s * n_actions + a) *
n_outcomes + k``) and small integers, so the same source runs under CPython on lists (the
``python`` backend) and compiled by numba on arrays (the ``numba`` backend, see
:mod:`rewardlab.engine`), giving bit-identical results for the same seed.

Random numbers come from a NumPy ``Generator`` in blocks: ``buf`` holds uniforms in
[0, 1) and ``at`` is the next unused one, so a draw is ``u = buf[at]`` then ``at += 1``.
Before each step the kernel makes sure at least :data:`DRAWS_PER_STEP` are left
(:func:`top_up` moves the unused ones to the front and draws the rest), so the helpers
never need the generator. Integers are made from uniforms (``int(u * n)``), and the
numbers are used in exactly the generator's order, so both engines consume one stream.

The helpers take ``at`` and hand back the advanced position: numba keeps it in a
register, and passing the generator or a one-element cursor array into every helper made
the compiled loop several times slower (measured: about 13 M against 60 M steps/s).

Each rule is written once, here: the start draw (:func:`draw_start`), the outcome draw
(:func:`draw_outcome`), the behaviour policy (:func:`pick_action`) and the update with
each learner's target (:func:`td_update`). :func:`td_kernel` runs whole episodes on a
model; the ``env.step`` loop (:mod:`rewardlab.agents.gym_loop`) and Monte Carlo
(:mod:`rewardlab.agents.monte_carlo`) call the same helpers step by step.

The kernel's inputs come in three groups (docs/architecture.md, "The engine"):
:class:`WorldArrays` (the model, read only), :class:`LearnerSettings` (the algorithm and
its hyper-parameters, with one ε per episode) and :class:`RunArrays` (the Q-table, the
per-episode curves, the trace and the random block, all written in place).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple


class WorldArrays(NamedTuple):
    """The model as flat sequences, index ``(s * n_actions + a) * n_outcomes + k``."""

    next_state: Any
    cum_prob: Any
    """Cumulative outcome probabilities per (s, a): an outcome is drawn by one uniform."""
    reward: Any
    terminated: Any
    ending: Any
    """How each outcome ends the episode, an ``Ending`` code (``TabularMDP.endings``; 0: it
    goes on)."""
    n_states: int
    n_actions: int
    n_outcomes: int
    start_state: int
    """The start state, or −1 when it is drawn from ``start_cum`` each episode."""
    start_cum: Any


class LearnerSettings(NamedTuple):
    """Which learner runs, and with which hyper-parameters."""

    algo: int
    """:data:`Q_LEARNING`, :data:`SARSA`, :data:`EXPECTED_SARSA` or :data:`DOUBLE_Q`."""
    epsilons: Any
    """The ε of every episode of the run."""
    softmax: bool
    temperature: float
    alpha: float
    gamma: float
    max_steps: int


class RunArrays(NamedTuple):
    """Everything a run writes: the Q-table, one entry per episode, the trace, the random block.

    ``q`` is flat, ``n_states * n_actions`` long; for Double Q it holds three such tables
    one after another, Q_A, Q_B and their sum (which the behaviour policy reads), and the
    tables are addressed by offset rather than by swapping arrays, which numba compiles
    into a much slower loop.
    """

    q: Any
    returns: Any
    lengths: Any
    endings: Any
    """How each episode ended, an ``Ending`` code (0: the time limit cut it off)."""
    explored: Any
    """How many of each episode's moves were random ones (the ε coin said explore; for
    softmax, a move that is not a best one)."""
    trace_ints: Any
    """:data:`TRACE_INTS` integers per recorded update."""
    trace_floats: Any
    """:data:`TRACE_FLOATS` numbers per recorded update."""
    buf: Any
    """The block of uniforms (see the module docstring)."""


Q_LEARNING = 0
SARSA = 1
EXPECTED_SARSA = 2
DOUBLE_Q = 3

TRACE_INTS = 11
"""Per recorded update: episode, step, state, action, next_state, terminated, choice (see
:data:`GREEDY`), k, the next action its future valued (SARSA's move, Double Q's best; −1),
that next action's choice, and the table it updated (Double Q: 0 for A, 1 for B)."""

GREEDY = 0
"""The move was a best one, chosen greedily (ties broken at random)."""
RANDOM = 1
"""The move was random (the ε coin said explore) and not a best one; for softmax, any move
that is not a best one."""
RANDOM_BEST = 2
"""The move was random, and it happened to be a best one anyway."""
TRACE_FLOATS = 5
"""Per recorded update: reward, old_q, future, target, new_q."""

RNG_BLOCK = 4096
DRAWS_PER_STEP = 8
"""Uniforms kept ready before a step, which uses at most 5: the ε test and the random or
tie-broken action, the outcome, then Double Q's coin and tie-break or SARSA's next
action (two more)."""


def top_up(buf: Any, at: int, rng: Any) -> int:
    """Keep the unused uniforms ``buf[at:]``, refill the rest of the block, return 0.

    (numba swaps in an array version.)
    """
    rest = len(buf) - at
    buf[:rest] = buf[at:]
    buf[rest:] = rng.random(at).tolist()
    return 0


def pick_greedy(q: Any, base: int, n_actions: int, buf: Any, at: int) -> tuple[int, int]:
    """The best action at ``q[base : base + n_actions]``, ties broken uniformly at random.

    Returns ``(action, at)``; a uniform is drawn only when there is a tie.
    """
    best = q[base]
    best_action = 0
    count = 1
    for a in range(1, n_actions):
        value = q[base + a]
        if value > best:
            best = value
            best_action = a
            count = 1
        elif value == best:
            count += 1
    if count > 1:
        pick = int(buf[at] * count)
        at += 1
        for a in range(n_actions):
            if q[base + a] == best:
                if pick == 0:
                    best_action = a
                    break
                pick -= 1
    return best_action, at


def pick_action(
    q: Any,
    base: int,
    n_actions: int,
    epsilon: float,
    softmax: bool,
    temperature: float,
    buf: Any,
    at: int,
) -> tuple[int, int, int]:
    """Behaviour policy: ε-greedy (or softmax). Returns ``(action, choice, at)``.

    ``choice`` is :data:`GREEDY`, :data:`RANDOM` or :data:`RANDOM_BEST` (a random move that
    happened to be a best one). Nothing more is drawn to tell them apart.
    """
    if softmax:
        top = best_value(q, base, n_actions)
        total = 0.0
        for a in range(n_actions):
            total += math.exp((q[base + a] - top) / temperature)
        u = buf[at] * total
        at += 1
        acc = 0.0
        action = n_actions - 1
        for a in range(n_actions):
            acc += math.exp((q[base + a] - top) / temperature)
            if u < acc:
                action = a
                break
        choice = RANDOM if q[base + action] < top else GREEDY
    else:
        u = buf[at]
        at += 1
        if u < epsilon:
            action = int(buf[at] * n_actions)
            at += 1
            choice = RANDOM if q[base + action] < best_value(q, base, n_actions) else RANDOM_BEST
        else:
            action, at = pick_greedy(q, base, n_actions, buf, at)
            choice = GREEDY
    return action, choice, at


def best_value(q: Any, base: int, n_actions: int) -> float:
    """``max_a Q(s, a)``."""
    top = q[base]
    for a in range(1, n_actions):
        value = q[base + a]
        if value > top:
            top = value
    return top  # type: ignore[no-any-return]


def expected_value(
    q: Any, base: int, n_actions: int, epsilon: float, softmax: bool, temperature: float
) -> float:
    """``Σ_a π(a|s) Q(s, a)`` under the behaviour policy (ε-greedy or softmax)."""
    top = best_value(q, base, n_actions)
    if softmax:
        total = 0.0
        weighted = 0.0
        for a in range(n_actions):
            weight = math.exp((q[base + a] - top) / temperature)
            total += weight
            weighted += weight * q[base + a]
        return weighted / total
    mean = 0.0
    for a in range(n_actions):
        mean += q[base + a]
    # Every tied best action has value `top`, so the greedy share is worth (1 − ε)·top.
    return epsilon * (mean / n_actions) + (1.0 - epsilon) * top


def draw_start(
    start_state: int, start_cum: Any, n_states: int, buf: Any, at: int
) -> tuple[int, int]:
    """The episode's first state: ``start_state``, or drawn from ``start_cum`` when it is −1."""
    if start_state >= 0:
        return start_state, at
    u = buf[at]
    at += 1
    state = 0
    while state < n_states - 1 and u >= start_cum[state]:
        state += 1
    return state, at


def draw_outcome(
    cum_prob: Any, outcome: int, n_outcomes: int, buf: Any, at: int
) -> tuple[int, int]:
    """Which outcome ``k`` a move has (no uniform is drawn when there is only one)."""
    k = 0
    if n_outcomes > 1:
        u = buf[at]
        at += 1
        while k < n_outcomes - 1 and u >= cum_prob[outcome + k]:
            k += 1
    return k, at


def td_update(
    algo: int,
    q: Any,
    n_pairs: int,
    index: int,
    r: float,
    ended: bool,
    next_base: int,
    n_actions: int,
    epsilon: float,
    softmax: bool,
    temperature: float,
    alpha: float,
    gamma: float,
    buf: Any,
    at: int,
) -> tuple[float, float, float, float, int, int, int, int, int]:
    """One TD update of ``Q(s, a)`` (``index = s * n_actions + a``) after reward ``r``.

    ``Q(s,a) ← Q(s,a) + α [r + γ·future − Q(s,a)]``; only ``future`` differs between
    the learners: ``max_a' Q(s',a')`` (Q-learning), ``Q(s',a')`` for the action actually
    taken next (SARSA, which chooses that action here), ``Σ π(a'|s') Q(s',a')`` (Expected
    SARSA), or the other table's value of this table's best action (Double Q, which
    updates one of its two tables, picked by a fair coin). After a terminal step there is
    no future. ``next_base`` is ``s' * n_actions``.

    Returns ``(old_q, future, target, new_q, next_action, next_choice, valued, table, at)``;
    ``next_action`` is SARSA's chosen next action (−1 for the others) and ``next_choice``
    how it was chosen; ``valued`` the next action whose value is the future (SARSA's, or
    Double Q's best in the updated table; −1 for the others) and ``table`` the table
    updated (Double Q: 0 for A, 1 for B).
    """
    next_action = -1
    next_choice = GREEDY
    valued = -1
    table = 0
    if algo == DOUBLE_Q:
        if buf[at] >= 0.5:
            table = n_pairs
        at += 1
    if ended:
        future = 0.0
    elif algo == Q_LEARNING:
        future = best_value(q, next_base, n_actions)
    elif algo == SARSA:
        next_action, next_choice, at = pick_action(
            q, next_base, n_actions, epsilon, softmax, temperature, buf, at
        )
        valued = next_action
        future = q[next_base + next_action]
    elif algo == EXPECTED_SARSA:
        future = expected_value(q, next_base, n_actions, epsilon, softmax, temperature)
    else:
        # Double Q: this table picks the best next action, the other one values it.
        valued, at = pick_greedy(q, table + next_base, n_actions, buf, at)
        future = q[n_pairs - table + next_base + valued]
    target = r + gamma * future  # future is 0.0 after a terminal step, so this is r
    old = q[table + index]
    new = old + alpha * (target - old)
    q[table + index] = new
    if algo == DOUBLE_Q:
        q[2 * n_pairs + index] = q[index] + q[n_pairs + index]
    return old, future, target, new, next_action, next_choice, valued, table // n_pairs, at


def td_kernel(
    world: WorldArrays,
    learner: LearnerSettings,
    run: RunArrays,
    rng: Any,
    at: int,
    first: int,
    last: int,
    recorded: int,
) -> tuple[int, int]:
    """Train episodes ``first`` to ``last − 1`` of a run, writing ``run`` in place.

    Each step: the behaviour policy picks an action (:func:`pick_action`), the model
    draws its outcome (:func:`draw_outcome`) and :func:`td_update` moves ``Q(s, a)``
    toward the learner's target. Per-episode results go to ``run.returns``, ``lengths``,
    ``endings`` (how the episode ended) and ``explored``; updates are recorded
    in ``run.trace_ints``/``trace_floats`` while there is room, after the ``recorded``
    already there. Returns the new ``recorded`` and the position ``at`` in the random
    block, so a long run can be done in chunks that add up to exactly the same run.
    """
    (
        next_state,
        cum_prob,
        reward,
        terminated,
        ending,
        n_states,
        n_actions,
        n_outcomes,
        start_state,
        start_cum,
    ) = world
    algo, epsilons, softmax, temperature, alpha, gamma, max_steps = learner
    q, returns, lengths, endings, explored, trace_ints, trace_floats, buf = run
    n_pairs = n_states * n_actions
    low = len(buf) - DRAWS_PER_STEP
    trace_capacity = len(trace_ints) // TRACE_INTS
    behaviour = 2 * n_pairs if algo == DOUBLE_Q else 0
    for episode in range(first, last):
        epsilon = epsilons[episode]
        if at > low:
            at = top_up(buf, at, rng)
        state, at = draw_start(start_state, start_cum, n_states, buf, at)
        action = -1
        choice = GREEDY
        total = 0.0
        steps = 0
        how = 0
        explored_steps = 0
        while steps < max_steps:
            if at > low:
                at = top_up(buf, at, rng)
            if action < 0:
                action, choice, at = pick_action(
                    q,
                    behaviour + state * n_actions,
                    n_actions,
                    epsilon,
                    softmax,
                    temperature,
                    buf,
                    at,
                )
            if choice != GREEDY:
                explored_steps += 1
            index = state * n_actions + action
            outcome = index * n_outcomes
            k = 0
            if n_outcomes > 1:
                # Checked here as well as inside: CPython saves a call per deterministic step.
                k, at = draw_outcome(cum_prob, outcome, n_outcomes, buf, at)
            following = next_state[outcome + k]
            r = reward[outcome + k]
            ended = terminated[outcome + k]
            total += r
            steps += 1
            old, future, target, new, next_action, next_choice, valued, table, at = td_update(
                algo,
                q,
                n_pairs,
                index,
                r,
                ended,
                following * n_actions,
                n_actions,
                epsilon,
                softmax,
                temperature,
                alpha,
                gamma,
                buf,
                at,
            )
            if recorded < trace_capacity:
                at_int = recorded * TRACE_INTS
                trace_ints[at_int] = episode
                trace_ints[at_int + 1] = steps - 1
                trace_ints[at_int + 2] = state
                trace_ints[at_int + 3] = action
                trace_ints[at_int + 4] = following
                trace_ints[at_int + 5] = 1 if ended else 0
                trace_ints[at_int + 6] = choice
                trace_ints[at_int + 7] = k
                trace_ints[at_int + 8] = valued
                trace_ints[at_int + 9] = next_choice
                trace_ints[at_int + 10] = table
                at_float = recorded * TRACE_FLOATS
                trace_floats[at_float] = r
                trace_floats[at_float + 1] = old
                trace_floats[at_float + 2] = future
                trace_floats[at_float + 3] = target
                trace_floats[at_float + 4] = new
                recorded += 1
            if ended:
                how = ending[outcome + k]
                break
            state = following
            action = next_action
            choice = next_choice
        returns[episode] = total
        lengths[episode] = steps
        endings[episode] = how
        explored[episode] = explored_steps
    return recorded, at
