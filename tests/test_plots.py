"""Every figure is rendered to a file, and what it draws is checked against the numbers."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle
from matplotlib.text import Annotation
from numpy.typing import ArrayLike, NDArray

import rewardlab as rl
from rewardlab import plots
from rewardlab.errors import ConfigError
from rewardlab.planning import greedy_rollout

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def chapter() -> tuple[rl.GridWorld, rl.PlanResult]:
    world = rl.load_map("chapter")
    assert isinstance(world, rl.GridWorld)
    return world, rl.value_iteration(world)


def _save(fig: Figure, path: Path) -> bytes:
    fig.savefig(path)
    return path.read_bytes()


def _array(data: ArrayLike) -> NDArray[Any]:
    """Matplotlib types the data it hands back as ``ArrayLike``; our plots store arrays."""
    assert isinstance(data, np.ndarray), type(data)
    return data


def _ydata(line: Line2D) -> NDArray[Any]:
    return _array(line.get_ydata())


def _bars(ax: Axes) -> list[Rectangle]:
    """The bars of a bar chart (``ax.patches`` is typed as plain ``Patch``)."""
    bars = [patch for patch in ax.patches if isinstance(patch, Rectangle)]
    assert len(bars) == len(ax.patches)
    return bars


def test_learning_curve_of_a_training_run(tmp_path: Path) -> None:
    result = rl.train("chapter", episodes=200, seed=0)
    fig = plots.learning_curve(result, window=10)
    raw, smooth, greedy = fig.axes[0].get_lines()
    assert np.array_equal(raw.get_ydata(), result.returns)
    assert np.allclose(_ydata(smooth)[9:], np.convolve(result.returns, np.ones(10) / 10, "valid"))
    # Beside the training return, the greedy policy's return as it learned, dashed.
    assert result.greedy is not None
    assert np.array_equal(greedy.get_xdata(), result.greedy.episodes)
    assert np.array_equal(_ydata(greedy), result.greedy.returns)
    assert greedy.get_linestyle() == "--"
    legend = fig.axes[0].get_legend()
    assert legend is not None
    labels = [text.get_text() for text in legend.get_texts()]
    assert labels[0] == "training return per episode (exploring)"
    assert labels[-1] == "greedy policy's return (no exploring)"
    # A bare list of returns has no greedy curve to draw.
    assert len(plots.learning_curve(result.returns.tolist()).axes[0].get_lines()) == 2
    assert _save(fig, tmp_path / "curve.png").startswith(PNG_MAGIC)


def test_learning_curve_rejects_no_returns() -> None:
    with pytest.raises(ConfigError, match="non-empty list of episode returns"):
        plots.learning_curve([])


def test_curve_band_draws_mean_and_spread(tmp_path: Path) -> None:
    curves = np.array([[0.0, 2.0, 4.0], [2.0, 4.0, 6.0]])
    fig = plots.curve_band({"a": curves, "b": curves + 10})
    lines = fig.axes[0].get_lines()
    assert [line.get_label() for line in lines] == ["a (2 seeds)", "b (2 seeds)"]
    assert _ydata(lines[0]).tolist() == [1.0, 3.0, 5.0]
    band = _array(fig.axes[0].collections[0].get_paths()[0].vertices)
    assert band[:, 1].min() == 0.0 and band[:, 1].max() == 6.0  # mean ± std = ±1
    assert _save(fig, tmp_path / "band.svg").lstrip().startswith(b"<?xml")
    with pytest.raises(ConfigError, match="one row per seed"):
        plots.curve_band(np.zeros(3))


def test_value_heatmap_writes_every_value(
    chapter: tuple[rl.GridWorld, rl.PlanResult], tmp_path: Path
) -> None:
    world, plan = chapter
    fig = plots.value_heatmap(world, plan.v)
    texts = [t.get_text() for t in fig.axes[0].texts]
    non_terminal = [f"{v:.2f}" for s, v in enumerate(plan.v) if s != 24]
    assert [t for t in texts if t not in ("S", "G", "X")] == non_terminal
    assert texts.count("X") == 3 and "G" in texts
    assert _save(fig, tmp_path / "values.png").startswith(PNG_MAGIC)
    with pytest.raises(ConfigError, match="v has 3 entries but chapter has 25 states"):
        plots.value_heatmap(world, [0.0, 1.0, 2.0])


def test_policy_arrows_one_per_decided_cell(
    chapter: tuple[rl.GridWorld, rl.PlanResult], tmp_path: Path
) -> None:
    world, plan = chapter
    path = greedy_rollout(world.mdp(), plan.q).states
    fig = plots.policy_arrows(world, plan.policy_list(), path=path)
    arrows = [t for t in fig.axes[0].texts if t.get_text() == ""]
    assert len(arrows) == 24  # every cell but the goal
    first = arrows[0]  # the start cell (0, 0) moves right: the arrow points to +x
    assert isinstance(first, Annotation)
    assert first.xy[0] > first.xyann[0] and first.xy[1] == first.xyann[1]
    (route,) = fig.axes[0].get_lines()
    assert _array(route.get_xdata()).tolist() == [s % 5 for s in path]
    assert _save(fig, tmp_path / "policy.png").startswith(PNG_MAGIC)


def test_q_triangles_colour_every_action(
    chapter: tuple[rl.GridWorld, rl.PlanResult], tmp_path: Path
) -> None:
    world, plan = chapter
    fig = plots.q_triangles(world, plan.q)
    (triangles,) = [c for c in fig.axes[0].collections if isinstance(c, PolyCollection)]
    assert len(triangles.get_paths()) == 24 * 4
    shaded = triangles.get_array()
    assert shaded is not None
    assert np.allclose(shaded, plan.q[:24].ravel())
    bold = [
        t.get_text()
        for t in fig.axes[0].texts
        if t.get_fontweight() == "bold" and t.get_text() not in "SGX"
    ]
    assert "10.0" in bold  # the moves into the goal are the best of their cells
    assert _save(fig, tmp_path / "q.png").startswith(PNG_MAGIC)
    with pytest.raises(ConfigError, match=r"q must have shape \(25, 4\)"):
        plots.q_triangles(world, np.zeros((25, 2)))


def test_line_world_q_uses_two_halves(tmp_path: Path) -> None:
    world = rl.load_map("line")
    plan = rl.value_iteration(world)
    fig = plots.q_triangles(world, plan.q)
    (halves,) = [c for c in fig.axes[0].collections if isinstance(c, PolyCollection)]
    assert len(halves.get_paths()) == 4 * 2
    assert "one half per action" in fig.axes[0].get_title()
    assert _save(fig, tmp_path / "line.png").startswith(PNG_MAGIC)


def test_reward_graph_bars_and_running_total(tmp_path: Path) -> None:
    rewards = [-1.0, -10.0, -1.0, 10.0]  # the chapter's 8.10 walk
    fig = plots.reward_graph(rewards, labels=["right"] * 4)
    ax = fig.axes[0]
    assert [bar.get_height() for bar in _bars(ax)] == rewards
    assert _ydata(ax.get_lines()[0]).tolist() == [-1.0, -11.0, -12.0, -2.0]
    assert ax.get_title().endswith("(total −2)")
    colours = [bar.get_facecolor()[:3] for bar in ax.patches]
    assert colours[0] == colours[1] != colours[3]
    assert _save(fig, tmp_path / "rewards.png").startswith(PNG_MAGIC)
    with pytest.raises(ConfigError, match="labels has 1 entries but there are 4 rewards"):
        plots.reward_graph(rewards, labels=["x"])


def test_plots_never_touch_pyplot(tmp_path: Path) -> None:
    code = (
        "import sys, rewardlab as rl; from rewardlab import plots; "
        "plots.value_heatmap(rl.load_map('chapter'), [0.0] * 25).savefig(sys.argv[1]); "
        "print('matplotlib.pyplot' in sys.modules)"
    )
    out = tmp_path / "v.png"
    done = subprocess.run(
        [sys.executable, "-c", code, str(out)], capture_output=True, text=True, check=True
    )
    assert done.stdout.strip() == "False"
    assert out.read_bytes().startswith(PNG_MAGIC)
