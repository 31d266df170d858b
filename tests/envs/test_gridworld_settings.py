"""A grid world's settings: copies with changes, its spec, its checks, and what its MDP says
about itself besides the outcomes (those are checked against tests/reference.py)."""

from __future__ import annotations

import numpy as np
import pytest

import rewardlab as rl
from rewardlab.envs.mdp import Event
from rewardlab.envs.rewards import DangerMode, Shaping

TEXT = "S . X\n# . G"  # states 0 1 2 / 3 4 5: a wall at 3, danger at 2, the goal at 5


def tiny(**settings: object) -> rl.GridWorld:
    return rl.GridWorld.from_text(TEXT, **settings)


def test_replace_changes_what_it_is_given_and_keeps_the_rest() -> None:
    world = tiny(name="tiny", max_steps=7)
    changed = world.replace(slip=0.2, max_steps=9, name="other", danger="end")
    assert (changed.slip, changed.max_steps, changed.name, changed.danger) == (
        0.2,
        9,
        "other",
        DangerMode.END,
    )
    assert changed.layout == world.layout and changed.rewards == world.rewards
    assert changed.mdp().n_outcomes == 3 and world.mdp().n_outcomes == 1
    assert (world.slip, world.max_steps, world.name) == (0.0, 7, "tiny")  # untouched


def test_replace_keeps_a_setting_given_as_none() -> None:
    world = tiny(slip=0.1, max_steps=7)
    assert world.replace(slip=None, max_steps=None) == world
    assert world.replace(slip=None, max_steps=8).max_steps == 8


def test_rules_and_with_rules() -> None:
    world = tiny(slip=0.25, danger="restart")
    assert world.rules() == {"danger": "restart", "slip": 0.25}
    assert type(world.rules()["slip"]) is float
    assert tiny(slip=0).rules() == {"danger": "continue", "slip": 0.0}
    changed = world.with_rules(danger="end", slip=None)
    assert (changed.danger, changed.slip) == (DangerMode.END, 0.25)
    assert world.with_rules(slip=0.5).slip == 0.5
    with pytest.raises(rl.ConfigError, match="bogus is not a rule; the rules are danger, slip"):
        world.with_rules(bogus=1)


def test_spec_is_plain_json_that_rebuilds_the_world() -> None:
    world = tiny(
        name="tiny",
        slip=0.2,
        danger="end",
        shaping="potential",
        shaping_gamma=0.8,
        max_steps=7,
        rewards=rl.Rewards(goal=5, step=-2),
    )
    spec = world.spec()
    assert spec == {
        "kind": "grid",
        "name": "tiny",
        "map": "S . X\n# . G\n",
        "rewards": {
            "goal": 5.0,
            "step": -2.0,
            "wall": -5.0,
            "danger": -10.0,
            "small_goal": 2.0,
            "closer": 1.0,
        },
        "slip": 0.2,
        "danger": "end",
        "shaping": "potential",
        "shaping_gamma": 0.8,
        "max_steps": 7,
    }
    rebuilt = rl.GridWorld.from_spec(spec)
    assert rebuilt == world
    np.testing.assert_array_equal(rebuilt.mdp().reward, world.mdp().reward)


def test_a_spec_with_a_foreign_key_or_no_map_is_refused_by_name() -> None:
    with pytest.raises(rl.ConfigError) as foreign:
        rl.GridWorld.from_spec({"kind": "grid", "map": "S G", "colour": "red"})
    assert str(foreign.value) == (
        "colour does not apply to a grid world; its settings are "
        "danger, max_steps, name, rewards, shaping, shaping_gamma, slip"
    )
    assert foreign.value.field == "colour"
    with pytest.raises(rl.ConfigError) as layout:
        rl.GridWorld.from_spec({"kind": "grid", "map": "S G", "layout": "S G"})
    assert layout.value.field == "layout"
    for spec in ({"kind": "grid"}, {"kind": "grid", "map": ["S G"]}):
        with pytest.raises(rl.ConfigError) as no_map:
            rl.GridWorld.from_spec(spec)
        assert str(no_map.value) == "a grid world's spec needs its map text under 'map'"
        assert no_map.value.field == "map"


def test_settings_are_parsed_and_checked_by_name() -> None:
    world = tiny(danger="restart", shaping="closer", rewards={"goal": 3.0})
    assert world.danger is DangerMode.RESTART and world.shaping is Shaping.CLOSER
    assert world.rewards == rl.Rewards(goal=3.0)
    cases: list[tuple[dict[str, object], str, str]] = [
        ({"rewards": 3}, "rewards must be a reward table, got 3", "rewards"),
        ({"slip": 1.0}, "slip must be below 1 (at 1 a move never goes its way)", "slip"),
        ({"slip": -0.1}, "slip must be in [0, 1], got -0.1", "slip"),
        ({"shaping_gamma": 2}, "shaping_gamma must be in [0, 1], got 2", "shaping_gamma"),
        ({"max_steps": 0}, "max_steps must be a whole number ≥ 1, got 0", "max_steps"),
    ]
    for settings, message, field in cases:
        with pytest.raises(rl.ConfigError) as caught:
            tiny(**settings)
        assert (str(caught.value), caught.value.field) == (message, field)
    assert tiny(slip=0.999, shaping_gamma=1.0, max_steps=1).max_steps == 1


def test_the_mdp_describes_the_grid() -> None:
    world = tiny(name="tiny", max_steps=7)
    mdp = world.mdp()
    assert mdp is world.mdp()  # built once
    assert mdp.shape == (2, 3) == world.shape
    assert mdp.action_names == ("up", "right", "down", "left")
    assert mdp.arrows == ("↑", "→", "↓", "←")
    assert (mdp.name, mdp.max_steps) == ("tiny", 7)
    assert mdp.start.tolist() == [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    assert mdp.terminal is not None and mdp.blocked is not None
    assert mdp.event is not None and mdp.slipped is not None
    assert mdp.terminal.tolist() == [False, False, False, False, False, True]
    assert mdp.blocked.tolist() == [False, False, False, True, False, False]
    # Events of each state's up, right, down, left (STAY where nothing can happen).
    wall, move, danger, goal, stay = Event.WALL, Event.MOVE, Event.DANGER, Event.GOAL, Event.STAY
    assert mdp.event[:, :, 0].tolist() == [
        [wall, move, wall, wall],
        [wall, danger, move, move],
        [wall, wall, goal, move],
        [stay, stay, stay, stay],
        [move, goal, wall, wall],
        [stay, stay, stay, stay],
    ]
    assert not mdp.slipped.any()
    assert mdp.goal[4, 1, 0] and mdp.goal.sum() == 2  # into G from 4 (right) and 2 (down)


def test_terminal_and_wall_states_only_loop_with_nothing_paid() -> None:
    mdp = tiny(slip=0.2).mdp()
    for state in (3, 5):
        assert (mdp.next_state[state] == state).all()
        assert (mdp.reward[state] == 0.0).all()
        assert mdp.prob[state, :, 0].tolist() == [1.0] * 4
        assert (mdp.prob[state, :, 1:] == 0.0).all()
        assert mdp.terminated[state].all() == (state == 5)


def test_danger_that_ends_the_episode_makes_its_cell_terminal() -> None:
    mdp = tiny(danger="end").mdp()
    assert mdp.terminal is not None and mdp.event is not None
    assert mdp.terminal.tolist() == [False, False, True, False, False, True]
    assert mdp.terminated[1, 1, 0] and mdp.event[1, 1, 0] == Event.DANGER
    assert not mdp.goal[1, 1, 0]


def test_render_cell_and_rows() -> None:
    world = tiny()
    assert world.rows() == ("S.X", "#.G")
    assert [world.cell(s) for s in range(6)] == ["S", ".", "X", "#", ".", "G"]
    assert world.render() == world.draw(robot=0) == "🤖 ⬜ ⚠️\n🧱 ⬜ 🏁\n"
    assert world.render(4) == world.draw(robot=4) == "🚪 ⬜ ⚠️\n🧱 🤖 🏁\n"
    assert world.draw(robot=1, policy=[1, 2, None, None, 1, None]) == "→  🤖 ⚠️\n🧱 →  🏁\n"


def test_a_bad_choice_is_refused_naming_its_setting() -> None:
    for setting, choices in (
        ("shaping", "none, closer, potential"),
        ("danger", "continue, end, restart"),
    ):
        with pytest.raises(rl.ConfigError) as caught:
            tiny(**{setting: "sideways"})
        assert str(caught.value) == f"{setting} must be one of {choices}; got 'sideways'"
        assert caught.value.field == setting


def test_the_mdp_arrays_have_their_documented_dtypes() -> None:
    mdp = tiny(slip=0.2).mdp()
    assert mdp.next_state.dtype == np.int64
    assert mdp.prob.dtype == mdp.reward.dtype == np.float64
    assert mdp.terminated.dtype == mdp.goal.dtype == np.bool_
    assert mdp.event is not None and mdp.slipped is not None
    assert mdp.terminal is not None and mdp.blocked is not None
    assert mdp.event.dtype == np.int8
    assert mdp.slipped.dtype == mdp.terminal.dtype == mdp.blocked.dtype == np.bool_
    assert mdp.slipped[0, :, 1:].all() and not mdp.slipped[0, :, 0].any()


@pytest.mark.parametrize("shaping", ["closer", "potential"])
def test_cells_cut_off_from_every_goal_earn_no_shaping(shaping: str) -> None:
    # The bottom row cannot reach the goal (no distance): its moves pay what they would
    # without shaping, −1 a move and −5 into a wall or the edge (up is the wall row).
    mdp = rl.GridWorld.from_text("S . G\n# # #\n. . .", shaping=shaping).mdp()
    np.testing.assert_array_equal(
        mdp.reward[6:9, :, 0], [[-5, -1, -5, -5], [-5, -1, -5, -1], [-5, -5, -5, -1]]
    )


def test_potential_shaping_gives_an_ending_danger_cell_potential_zero() -> None:
    # S X G with danger that ends: Φ = −distance, Φ(S) = −2, and Φ = 0 after any ending
    # step, so S → X pays −10 + 0.9·0 − (−2) = −8 (not −10 + 0.9·(−1) + 2).
    world = rl.GridWorld.from_text("S X G", shaping="potential", danger="end", shaping_gamma=0.9)
    assert world.mdp().reward[0, 1, 0] == pytest.approx(-8.0, abs=1e-12)
    assert world.mdp().terminated[0, 1, 0]
