"""The mistakes experiments: the registry, the intervals their conclusions give, and every
conclusion checked over many seeds against numbers computed here by hand."""

from __future__ import annotations

import math
import re
from pathlib import Path
from statistics import NormalDist

import numpy as np
import pytest
from scipy import stats

from rewardlab.envs.maps import load_map
from rewardlab.envs.mdp import Ending
from rewardlab.errors import ConfigError
from rewardlab.lessons.experiments import EXPERIMENTS, Arm, ExperimentResult, experiment
from rewardlab.lessons.experiments.base import Stated
from rewardlab.lessons.experiments.exploration import (
    moves_to,
    too_much_exploration_conclusion,
)
from rewardlab.lessons.experiments.rewards import shaping_conclusion
from rewardlab.lessons.experiments.stats import (
    mean_difference,
    mean_interval,
    share_difference,
    share_interval,
)

SEEDS = 20
Z = NormalDist().inv_cdf(0.975)


def wilson(k: int, n: int) -> tuple[float, float]:
    """The Wilson score interval, written out."""
    p = k / n
    centre = (p + Z**2 / (2 * n)) / (1 + Z**2 / n)
    half = Z * math.sqrt(p * (1 - p) / n + Z**2 / (4 * n**2)) / (1 + Z**2 / n)
    return centre - half, centre + half


def newcombe(k1: int, n1: int, k2: int, n2: int) -> tuple[float, float]:
    """Newcombe's method 10 for p1 − p2, written out from the two Wilson intervals."""
    (l1, u1), (l2, u2) = wilson(k1, n1), wilson(k2, n2)
    p1, p2 = k1 / n1, k2 / n2
    d = p1 - p2
    return d - math.sqrt((p1 - l1) ** 2 + (u2 - p2) ** 2), d + math.sqrt(
        (u1 - p1) ** 2 + (p2 - l2) ** 2
    )


def outcomes(k: int, n: int) -> list[float]:
    return [1.0] * k + [0.0] * (n - k)


def arm_of(
    label: str, *, shares: dict[str, list[float]] | None = None, **numbers: list[float]
) -> Arm:
    """An arm built by hand: ``shares`` are yes/no measures, ``numbers`` the others."""
    per_seed = {**(shares or {}), **numbers}
    seeds = len(next(iter(per_seed.values())))
    return Arm(label, np.zeros((seeds, 1)), per_seed, frozenset(shares or {}))


def share_arm(label: str, k: int, n: int = SEEDS) -> Arm:
    return arm_of(label, shares={"reaches_goal": outcomes(k, n)})


def number_arm(label: str, values: list[float]) -> Arm:
    return arm_of(label, late_return=values)


def pct(share: float) -> str:
    return f"{round(100 * share)}%"


def pct_range(low: float, high: float) -> str:
    return f"{round(100 * max(0.0, low))}–{round(100 * min(1.0, high))}%"


def fixed(value: float, digits: int) -> str:
    text = f"{abs(value):.{digits}f}"
    return f"−{text}" if value < 0 and float(text) != 0 else text


def signed(value: float, digits: int) -> str:
    text = fixed(value, digits)
    return text if text.startswith("−") or float(text) == 0 else f"+{text}"


# ---- the statistics, against their formulas and published values ----------------------


@pytest.mark.parametrize(("k", "n"), [(0, 20), (9, 20), (20, 20), (1, 3), (56, 70)])
def test_the_share_interval_is_wilsons(k: int, n: int) -> None:
    interval = share_interval(outcomes(k, n))
    low, high = wilson(k, n)
    assert (interval.mean, interval.n, interval.method) == (k / n, n, "wilson")
    assert interval.low == pytest.approx(low, abs=1e-12)
    assert interval.high == pytest.approx(high, abs=1e-12)


def test_wilson_closed_forms_at_the_edges() -> None:
    # No yes in n: the interval is [0, z²/(n + z²)]; all yes: [n/(n + z²), 1].
    assert share_interval(outcomes(0, 20)).high == pytest.approx(Z**2 / (20 + Z**2), abs=1e-12)
    assert share_interval(outcomes(0, 20)).high == pytest.approx(0.16113, abs=1e-5)
    assert share_interval(outcomes(3, 3)).low == pytest.approx(3 / (3 + Z**2), abs=1e-12)
    # A NaN (the question does not apply to that seed) is left out, not counted as a no.
    assert share_interval([1.0, math.nan, 0.0]).n == 2


def test_the_difference_of_two_shares_is_newcombes_published_example() -> None:
    # Newcombe (1998), Statistics in Medicine 17:873, Table II, method 10.
    for (k1, n1, k2, n2), (low, high) in {
        (56, 70, 48, 80): (0.0524, 0.3339),
        (9, 10, 3, 10): (0.1705, 0.8090),
    }.items():
        difference = share_difference(
            share_interval(outcomes(k1, n1)), share_interval(outcomes(k2, n2))
        )
        assert (difference.low, difference.high) == pytest.approx((low, high), abs=5e-5)
        assert (difference.low, difference.high) == pytest.approx(
            newcombe(k1, n1, k2, n2), abs=1e-12
        )
        assert difference.clear and difference.to_dict()["n"] == [n1, n2]


def test_the_mean_interval_is_students_t() -> None:
    # t(0.975, 4) = 2.776445 from the table; s = √2.5 for 1…5.
    interval = mean_interval([1.0, 2.0, 3.0, 4.0, 5.0])
    half = 2.776445 * math.sqrt(2.5) / math.sqrt(5)
    assert (interval.mean, interval.n, interval.method) == (3.0, 5, "t")
    assert (interval.low, interval.high) == pytest.approx((3 - half, 3 + half), abs=1e-5)
    # Five seeds in twenty take 10 steps, the rest 8: t(0.975, 19) = 2.093024.
    steps = [8.0] * 15 + [10.0] * 5
    half = 2.093024 * float(np.std(steps, ddof=1)) / math.sqrt(20)
    assert (mean_interval(steps).low, mean_interval(steps).high) == pytest.approx(
        (8.5 - half, 8.5 + half), abs=1e-5
    )
    same = mean_interval([8.0] * 20)
    assert (same.low, same.high, same.exact) == (8.0, 8.0, True)
    assert math.isnan(mean_interval([4.0]).low) and mean_interval([math.nan, 4.0]).n == 1


def test_the_difference_of_two_means_is_welchs() -> None:
    # Equal sizes and spreads: df = 2(n − 1) = 8, t(0.975, 8) = 2.306004, se = 1.
    near = mean_difference([1.0, 2.0, 3.0, 4.0, 5.0], [3.0, 4.0, 5.0, 6.0, 7.0])
    assert (near.mean, near.low, near.high) == pytest.approx((-2, -4.306004, 0.306004), abs=1e-5)
    assert not near.clear
    far = mean_difference([1.0, 2.0, 3.0, 4.0, 5.0], [6.0, 7.0, 8.0, 9.0, 10.0])
    assert (far.low, far.high) == pytest.approx((-7.306004, -2.693996), abs=1e-5) and far.clear
    # Unequal spreads and sizes, against scipy's own Welch test.
    first, second = [1.0, 2.0, 3.0, 4.0, 5.0], [2.0, 4.0, 9.0, 1.0, 7.0, 8.0]
    ends = stats.ttest_ind(first, second, equal_var=False).confidence_interval(0.95)
    welch = mean_difference(first, second)
    assert (welch.low, welch.high) == pytest.approx((ends.low, ends.high), abs=1e-12)
    # One setting with no spread at all: the interval is the other one's t interval.
    one = mean_difference([8.0] * 15 + [10.0] * 5, [8.0] * 20)
    alone = mean_interval([8.0] * 15 + [10.0] * 5)
    assert (one.low, one.high) == pytest.approx((alone.low - 8, alone.high - 8), abs=1e-12)


# ---- the words: "no clear difference" exactly when the interval contains 0 ------------


@pytest.mark.parametrize(
    ("k_first", "k_second"), [(20, 0), (0, 20), (15, 5), (12, 8), (10, 10), (0, 0), (20, 20)]
)
def test_two_shares_differ_clearly_only_when_the_interval_leaves_out_zero(
    k_first: int, k_second: int
) -> None:
    stated = Stated()
    text = stated.versus(share_arm("a", k_first), share_arm("b", k_second), "reaches_goal")
    low, high = newcombe(k_first, SEEDS, k_second, SEEDS)
    recorded = stated.findings["reaches_goal_difference"]["a − b"]
    assert (recorded["low"], recorded["high"]) == pytest.approx((low, high), abs=1e-12)
    contains_zero = low <= 0 <= high
    assert recorded["clear"] is not contains_zero
    assert ("no clear difference" in text) is contains_zero
    if contains_zero:
        ends = f"{round(100 * low):+d} to {round(100 * high):+d} points".replace("-", "−")
        assert text == f"no clear difference (95% interval {ends})"
    else:
        size = round(100 * abs(k_first - k_second) / SEEDS)
        word = "more" if k_first > k_second else "less"
        near, far = sorted((round(100 * abs(low)), round(100 * abs(high))))
        assert text == f"{size} points {word} (95% interval {near}–{far})"


@pytest.mark.parametrize(
    ("first", "second", "clear"),
    [
        ([1.0, 2.0, 3.0, 4.0, 5.0], [3.0, 4.0, 5.0, 6.0, 7.0], False),
        ([1.0, 2.0, 3.0, 4.0, 5.0], [6.0, 7.0, 8.0, 9.0, 10.0], True),
        ([6.0, 7.0, 8.0, 9.0, 10.0], [1.0, 2.0, 3.0, 4.0, 5.0], True),
        ([8.0] * 20, [8.0] * 20, False),
        ([10.0] * 20, [8.0] * 20, True),
    ],
)
def test_two_means_differ_clearly_only_when_the_interval_leaves_out_zero(
    first: list[float], second: list[float], clear: bool
) -> None:
    stated = Stated()
    text = stated.versus(number_arm("a", first), number_arm("b", second), "late_return")
    recorded = stated.findings["late_return_difference"]["a − b"]
    assert recorded["clear"] is clear is (not recorded["low"] <= 0 <= recorded["high"])
    assert ("no clear difference" in text) is not clear
    d = float(np.mean(first) - np.mean(second))
    if clear:
        word = "more" if d > 0 else "less"
        assert text.startswith(f"{fixed(abs(d), 2)} {word} (")
    elif recorded["low"] == recorded["high"]:
        assert text == "no clear difference (every seed of both gave the same)"
    else:
        ends = f"{signed(recorded['low'], 2)} to {signed(recorded['high'], 2)}"
        assert text == f"no clear difference (95% interval {ends})"


def test_only_the_first_figure_names_the_interval_and_every_figure_is_kept() -> None:
    stated = Stated()
    exact = stated.figure(number_arm("every", [8.0] * 20), "late_return")
    first = stated.figure(share_arm("a", 9), "reaches_goal", after=" of 20 seeds")
    second = stated.figure(share_arm("b", 20), "reaches_goal")
    low, high = wilson(9, 20)
    assert exact == "8.00 (every seed)"  # no range to name: the next figure names it
    assert first == f"45% of 20 seeds (95% interval {pct_range(low, high)})"
    assert second == f"100% ({pct_range(*wilson(20, 20))})" == "100% (84–100%)"
    assert stated.findings["reaches_goal"]["a"] == {
        "mean": 0.45,
        "low": pytest.approx(low, abs=1e-12),
        "high": pytest.approx(high, abs=1e-12),
        "n": 20,
        "method": "wilson",
    }


def test_the_shaping_conclusion_says_what_the_path_lengths_show() -> None:
    every = {"reaches_goal": outcomes(20, 20)}
    plain = arm_of("no shaping", shares=every, goal_path_steps=[8.0] * 20)
    naive = arm_of(
        "naive closer bonus",
        shares={"reaches_goal": outcomes(9, 20)},
        goal_path_steps=[8.0] * 9 + [math.nan] * 11,
    )
    longer = [8.0] * 15 + [10.0] * 5

    def potential(steps: list[float]) -> Arm:
        return arm_of("potential-based", shares=every, goal_path_steps=steps)

    text, findings = shaping_conclusion(plain, naive, potential(longer), episodes=500)
    steps = mean_interval(longer)
    difference = findings["goal_path_steps_difference"]["potential-based − no shaping"]
    assert f"take {fixed(8.5, 2)} steps ({fixed(steps.low, 2)}–{fixed(steps.high, 2)})" in text
    assert "the unshaped ones 8.00 (every seed)" in text
    assert f": 0.50 more ({fixed(difference['low'], 2)}–{fixed(difference['high'], 2)})" in text
    assert difference["low"] == pytest.approx(steps.low - 8, abs=1e-12)
    low, high = newcombe(9, 20, 20, 20)
    assert f"55 points less ({round(-100 * high)}–{round(-100 * low)})" in text
    assert "naive closer bonus" not in findings["goal_path_steps"]  # the text does not say it
    assert "in 500 episodes can still differ" in text and len(text.splitlines()) == 2
    same, findings = shaping_conclusion(plain, naive, potential([8.0] * 20), episodes=500)
    assert "8.00 (every seed): no clear difference (every seed of both gave the same)" in same
    assert findings["goal_path_steps_difference"]["potential-based − no shaping"]["clear"] is False


def test_the_exploration_conclusion_says_no_clear_difference_when_there_is_none() -> None:
    late = [-190.0, -195.0, -185.0, -200.0]
    random = arm_of("ε = 1", shares={"reaches_goal": outcomes(4, 4)}, late_return=late)
    balanced = number_arm("ε = 0.1", [0.1, 0.5, 0.3, 0.6])
    tied = number_arm("ε 1 → 0.01 (linear)", [0.2, 0.6, 0.2, 0.5])
    better = number_arm("ε 1 → 0.01 (linear)", [2.7, 2.8, 2.9, 2.8])
    text, findings = too_much_exploration_conclusion(random, balanced, tied)
    interval = findings["late_return_difference"]["ε 1 → 0.01 (linear) − ε = 0.1"]
    assert interval["low"] < 0 < interval["high"] and "no clear difference (" in text
    text, findings = too_much_exploration_conclusion(random, balanced, better)
    interval = findings["late_return_difference"]["ε 1 → 0.01 (linear) − ε = 0.1"]
    assert interval["low"] > 0 and "no clear difference" not in text
    assert f"2.4 more than ε = 0.1 ({fixed(interval['low'], 1)}–" in text
    # t(0.975, 3) = 3.182446 from the table.
    half = 3.182446 * float(np.std(late, ddof=1)) / 2
    ends = f"{fixed(-192.5 - half, 1)} to {fixed(-192.5 + half, 1)}"
    assert f"−192.5 (95% interval {ends}) per episode" in text
    assert "reaches the goal in 100% of 4 seeds (51–100%)." in text


# ---- the registry and the plumbing --------------------------------------------------


def test_registry_names_every_mistake_of_the_chapter() -> None:
    assert list(EXPERIMENTS) == [
        "reward-per-move",
        "shaping",
        "no-exploration",
        "too-much-exploration",
        "too-few-episodes",
        "no-wall-penalty",
        "cliff-walk",
        "max-bias",
    ]
    assert all(name == e.name for name, e in EXPERIMENTS.items())


def test_unknown_experiment_lists_the_known_ones() -> None:
    with pytest.raises(
        ConfigError, match=r"there is no experiment 'cliff'; the experiments are reward"
    ):
        experiment("cliff")


@pytest.mark.parametrize(("seeds", "episodes"), [(1, None), (2, 0), (True, None)])
def test_one_seed_is_refused(seeds: int, episodes: int | None) -> None:
    with pytest.raises(ConfigError, match=r"seeds|episodes"):
        EXPERIMENTS["shaping"].run(seeds=seeds, episodes=episodes)


def test_the_small_goal_is_two_moves_away_and_the_goal_four() -> None:
    mdp = load_map("two-goals").mdp()
    assert (moves_to(mdp, Ending.SMALL_GOAL), moves_to(mdp, Ending.GOAL)) == (2, 4)
    assert moves_to(load_map("chapter").mdp(), Ending.GOAL) == 8
    assert moves_to(load_map("chapter").mdp(), Ending.SMALL_GOAL) is None


def test_same_seeds_same_numbers_and_a_figure_with_the_intervals(tmp_path: Path) -> None:
    first = EXPERIMENTS["reward-per-move"].run(seeds=3, episodes=50)
    again = EXPERIMENTS["reward-per-move"].run(seeds=3, episodes=50)
    assert first.to_dict() == again.to_dict()
    assert first.arms[0].returns.shape == (3, 50)
    assert len(first.conclusion.splitlines()) == 2
    arm = first.to_dict()["arms"][1]
    assert arm["intervals"]["reaches_goal"]["method"] == "wilson"
    assert arm["intervals"]["late_return"]["method"] == "t"
    assert set(arm["intervals"]["path_steps"]) == {"mean", "low", "high", "n", "method"}
    figure = first.figure()
    bars = figure.axes[1]
    assert "95% interval" in bars.get_title()
    # The error bars are the Wilson intervals of the share, in percent.
    (segments,) = [c.lines[2][0].get_segments() for c in bars.containers if hasattr(c, "lines")]
    for segment, each in zip(segments, first.arms, strict=True):
        k = int(sum(each.per_seed["reaches_goal"]))
        low, high = wilson(k, 3)
        assert segment[:, 1] == pytest.approx([100 * low, 100 * high], abs=1e-9)
    figure.savefig(tmp_path / "e.png")
    assert (tmp_path / "e.png").read_bytes()[:4] == b"\x89PNG"


# ---- every experiment at 20 seeds: the finding holds, and the text gives its numbers ----


@pytest.fixture(scope="module")
def results() -> dict[str, ExperimentResult]:
    return {name: e.run(seeds=SEEDS) for name, e in EXPERIMENTS.items()}


def hand_interval(arm: Arm, measure: str) -> tuple[float, float, float, int]:
    """The arm's measure recomputed here: Wilson by hand for a share, scipy's one-sample t
    test for a mean."""
    values = np.asarray(arm.per_seed[measure])
    values = values[~np.isnan(values)]
    if measure in arm.shares:
        k, n = int(values.sum()), values.size
        return (k / n, *wilson(k, n), n)
    if np.all(values == values[0]):
        return float(values[0]), float(values[0]), float(values[0]), values.size
    ends = stats.ttest_1samp(values, 0.0).confidence_interval(0.95)
    return float(values.mean()), float(ends.low), float(ends.high), values.size


@pytest.mark.slow
def test_every_conclusion_states_its_findings_in_one_style(
    results: dict[str, ExperimentResult],
) -> None:
    for name, result in results.items():
        text = result.conclusion
        assert len(text.splitlines()) == 2, name
        assert not re.search(r"-\d", text), f"{name}: a hyphen for a minus: {text}"
        assert text.count("95% interval") == 1, name
        stated = 0
        for measure, by_arm in result.findings.items():
            if not isinstance(by_arm, dict) or measure.endswith("_difference"):
                continue
            for label, figure in by_arm.items():
                if not isinstance(figure, dict) or "method" not in figure:
                    continue
                arm = result.arm(label)
                mean, low, high, n = hand_interval(arm, measure)
                assert (figure["mean"], figure["low"], figure["high"]) == pytest.approx(
                    (mean, low, high), abs=1e-9
                ), (name, measure, label)
                assert figure["n"] == n
                stated += 1
        assert stated >= 3, name


def _share_said(arm: Arm, measure: str) -> tuple[str, str]:
    mean, low, high, _ = hand_interval(arm, measure)
    return pct(mean), pct_range(low, high)


@pytest.mark.slow
def test_reward_per_move_makes_the_robot_wander(results: dict[str, ExperimentResult]) -> None:
    result = results["reward-per-move"]
    paid, cost = result.arm("+1 per move"), result.arm("−1 per move")
    assert paid.mean("reaches_goal") < 0.2 < 0.9 < cost.mean("reaches_goal")
    assert paid.mean("late_return") > 50  # it collects +1 a move until the time limit
    share, ends = _share_said(paid, "reaches_goal")
    assert f"walks to the goal in {share} of 20 seeds (95% interval {ends})" in result.conclusion
    share, ends = _share_said(cost, "reaches_goal")
    assert f"with −1 per move it reaches the goal in {share} ({ends})" in result.conclusion
    low, high = newcombe(int(sum(cost.per_seed["reaches_goal"])), 20, 0, 20)
    assert f"points more ({round(100 * low)}–{round(100 * high)})." in result.conclusion


@pytest.mark.slow
def test_naive_shaping_loops_and_potential_shaping_keeps_longer_routes_honest(
    results: dict[str, ExperimentResult],
) -> None:
    result = results["shaping"]
    plain, naive = result.arm("no shaping"), result.arm("naive closer bonus")
    potential = result.arm("potential-based")
    assert naive.mean("reaches_goal") < 0.7
    assert potential.mean("reaches_goal") >= 0.95 and plain.mean("reaches_goal") >= 0.95
    # Without shaping every walk takes the 8-step best route; with potential-based
    # shaping some learners settled on a 10-step one within 500 episodes, and the
    # conclusion says so with the interval of the difference.
    assert plain.per_seed["goal_path_steps"] == [8.0] * 20
    longer = [s for s in potential.per_seed["goal_path_steps"] if s > 8]
    assert longer == [10.0] * 5
    _, low, high, _ = hand_interval(potential, "goal_path_steps")
    assert f"take 8.50 steps ({fixed(low, 2)}–{fixed(high, 2)})" in result.conclusion
    difference = result.findings["goal_path_steps_difference"]["potential-based − no shaping"]
    assert difference["clear"] is True and difference["low"] == pytest.approx(low - 8)
    assert f"0.50 more ({fixed(low - 8, 2)}–{fixed(high - 8, 2)})" in result.conclusion
    assert "without changing the best path" not in result.conclusion
    # The training return includes the bonus, and says so.
    assert "late_return" not in plain.per_seed
    assert potential.mean("late_return_with_bonus") > 20 > plain.mean("late_return_with_bonus")
    assert "shaping bonus included" in result.curve_label


@pytest.mark.slow
def test_no_exploration_settles_for_the_small_goal(results: dict[str, ExperimentResult]) -> None:
    result = results["no-exploration"]
    greedy, decaying = result.arm("ε = 0"), result.arm("ε 1 → 0.01 (linear)")
    assert greedy.mean("reaches_goal") == 0.0  # the goal only: a small goal is no success
    assert greedy.mean("reaches_small_goal") == 1.0  # it does finish: at the small goal
    assert result.arm("ε = 0.1").mean("reaches_goal") <= 0.1
    assert decaying.mean("reaches_goal") >= 0.7
    text = result.conclusion
    assert "settles for the small goal (+2) 2 moves from the start" in text
    assert "at the goal (+10, 4 moves away) in 0% (0–16%)" in text
    assert "next to it" not in text and "+2 goal" not in text
    share, ends = _share_said(decaying, "reaches_goal")
    k = int(sum(decaying.per_seed["reaches_goal"]))
    low, high = newcombe(k, 20, 0, 20)
    assert (
        f"in {share} ({ends}), {round(100 * k / 20)} points more than with ε = 0 "
        f"({round(100 * low)}–{round(100 * high)})." in text
    )


@pytest.mark.slow
def test_too_much_exploration_never_exploits(results: dict[str, ExperimentResult]) -> None:
    result = results["too-much-exploration"]
    random, balanced = result.arm("ε = 1"), result.arm("ε = 0.1")
    decaying = result.arm("ε 1 → 0.01 (linear)")
    assert random.mean("late_return") < -100
    assert balanced.mean("late_return") > -5 and decaying.mean("late_return") > -5
    assert random.mean("reaches_goal") >= 0.9  # off-policy: it learned, it just never used it
    mean, low, high, _ = hand_interval(random, "late_return")
    expected = f"{signed(mean, 1)} (95% interval {signed(low, 1)} to {signed(high, 1)})"
    assert expected in result.conclusion
    ends = stats.ttest_ind(
        decaying.per_seed["late_return"], balanced.per_seed["late_return"], equal_var=False
    ).confidence_interval(0.95)
    gap = decaying.mean("late_return") - balanced.mean("late_return")
    assert ends.low > 0  # decaying ε clearly beats a constant 0.1 at the end
    said = f"{fixed(gap, 1)} more than ε = 0.1 ({fixed(ends.low, 1)}–{fixed(ends.high, 1)})"
    assert said in result.conclusion


@pytest.mark.slow
def test_too_few_episodes_do_not_solve_the_maze(results: dict[str, ExperimentResult]) -> None:
    result = results["too-few-episodes"]
    shares = {arm.label: arm.mean("reaches_goal") for arm in result.arms}
    assert shares["10 episodes"] <= 0.1 and shares["30 episodes"] <= 0.2
    assert shares["1000 episodes"] >= 0.95
    assert result.arm("1000 episodes").mean("optimal") >= 0.9
    for arm in result.arms[1:]:
        share, ends = _share_said(arm, "reaches_goal")
        assert f"{share} ({ends}) after {arm.label.split()[0]}" in result.conclusion


@pytest.mark.slow
def test_no_wall_penalty_teaches_standing_still(results: dict[str, ExperimentResult]) -> None:
    result = results["no-wall-penalty"]
    free, rules = result.arm("wall 0"), result.arm("wall −5")
    assert free.mean("bumps_first") >= 0.9 and free.mean("reaches_goal") <= 0.1
    assert rules.mean("reaches_goal") >= 0.95 and rules.mean("bumps_first") == 0.0
    share, ends = _share_said(free, "bumps_first")
    assert f"its first move is a bump in {share} of 20 seeds (95% interval {ends})" in (
        result.conclusion
    )
    share, ends = _share_said(rules, "reaches_goal")
    assert f"with a bump costing −5 it reaches the goal in {share} ({ends})" in result.conclusion
