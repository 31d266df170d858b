"""The grid world's rules, exactly as the chapter's reward table (8.5) states them."""

from __future__ import annotations

import numpy as np
import pytest

import rewardlab as rl
from rewardlab.envs.mdp import Event

UP, RIGHT, DOWN, LEFT = (int(a) for a in rl.Action)


def outcome(
    world: rl.GridWorld, state: int, action: int, k: int = 0
) -> tuple[int, float, bool, Event]:
    mdp = world.mdp()
    assert mdp.event is not None  # a grid world labels every outcome
    return (
        int(mdp.next_state[state, action, k]),
        float(mdp.reward[state, action, k]),
        bool(mdp.terminated[state, action, k]),
        Event(int(mdp.event[state, action, k])),
    )


def test_the_chapter_reward_table() -> None:
    world = rl.GridWorld.from_text("S . X\n# . G")
    assert outcome(world, 0, RIGHT) == (1, -1.0, False, Event.MOVE)
    assert outcome(world, 0, UP) == (0, -5.0, False, Event.WALL)  # the edge
    assert outcome(world, 0, DOWN) == (0, -5.0, False, Event.WALL)  # a wall cell
    assert outcome(world, 1, RIGHT) == (2, -10.0, False, Event.DANGER)  # danger, carry on
    assert outcome(world, 4, RIGHT) == (5, 10.0, True, Event.GOAL)


def test_danger_can_end_the_episode_or_send_the_robot_back() -> None:
    text = "S . X\n. . G"
    assert outcome(rl.GridWorld.from_text(text, danger="end"), 1, RIGHT) == (
        2,
        -10.0,
        True,
        Event.DANGER,
    )
    assert outcome(rl.GridWorld.from_text(text, danger="restart"), 1, RIGHT) == (
        0,
        -10.0,
        False,
        Event.DANGER,
    )


def test_rewards_are_editable() -> None:
    rewards = rl.Rewards(goal=5, step=-2, wall=-3, danger=-7)
    world = rl.GridWorld.from_text("S X G", rewards=rewards)
    assert outcome(world, 0, UP)[1] == -3.0
    assert outcome(world, 0, RIGHT)[1] == -7.0
    assert outcome(world, 1, RIGHT)[1] == 5.0
    assert rl.load_map("chapter", rewards=rewards).rewards == rewards


def test_slip_sends_the_robot_sideways_half_each_way() -> None:
    world = rl.GridWorld.from_text(". . .\n. S .\n. . G", slip=0.2)
    mdp = world.mdp()
    assert mdp.prob[4, UP].tolist() == pytest.approx([0.8, 0.1, 0.1])
    assert sorted(int(s) for s in mdp.next_state[4, UP]) == [1, 3, 5]  # up, left, right
    assert mdp.slipped is not None
    assert mdp.slipped[4, UP].tolist() == [False, True, True]


def test_shaping_rewards_moving_closer() -> None:
    text = "S . . G"
    naive = rl.GridWorld.from_text(text, shaping="closer")
    assert outcome(naive, 0, RIGHT)[1] == -1.0 + 1.0
    assert outcome(naive, 1, LEFT)[1] == -1.0
    potential = rl.GridWorld.from_text(text, shaping="potential", shaping_gamma=0.9)
    # Φ = −distance: from 3 to 2 steps away the bonus is 0.9·(−2) − (−3) = 1.2.
    assert outcome(potential, 0, RIGHT)[1] == pytest.approx(-1.0 + 1.2)
    assert outcome(potential, 2, RIGHT)[1] == pytest.approx(10.0 + 1.0)  # Φ(goal) = 0


def test_potential_shaping_keeps_the_optimal_policy() -> None:
    plain = rl.value_iteration(rl.load_map("maze"), gamma=0.9)
    shaped = rl.value_iteration(rl.load_map("maze", shaping="potential"), gamma=0.9)
    decided = plain.policy >= 0
    assert np.all(plain.optimal_actions()[decided] == shaped.optimal_actions()[decided])


def test_bad_settings_name_the_field() -> None:
    with pytest.raises(rl.ConfigError, match=r"slip must be in \[0, 1\], got 1.5"):
        rl.load_map("chapter", slip=1.5)
    with pytest.raises(rl.ConfigError, match="slip must be below 1"):
        rl.load_map("chapter", slip=1)
    with pytest.raises(rl.ConfigError, match=r"slip must be a finite number, got '0\.5'"):
        rl.load_map("chapter", slip="0.5")
    with pytest.raises(rl.ConfigError, match="slip does not apply to the line map; its settings"):
        rl.load_map("line", slip=0.1)
    with pytest.raises(rl.ConfigError, match="n_states must be a whole number from 2 to 10000"):
        rl.LineWorld(n_states=5.5)  # type: ignore[arg-type]  # a float on purpose
    with pytest.raises(rl.ConfigError, match="goal must be a whole number from 0 to 4, got '4'"):
        rl.LineWorld(goal="4")  # type: ignore[arg-type]  # a string on purpose
    with pytest.raises(rl.ConfigError, match="danger must be one of continue, end, restart"):
        rl.load_map("chapter", danger="explode")
    with pytest.raises(rl.ConfigError, match="reward 'goal' must be a finite number"):
        rl.Rewards(goal=float("nan"))


def test_line_world_follows_the_chapter_code() -> None:
    world = rl.LineWorld(danger=2)
    mdp = world.mdp()
    assert mdp.n_actions == 2
    assert (mdp.next_state[0, 0, 0], mdp.reward[0, 0, 0]) == (0, -1.0)  # max(0, s − 1)
    assert (mdp.next_state[1, 1, 0], mdp.reward[1, 1, 0]) == (2, -10.0)
    assert (mdp.next_state[3, 1, 0], mdp.reward[3, 1, 0], mdp.terminated[3, 1, 0]) == (
        4,
        10.0,
        True,
    )
