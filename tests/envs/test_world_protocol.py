"""Worlds describe themselves: rows, drawings, arrows, rules and specs, asked, never switched on."""

from __future__ import annotations

import ast
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import rewardlab as rl
from rewardlab.envs import as_mdp, world_from_spec
from rewardlab.envs.actions import arrow_of
from rewardlab.envs.layout import parse_layout
from rewardlab.envs.mdp import mdp_from_transitions

SOURCE = Path(rl.__file__).parent
CHAPTER_ROWS = ("S....", "..X..", ".X...", "...X.", "....G")


def test_a_grid_map_gives_its_rows_cells_arrows_and_moves() -> None:
    world = rl.load_map("chapter")
    assert world.rows() == CHAPTER_ROWS
    assert [world.cell(s) for s in (0, 7, 11, 24)] == ["S", "X", "X", "G"]
    assert world.arrows == ("↑", "→", "↓", "←")
    assert world.deltas == ((-1, 0), (0, 1), (1, 0), (0, -1))
    assert world.mdp().arrows == world.arrows


def test_the_line_map_is_one_row_with_two_arrows() -> None:
    world = rl.load_map("line-danger")
    assert world.rows() == ("S.X.G",)
    assert [world.cell(s) for s in range(5)] == ["S", ".", "X", ".", "G"]
    assert world.arrows == ("←", "→")
    assert world.deltas == ((0, -1), (0, 1))
    assert world.mdp().arrows == world.arrows


def test_a_grid_draws_its_robot_and_a_policys_arrows() -> None:
    world = rl.load_map("chapter")
    assert world.draw(robot=6).splitlines()[1] == "⬜ 🤖 ⚠️ ⬜ ⬜"
    assert world.render() == world.draw(robot=0)
    small = rl.GridWorld.from_text("S # .\n. . G")
    assert small.draw(policy=[1, None, None, 1, 1, None]) == "→  🧱 ⬜\n→  →  🏁\n"


def test_the_line_draws_its_robot_and_a_policys_arrows_over_numbered_positions() -> None:
    world = rl.load_map("line-danger")
    # The chapter's line has no door: its start is a plain position.
    assert world.draw() == "⬜ ⬜ ⚠️ ⬜ 🏁\n0  1  2  3  4 \n"
    assert world.render(1) == "⬜ 🤖 ⚠️ ⬜ 🏁\n0  1  2  3  4 \n"
    assert world.draw(policy=[1, 0, 1, 1, None]) == "→  ←  →  →  🏁\n0  1  2  3  4 \n"


def test_a_grid_has_danger_and_slip_and_changes_them_by_name() -> None:
    assert rl.load_map("chapter").rules() == {"danger": "continue", "slip": 0.0}
    assert rl.load_map("slippery").rules() == {"danger": "end", "slip": 2 / 3}
    changed = rl.load_map("chapter").with_rules(slip=0.25, danger=None)
    assert changed.rules() == {"danger": "continue", "slip": 0.25}
    assert changed.with_rules(danger="restart").rules() == {"danger": "restart", "slip": 0.25}
    with pytest.raises(rl.ConfigError, match="slip must be below 1") as caught:
        changed.with_rules(slip=1.0)
    assert caught.value.field == "slip"


def test_the_line_has_no_rules_and_refuses_each_by_name() -> None:
    world = rl.load_map("line")
    assert world.rules() == {}
    assert world.with_rules(danger=None, slip=None) == world
    for rule, value in (("danger", "end"), ("slip", 0.1)):
        with pytest.raises(rl.ConfigError) as caught:
            world.with_rules(**{rule: value})
        assert str(caught.value) == f"{rule} does not apply to the 1-D map 'line'; leave it out"
        assert caught.value.field == rule


def test_a_setting_that_is_no_rule_is_refused_by_name() -> None:
    with pytest.raises(rl.ConfigError) as caught:
        rl.load_map("chapter").with_rules(shaping="closer")
    assert str(caught.value) == "shaping is not a rule; the rules are danger, slip"
    assert caught.value.field == "shaping"


def test_a_grid_spec_is_plain_json_that_rebuilds_the_world() -> None:
    world = rl.load_map("slippery", max_steps=50)
    spec = world.spec()
    assert json.loads(json.dumps(spec)) == spec
    assert spec == {
        "kind": "grid",
        "name": "slippery",
        "map": "S . . .\n. X . X\n. . . X\nX . . G\n",
        "rewards": {
            "goal": 1.0,
            "step": 0.0,
            "wall": 0.0,
            "danger": 0.0,
            "small_goal": 2.0,
            "closer": 1.0,
        },
        "slip": 2 / 3,
        "danger": "end",
        "shaping": "none",
        "shaping_gamma": 0.9,
        "max_steps": 50,
    }
    assert world_from_spec(spec) == world


def test_a_line_spec_rebuilds_the_line() -> None:
    world = rl.load_map("line-danger")
    spec = world.spec()
    assert spec == {
        "kind": "line",
        "name": "line-danger",
        "n_states": 5,
        "goal": 4,
        "danger": 2,
        "start": 0,
        "rewards": {
            "goal": 10.0,
            "step": -1.0,
            "wall": -1.0,
            "danger": -10.0,
            "small_goal": 2.0,
            "closer": 1.0,
        },
        "max_steps": 100,
    }
    assert world_from_spec(spec) == world


def test_a_spec_as_old_run_files_hold_it_still_rebuilds() -> None:
    # Written by rewardlab before worlds had spec(): the same keys, rewards as numbers.
    old = {
        "kind": "grid",
        "name": "custom",
        "map": "S . G\n",
        "rewards": {"goal": 5, "step": -1, "wall": -5, "danger": -10, "small_goal": 2, "closer": 1},
        "slip": 0.0,
        "danger": "restart",
        "shaping": "potential",
        "shaping_gamma": 0.99,
        "max_steps": 7,
    }
    world = world_from_spec(old)
    assert world.rows() == ("S.G",)
    assert (world.rewards.goal, world.rules(), world.max_steps) == (
        5.0,
        {"danger": "restart", "slip": 0.0},
        7,
    )
    # Right from the middle into the goal: +5, plus the shaping γ·0 − (−1 × 1 move) = +1.
    assert world.mdp().reward[1, 1, 0] == pytest.approx(6.0)


@pytest.mark.parametrize(
    ("spec", "field", "message"),
    [
        (
            {"kind": "ring"},
            "kind",
            "unknown world kind 'ring'; a world spec's kind is grid or line",
        ),
        ([1, 2], "kind", "unknown world kind None"),
        (
            {"kind": "grid", "name": "x"},
            "map",
            "a grid world's spec needs its map text under 'map'",
        ),
        ({"kind": "grid", "map": "S G", "colour": 1}, "colour", "colour does not apply to a grid"),
        ({"kind": "line", "width": 3}, "width", "width does not apply to the line world"),
    ],
)
def test_a_bad_spec_is_refused_by_name(spec: object, field: str, message: str) -> None:
    with pytest.raises(rl.ConfigError, match=message) as caught:
        world_from_spec(spec)  # type: ignore[arg-type]  # some specs are not mappings on purpose
    assert caught.value.field == field


def test_a_run_file_with_an_unknown_world_kind_is_damaged(tmp_path: Path) -> None:
    saved = rl.save_run(rl.train("line", episodes=5, seed=0), tmp_path / "run")
    with np.load(saved, allow_pickle=False) as archive:
        entries = {key: archive[key] for key in archive.files}
    meta = json.loads(str(entries["meta"]))
    assert meta["world"] == rl.load_map("line").spec()
    entries["meta"] = np.array(json.dumps({**meta, "world": {**meta["world"], "kind": "ring"}}))
    np.savez(tmp_path / "damaged.npz", **entries)
    with pytest.raises(rl.RunFileError, match="is damaged: unknown world kind 'ring'"):
        rl.load_run(tmp_path / "damaged.npz")


@pytest.mark.parametrize(
    ("env_id", "arrows"),
    [
        ("FrozenLake-v1", ("←", "↓", "→", "↑")),
        ("CliffWalking-v1", ("↑", "→", "↓", "←")),
        ("Taxi-v4", ("↓", "↑", "→", "←", "P", "D")),
    ],
)
def test_a_gymnasium_model_draws_its_actions_from_their_names(
    env_id: str, arrows: tuple[str, ...]
) -> None:
    assert as_mdp(gym.make(env_id)).arrows == arrows


def test_a_model_with_an_action_the_lab_cannot_draw_has_no_arrows() -> None:
    ends = [(1.0, 1, 1.0, True)]
    table = {0: {0: ends, 1: ends}, 1: {0: ends, 1: ends}}
    assert mdp_from_transitions(table, action_names=("left", "right")).arrows == ("←", "→")
    unnamed = mdp_from_transitions(table)
    assert unnamed.action_names == ("0", "1") and unnamed.arrows is None
    assert mdp_from_transitions(table, action_names=("left", "jump")).arrows is None
    assert [arrow_of(n) for n in ("UP", "west", "north", "dropoff", "jump")] == [
        "↑",
        "←",
        "↑",
        "D",
        None,
    ]


def test_the_library_grid_limit_is_the_one_in_rewardlab_limits() -> None:
    from rewardlab.limits import LIBRARY_MAX_SIDE

    with pytest.raises(rl.LayoutError, match=f"needs 1 to {LIBRARY_MAX_SIDE} columns"):
        parse_layout("S" + "." * (LIBRARY_MAX_SIDE - 1) + "G")
    assert parse_layout("S" + "." * (LIBRARY_MAX_SIDE - 2) + "G").n_cols == LIBRARY_MAX_SIDE


def _isinstance_targets(tree: ast.AST) -> list[tuple[int, str]]:
    """Every name inside the class argument of ``isinstance(...)`` calls, and class patterns."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "isinstance":
            classes = node.args[1:2]  # isinstance(obj, classes)
            names = [
                n for c in classes for n in ast.walk(c) if isinstance(n, ast.Name | ast.Attribute)
            ]
            found += [(node.lineno, getattr(n, "id", getattr(n, "attr", ""))) for n in names]
        elif isinstance(node, ast.MatchClass):
            found.append((node.lineno, ast.unparse(node.cls).rsplit(".", 1)[-1]))
    return found


def test_no_module_outside_envs_switches_on_the_world_type() -> None:
    world_types = {"GridWorld", "LineWorld", "TabularMDP"}
    offenders = [
        f"{path.relative_to(SOURCE)}:{line} isinstance(..., {name})"
        for path in sorted(SOURCE.rglob("*.py"))
        if "envs" not in path.relative_to(SOURCE).parts
        for line, name in _isinstance_targets(ast.parse(path.read_text(encoding="utf-8")))
        if name in world_types
    ]
    assert offenders == []


def _envs_imports(path: Path) -> set[str]:
    """Modules of ``rewardlab.envs`` that ``path`` imports anywhere (lazily, TYPE_CHECKING…)."""
    targets = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            targets.add(node.module)
        elif isinstance(node, ast.Import):
            targets.update(alias.name for alias in node.names)
    return {t for t in targets if t == "rewardlab.envs" or t.startswith("rewardlab.envs.")}


def test_no_envs_module_imports_another_in_a_cycle() -> None:
    modules = {
        ("rewardlab.envs" if p.stem == "__init__" else f"rewardlab.envs.{p.stem}"): p
        for p in (SOURCE / "envs").glob("*.py")
    }
    graph = {name: _envs_imports(path) - {name} for name, path in modules.items()}
    cycles = []

    def visit(name: str, trail: list[str]) -> None:
        for target in sorted(graph.get(name, ())):
            if target in trail:
                cycles.append(" → ".join([*trail[trail.index(target) :], target]))
            else:
                visit(target, [*trail, target])

    for start in graph:
        visit(start, [start])
    assert cycles == []
    assert "rewardlab.envs.lineworld" not in graph["rewardlab.envs.render"]
