"""The kernel's helpers called directly, on lists, against numbers worked out independently.

Each helper is a plain function of its inputs and a block of uniforms ``buf`` read from
``at``, so a hand-picked ``buf`` makes every draw exact: which outcome, start state, tied
action or softmax action a given uniform selects, and how many uniforms were used. The
references are the textbook formulas (NumPy's cumulative sums, a softmax computed in one
line), sharing no code with the kernel.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from rewardlab.engine import kernel
from rewardlab.engine.kernel import (
    DOUBLE_Q,
    EXPECTED_SARSA,
    Q_LEARNING,
    RANDOM,
    RANDOM_BEST,
    SARSA,
    best_value,
    draw_outcome,
    draw_start,
    expected_value,
    pick_action,
    pick_greedy,
    td_update,
    top_up,
)

# ---------------------------------------------------------------- draw_outcome


def reference_outcome(probs: list[float], u: float) -> int:
    """The outcome a uniform picks: the first whose cumulative probability exceeds it."""
    return int(np.searchsorted(np.cumsum(probs), u, side="right"))


@pytest.mark.parametrize("u", [0.0, 0.3, 0.7999, 0.8, 0.85, 0.8999, 0.9, 0.95, 0.99999])
def test_draw_outcome_picks_the_first_outcome_whose_cumulative_probability_exceeds_u(
    u: float,
) -> None:
    probs = [0.8, 0.1, 0.1]
    # Two pairs' outcomes side by side; the second pair starts at index 3.
    cum = [0.5, 1.0, 1.0, *np.cumsum(probs).tolist()]
    k, at = draw_outcome(cum, 3, 3, [0.0, u, 0.0], 1)
    assert k == reference_outcome(probs, u)
    assert at == 2  # exactly one uniform used


def test_draw_outcome_never_picks_an_outcome_of_probability_zero() -> None:
    # Cumulative [0, 0.5, 0.5, 1]: outcomes 0 and 2 cannot happen.
    cum = [0.0, 0.5, 0.5, 1.0]
    picked = {draw_outcome(cum, 0, 4, [u], 0)[0] for u in np.linspace(0, 1, 101)[:-1]}
    assert picked == {1, 3}


def test_draw_outcome_stays_in_range_when_rounding_leaves_the_total_below_one() -> None:
    cum = [0.3, 0.9999999999]
    assert draw_outcome(cum, 0, 2, [0.99999999999], 0) == (1, 1)


def test_draw_outcome_of_a_certain_move_uses_no_uniform() -> None:
    assert draw_outcome([1.0], 0, 1, [0.99], 0) == (0, 0)


# ---------------------------------------------------------------- draw_start


@pytest.mark.parametrize(
    ("u", "state"), [(0.0, 1), (0.2, 1), (0.4999, 1), (0.5, 3), (0.7, 3), (0.99999, 3)]
)
def test_draw_start_follows_the_start_distribution(u: float, state: int) -> None:
    # Start probabilities (0, 0.5, 0, 0.5): states 0 and 2 never start an episode.
    start_cum = np.cumsum([0.0, 0.5, 0.0, 0.5]).tolist()
    assert draw_start(-1, start_cum, 4, [0.0, u], 1) == (state, 2)


def test_draw_start_of_a_uniform_start_matches_the_reference() -> None:
    probs = [0.25, 0.25, 0.25, 0.25]
    start_cum = np.cumsum(probs).tolist()
    for u in np.linspace(0, 1, 41)[:-1]:
        assert draw_start(-1, start_cum, 4, [u], 0) == (reference_outcome(probs, u), 1)


def test_draw_start_stays_in_range_when_rounding_leaves_the_total_below_one() -> None:
    assert draw_start(-1, [0.5, 0.9999999999], 2, [0.99999999999], 0) == (1, 1)


@pytest.mark.parametrize("start", [0, 2])
def test_a_fixed_start_uses_no_uniform(start: int) -> None:
    assert draw_start(start, [0.0, 0.0, 1.0], 3, [0.0], 0) == (start, 0)


# ---------------------------------------------------------------- pick_greedy, best_value


@pytest.mark.parametrize(("u", "action"), [(0.0, 1), (0.33, 1), (0.34, 2), (0.66, 2), (0.67, 4)])
def test_ties_are_broken_uniformly_with_one_uniform(u: float, action: int) -> None:
    q = [9.0, 1.0, 3.0, 3.0, 2.0, 3.0]  # state 1 of 5 actions: best 3 at actions 1, 2 and 4
    assert pick_greedy(q, 1, 5, [u], 0) == (action, 1)


def test_a_single_best_action_uses_no_uniform() -> None:
    assert pick_greedy([0.0, -1.0, 2.0, 1.0], 0, 4, [0.9], 0) == (2, 0)
    assert pick_greedy([5.0, -1.0, 2.0, 1.0], 0, 4, [0.9], 0) == (0, 0)
    assert best_value([9.0, -3.0, -1.0, -2.0], 1, 3) == -1.0
    assert best_value([9.0, -1.0, -3.0, -2.0], 1, 3) == -1.0


# ---------------------------------------------------------------- pick_action


def softmax(q: list[float], temperature: float) -> NDArray[np.float64]:
    z = np.exp(np.array(q) / temperature)
    return np.asarray(z / z.sum(), dtype=np.float64)


@pytest.mark.parametrize("temperature", [0.5, 2.0])
def test_softmax_picks_actions_with_the_softmax_probabilities(temperature: float) -> None:
    # A grid of uniforms picks action a on a share of it equal to its probability (up to
    # the grid's spacing: each boundary moves a count by one point), and explored marks
    # the actions that are not the best.
    q = [0.0, 3.0, 1.0, 3.5, 2.0]  # state 1's row: values 3, 1, 3.5, 2 (best 3.5, not 0)
    row = q[1:]
    grid = (np.arange(4000) + 0.5) / 4000
    counts = np.zeros(4)
    for u in grid:
        action, explored, at = pick_action(q, 1, 4, 0.0, True, temperature, [0.0, u], 1)
        assert at == 2
        assert explored == (0 if action == 2 else 1)
        counts[action] += 1
    np.testing.assert_allclose(counts / len(grid), softmax(row, temperature), atol=2 / 4000)


def test_a_uniform_on_a_softmax_boundary_picks_the_next_action() -> None:
    # Two equal values: weights 1 and 1, total 2; u = 0.5 lands exactly on 1, the first
    # boundary, and goes past it, as draw_outcome's u ≥ cumulative probability does.
    assert pick_action([0.0, 0.0], 0, 2, 0.0, True, 1.0, [0.5], 0) == (1, 0, 1)
    assert pick_action([0.0, 0.0], 0, 2, 0.0, True, 1.0, [0.4999], 0) == (0, 0, 1)


def test_softmax_takes_the_last_action_when_rounding_leaves_u_above_the_total() -> None:
    action, explored, at = pick_action([0.0, 0.0], 0, 2, 0.0, True, 1.0, [1.0], 0)
    assert (action, explored, at) == (1, 0, 1)


def test_epsilon_greedy_explores_below_epsilon_with_a_second_uniform() -> None:
    q = [0.0, 5.0, 1.0]
    # u = 0.25 < ε = 0.3: random action int(0.7 · 3) = 2, two uniforms used.
    assert pick_action(q, 0, 3, 0.3, False, 1.0, [0.25, 0.7], 0) == (2, 1, 2)
    # u = 0.3 is not below ε: greedy, no tie, one uniform.
    assert pick_action(q, 0, 3, 0.3, False, 1.0, [0.3, 0.7], 0) == (1, 0, 1)
    # A random action that happens to be the greedy one is said to be so (RANDOM_BEST), and
    # telling them apart draws nothing more.
    assert pick_action(q, 0, 3, 0.3, False, 1.0, [0.1, 0.4], 0) == (1, RANDOM_BEST, 2)
    assert (RANDOM, RANDOM_BEST) == (1, 2)
    # A tie: a random move onto either of the tied best actions is one of the best.
    tied = [5.0, 5.0, 1.0]
    assert pick_action(tied, 0, 3, 0.3, False, 1.0, [0.1, 0.0], 0) == (0, RANDOM_BEST, 2)
    assert pick_action(tied, 0, 3, 0.3, False, 1.0, [0.1, 0.5], 0) == (1, RANDOM_BEST, 2)
    assert pick_action(tied, 0, 3, 0.3, False, 1.0, [0.1, 0.9], 0) == (2, RANDOM, 2)


# ---------------------------------------------------------------- expected_value


@pytest.mark.parametrize("temperature", [0.5, 1.0, 3.0])
def test_expected_value_under_softmax_is_the_softmax_average(temperature: float) -> None:
    q = [7.0, -1.0, 2.0, 4.0]
    row = q[1:]
    expected = float(softmax(row, temperature) @ np.array(row))
    got = expected_value(q, 1, 3, 0.0, True, temperature)
    assert got == pytest.approx(expected, rel=1e-12)


def test_softmax_stays_exact_for_values_too_large_to_exponentiate() -> None:
    # exp(800) overflows; the kernel subtracts the best value first, as the formula allows.
    q = [800.0, 799.0, 790.0]
    probs = softmax([0.0, -1.0, -10.0], 1.0)  # the same probabilities, shifted by 800
    assert expected_value(q, 0, 3, 0.0, True, 1.0) == pytest.approx(float(probs @ q), rel=1e-12)
    assert pick_action(q, 0, 3, 0.0, True, 1.0, [0.5], 0) == (0, 0, 1)
    assert pick_action(q, 0, 3, 0.0, True, 1.0, [0.99], 0) == (1, 1, 1)


@pytest.mark.parametrize("epsilon", [0.0, 0.2, 1.0])
def test_expected_value_under_epsilon_greedy(epsilon: float) -> None:
    # Best 4 (twice): ε spread over four actions, 1 − ε on the best value.
    q = [4.0, -1.0, 4.0, 1.0]
    expected = epsilon * (8.0 / 4) + (1 - epsilon) * 4.0
    assert expected_value(q, 0, 4, epsilon, False, 1.0) == pytest.approx(expected, abs=1e-12)


# ---------------------------------------------------------------- td_update

Q_TABLE = [1.0, 2.0, 0.5, -1.0, 3.0, 3.0]  # 3 states × 2 actions


@pytest.mark.parametrize("algo", [Q_LEARNING, SARSA, EXPECTED_SARSA])
def test_a_terminal_step_has_no_future(algo: int) -> None:
    q = list(Q_TABLE)
    old, future, target, new, next_action, _, valued, table, at = td_update(
        algo, q, 6, 1, 5.0, True, 4, 2, 0.1, False, 1.0, 0.5, 0.9, [0.0, 0.0], 0
    )
    assert (old, future, target, new) == (2.0, 0.0, 5.0, 2.0 + 0.5 * 3.0)
    assert q == [1.0, 3.5, 0.5, -1.0, 3.0, 3.0]
    assert next_action == -1 and valued == -1 and table == 0 and at == 0


def test_q_learning_targets_the_best_next_value() -> None:
    q = list(Q_TABLE)
    result = td_update(Q_LEARNING, q, 6, 0, 1.0, False, 2, 2, 0.1, False, 1.0, 0.5, 0.9, [0.0], 0)
    # future = max(0.5, −1) = 0.5; target = 1 + 0.9·0.5 = 1.45; new = 1 + 0.5·0.45.
    assert result == pytest.approx((1.0, 0.5, 1.45, 1.225, -1, 0, -1, 0, 0), abs=1e-15)
    assert q[0] == result[3]


def test_sarsa_targets_the_next_action_it_picks() -> None:
    q = list(Q_TABLE)
    # ε = 0.5, u = 0.2 explores: action int(0.9 · 2) = 1 of state 1, worth −1.
    result = td_update(SARSA, q, 6, 0, 1.0, False, 2, 2, 0.5, False, 1.0, 0.5, 0.9, [0.2, 0.9], 0)
    target = 1.0 + 0.9 * -1.0
    # It is a random move, not a best one (RANDOM), and the future values that move (1).
    assert result == (1.0, -1.0, target, 1.0 + 0.5 * (target - 1.0), 1, RANDOM, 1, 0, 2)


def test_expected_sarsa_targets_the_policy_average() -> None:
    q = list(Q_TABLE)
    result = td_update(
        EXPECTED_SARSA, q, 6, 0, 1.0, False, 2, 2, 0.5, False, 1.0, 0.5, 0.9, [0.0], 0
    )
    future = 0.5 * (0.5 + -1.0) / 2 + 0.5 * 0.5  # ε·mean + (1 − ε)·max
    assert result[1] == pytest.approx(future, abs=1e-15)
    assert result[2] == pytest.approx(1.0 + 0.9 * future, abs=1e-15)
    assert result[4:] == (-1, 0, -1, 0, 0)


@pytest.mark.parametrize(("coin", "table"), [(0.49, "A"), (0.5, "B")])
def test_double_q_updates_the_table_its_coin_picks(coin: float, table: str) -> None:
    n_pairs = 4  # 2 states × 2 actions; tables A, B and their sum
    a_table = [0.0, 0.25, 1.0, 2.0]
    b_table = [0.0, 0.75, 5.0, 3.0]
    q = a_table + b_table + [x + y for x, y in zip(a_table, b_table, strict=True)]
    # The updating table picks the best next action of state 1, the other one values it.
    best, other = (a_table, b_table) if table == "A" else (b_table, a_table)
    best_next = int(np.argmax(best[2:4]))
    future = other[2 + best_next]
    # Update pair 1 (state 0, action 1) after reward 1.
    result = td_update(DOUBLE_Q, q, n_pairs, 1, 1.0, False, 2, 2, 0.0, False, 1.0, 0.5, 0.9,
                       [coin], 0)  # fmt: skip
    target = 1.0 + 0.9 * future
    old = best[1]
    new = old + 0.5 * (target - old)
    # The future values the updating table's best next action; the table is said (A 0, B 1).
    assert result == (old, future, target, new, -1, 0, best_next, "AB".index(table), 1)
    updated, kept = (q[1], q[n_pairs + 1]) if table == "A" else (q[n_pairs + 1], q[1])
    assert (updated, kept) == (new, other[1])
    assert q[2 * n_pairs + 1] == new + other[1]  # the sum table follows
    assert q[2 * n_pairs : 2 * n_pairs + 4] == [0.0, new + other[1], 6.0, 5.0]


def test_sarsa_and_expected_sarsa_follow_softmax_when_it_is_the_policy() -> None:
    # State 1's row is (0.5, −1): at τ = 1 softmax picks action 1 for u ≥ 0.8176, where
    # ε-greedy with ε = 0 would take action 0.
    probs = softmax([0.5, -1.0], 1.0)
    assert probs[0] < 0.9
    sarsa = td_update(SARSA, list(Q_TABLE), 6, 0, 1.0, False, 2, 2, 0.0, True, 1.0, 0.5, 0.9,
                      [0.9], 0)  # fmt: skip
    assert sarsa[1] == -1.0 and sarsa[4:] == (1, RANDOM, 1, 0, 1)
    expected = td_update(EXPECTED_SARSA, list(Q_TABLE), 6, 0, 1.0, False, 2, 2, 0.0, True, 1.0,
                         0.5, 0.9, [0.9], 0)  # fmt: skip
    assert expected[1] == pytest.approx(float(probs @ [0.5, -1.0]), rel=1e-12)


# ---------------------------------------------------------------- top_up


def test_top_up_keeps_the_unused_uniforms_and_refills_the_rest_from_the_generator() -> None:
    buf = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]
    at = top_up(buf, 5, np.random.default_rng(7))
    fresh = np.random.default_rng(7).random(5).tolist()
    assert at == 0
    assert buf == [0.6, 0.7, 0.8, *fresh]


def test_the_constants_the_stream_depends_on() -> None:
    assert (kernel.RNG_BLOCK, kernel.DRAWS_PER_STEP) == (4096, 8)
    assert (kernel.Q_LEARNING, kernel.SARSA, kernel.EXPECTED_SARSA, kernel.DOUBLE_Q) == (
        0,
        1,
        2,
        3,
    )
