"""The page says what the library says: each learner's updates in its own terms, the test
runs' endings and the diagnosis, the greedy policy beside the training return, and the
small goal and danger in the simulator told apart from the goal.

Each test stands for a sentence the page once got wrong: every learner explained as
Q-learning, the small goal called the goal, ε = 0 "winning" on a chart of exploring
returns, a danger step that sent the robot back to the start said as a plain danger step.
"""

from __future__ import annotations

import re
from typing import Any

import pytest
from playwright.sync_api import Page, expect

from rewardlab.agents.learners import LEARNERS
from rewardlab.envs.mdp import Ending, Event
from rewardlab.envs.numbers import percent, reward
from tests.web.test_browser import EPISODES, TIME_LIMIT, lab, readout

__all__ = ["lab"]

pytestmark = pytest.mark.browser

AGAIN = "Press Reset to play again."


def trained(page: Page, *, map_name: str | None = None, **fields: str) -> dict[str, Any]:
    """Fill the trainer's fields by label, train, and return the run the server sent."""
    if map_name is not None:
        page.locator("#train-map").select_option(map_name)
    trainer = page.locator("#trainer")
    for label, value in fields.items():
        trainer.get_by_label(label, exact=True).fill(value)
    with page.expect_response(re.compile(r"/api/train$")) as answer:
        page.get_by_test_id("train-run").click()
    expect(page.get_by_test_id("train-status")).to_contain_text("Trained")
    run: dict[str, Any] = answer.value.json()
    return run


SHOWN = """(view) => ({
  head: view.querySelector(".trace-head").textContent,
  ...Object.fromEntries(["move", "result", "formula"].map((part) =>
    [part, view.querySelector(`[data-testid=trace-${part}]`).textContent])),
})"""

RINGED = """(grid) => {
  const state = grid.querySelector(".cell.highlight").dataset.state;
  const arrows = grid.querySelectorAll(`.gv-arrow[data-state="${state}"]`);
  return { state: Number(state), moves: [...arrows].map((a) => a.dataset.move).sort() };
}"""


@pytest.mark.parametrize(
    ("algo", "updates"),
    [("sarsa", 20), ("expected_sarsa", 20), ("q_learning", 5), ("double_q", 5), ("monte_carlo", 5)],
)
def test_the_stepper_says_each_update_in_its_learners_own_terms(
    lab: Page, algo: str, updates: int
) -> None:
    learner = LEARNERS[algo]
    lab.locator("#train-form [name=algo]").select_option(algo)
    run = trained(lab, **{EPISODES: "300"})
    trace = run["trace"][:updates]
    assert len(trace) == updates
    names = ["up", "right", "down", "left"]
    view = lab.get_by_test_id("trace")
    following = lab.get_by_test_id("trace-next")
    for index, record in enumerate(trace):
        shown = view.evaluate(SHOWN)
        assert shown == {
            "head": f"{learner.label} update {index + 1} of {len(run['trace'])} · episode "
            f"{record['episode'] + 1} of 300, move {record['step'] + 1}",
            "move": record["move"],
            "result": record["result"],
            "formula": record["formula"],
        }, (index, record)
        if algo != "double_q":
            # The small grid is the one table being replayed, as it stood just before this
            # update; its ringed cell's ties are the record's (the ones the robot chose
            # among) unless the robot chose on an earlier table, which the page then says.
            ringed = lab.get_by_test_id("trace-grid").evaluate(RINGED)
            assert ringed["state"] == record["state"]
            chose_earlier = ringed["moves"] != sorted(names[a] for a in record["best"])
            if algo in ("q_learning", "expected_sarsa"):
                assert not chose_earlier, record  # they choose on the current table
            expect(view.get_by_test_id("trace-earlier")).to_have_count(int(chose_earlier))
        if index + 1 < len(trace):
            following.click()
    results = [record["result"] for record in trace if not record["terminated"]]
    if algo == "expected_sarsa":
        assert all("best Q-value" not in text and "weighted" in text for text in results)
    if algo == "sarsa":
        assert all("the move it takes next is" in text for text in results)
    if algo in ("sarsa", "expected_sarsa"):
        # The seed's first episode has a random move that happened to be a best one.
        lucky = [record["move"] for record in trace if record["choice"] == "random_best"]
        assert lucky and all("happened to be" in text for text in lucky)
    if algo == "double_q":
        # Two tables cannot be replayed on one: no grid, rather than a wrong one.
        expect(lab.get_by_test_id("trace-grid").locator(".cell")).to_have_count(0)


def test_the_status_says_the_small_goal_and_why_the_policy_is_not_optimal(lab: Page) -> None:
    run = trained(lab, map_name="two-goals", **{"ε exploration": "0", EPISODES: "300"})
    status = lab.get_by_test_id("train-status")
    shares = run["evaluation"]["endings"]
    assert shares["small_goal"] == 1.0 and run["diagnosis"]["kind"] == "explore"
    expect(status).to_contain_text(
        f"Its learned path: {run['rollout']['verdict']}. In 100 test runs following its "
        f"policy, {percent(shares['goal'])} {Ending.GOAL.words} and "
        f"{percent(shares['small_goal'])} {Ending.SMALL_GOAL.words}."
    )
    expect(lab.get_by_test_id("train-diagnosis")).to_have_text(run["diagnosis"]["text"])
    text = status.inner_text()
    assert "reached the goal in 100%" not in text and "try more episodes" not in text
    assert not re.search(r"\bstate \d", text)
    # The trained robot's walk names its ending too.
    expect(lab.get_by_test_id("train-compare")).to_contain_text(
        f"Trained robot: +1 in 2 moves ({Ending.SMALL_GOAL.words})"
    )


def test_the_chart_draws_each_runs_greedy_policy_beside_its_training_return(
    lab: Page,
) -> None:
    blind = trained(lab, map_name="two-goals", **{"ε exploration": "0"})
    curious = trained(lab, **{"ε exploration": "0.5"})
    chart = lab.get_by_test_id("learning-curve")
    lines = chart.get_by_test_id("greedy-curve")
    expect(lines).to_have_count(2)
    ends = []
    for line, run in zip(lines.all(), (blind, curious), strict=True):
        greedy = run["greedy"]
        dots = line.locator("circle.greedy-dot")
        expect(dots).to_have_count(len(greedy["episodes"]))
        last = dots.last
        assert float(last.get_attribute("data-return") or "nan") == greedy["returns"][-1]
        assert int(last.get_attribute("data-episodes") or -1) == run["episodes"]
        ends.append(float(last.get_attribute("cy") or "nan"))
    # The lesson: exploring earns less while training, yet learns the better route.
    assert curious["greedy"]["returns"][-1] > blind["greedy"]["returns"][-1]
    assert ends[1] < ends[0]  # higher on the chart
    # …while on the training return alone ε = 0 looks the better one.
    labels = chart.get_by_test_id("final-average").evaluate_all(
        "ts => ts.map((t) => [Number(t.dataset.series), t.textContent])"
    )
    training = {series: float(text.replace("−", "-")) for series, text in labels}
    assert training[1] > training[2], training
    greedy_labels = chart.get_by_test_id("greedy-final").evaluate_all(
        "ts => ts.map((t) => t.textContent)"
    )
    assert sorted(greedy_labels) == sorted(
        reward(run["greedy"]["returns"][-1]) for run in (blind, curious)
    )
    expect(chart.get_by_test_id("curve-key")).to_contain_text("training return, exploring")
    expect(chart.get_by_test_id("curve-key")).to_contain_text("greedy policy, no exploring")
    legend = lab.get_by_test_id("run")
    for index, run in enumerate((blind, curious)):
        expect(legend.nth(index)).to_contain_text(
            f"greedy policy, no exploring {reward(run['greedy']['returns'][-1])}"
        )
        expect(legend.nth(index)).to_contain_text("training return, exploring")
    # The read-out gives both lines of both runs.
    chart.locator(".chart-svg").focus()
    lab.keyboard.press("End")
    expect(chart.get_by_test_id("curve-readout")).to_contain_text(
        f"ε = 0.5: training return, exploring {reward(curious['returns'][-1])} this episode"
    )
    expect(chart.get_by_test_id("curve-readout")).to_contain_text(
        f"greedy policy, no exploring {reward(curious['greedy']['returns'][-1])} after "
        f"{curious['episodes']} episodes"
    )


def test_the_seeds_status_and_legend_write_returns_as_single_runs_do(lab: Page) -> None:
    lab.locator("#train-map").select_option("two-goals")
    trainer = lab.locator("#trainer")
    trainer.get_by_label("ε exploration", exact=True).fill("0")
    trainer.get_by_label(EPISODES, exact=True).fill("100")
    lab.locator("#train-form [name=seeds]").fill("2")
    with lab.expect_response(re.compile(r"/api/train/seeds$")) as answer:
        lab.get_by_test_id("train-seeds").click()
    runs = answer.value.json()["runs"]
    status = lab.get_by_test_id("train-status")
    walks = " and ".join(reward(one["path_return"]) for one in runs)
    expect(status).to_contain_text(f"Their greedy walks from the start earn {walks}.")
    # The seeds' test runs in the same words as a single run's, the small goal said apart.
    share = {
        label: sum(one["endings"][label] for one in runs) / len(runs)
        for label in ("goal", "small_goal")
    }
    expect(status).to_contain_text(
        f"on average over the seeds, {percent(share['goal'])} {Ending.GOAL.words} and "
        f"{percent(share['small_goal'])} {Ending.SMALL_GOAL.words}."
    )
    # Their greedy policies, averaged, are drawn and named like a single run's.
    greedy = sum(one["greedy"]["returns"][-1] for one in runs) / len(runs)
    chart = lab.get_by_test_id("learning-curve")
    expect(chart.get_by_test_id("greedy-curve")).to_have_count(1)
    expect(lab.get_by_test_id("run")).to_contain_text(
        f"greedy policy, no exploring {reward(greedy)}"
    )
    # No one-decimal number ("1.0") where single runs write "+1".
    said = status.inner_text() + lab.get_by_test_id("run").inner_text()
    assert not re.search(r"\d\.\d(?!\d)", said), said


def test_the_small_goal_ends_the_episode_in_its_own_words(lab: Page) -> None:
    lab.get_by_test_id("map-picker").select_option("two-goals")
    expect(lab.locator("[data-testid=grid] [role=row]")).to_have_count(3)
    lab.get_by_test_id("move-left").click()
    lab.get_by_test_id("move-left").click()
    current, total, message = readout(lab)
    assert (current, total) == ("+2", "+1")
    assert message == f"{Event.SMALL_GOAL.message}: +2. Total +1 in 2 moves. {AGAIN}"
    assert "Goal reached" not in message and Event.GOAL.message not in message
    expect(lab.get_by_test_id("reward-bar").last).to_have_attribute(
        "aria-label", f"Move 2, left, {Event.SMALL_GOAL.message}: reward +2"
    )


def test_the_cliff_sends_the_robot_back_to_the_start_and_says_so(lab: Page) -> None:
    lab.get_by_test_id("map-picker").select_option("cliff")
    expect(lab.locator("[data-testid=grid] [role=row]")).to_have_count(4)
    robot = lab.locator("[data-testid=grid] .cell.robot")
    start = robot.get_attribute("data-state")
    lab.get_by_test_id("move-right").click()
    assert readout(lab) == ("−100", "−100", f"{Event.DANGER.message}: −100, back to the start")
    expect(robot).to_have_attribute("data-state", start or "")


def _design(page: Page, text: str, *, danger_mode: str, time_limit: str) -> None:
    page.locator("#design-rows").fill("2")
    page.locator("#design-cols").fill("3")
    page.locator("#design-resize").click()
    page.locator("#design-text").fill(text)
    page.locator("#design-rules [name=danger_mode]").select_option(danger_mode)
    page.get_by_label(TIME_LIMIT).fill(time_limit)
    expect(page.get_by_test_id("design-status")).to_contain_text("Valid 2 × 3")
    page.locator("#design-play").click()


def test_an_ending_danger_cell_and_the_time_limit_say_how_the_episode_ended(lab: Page) -> None:
    _design(lab, "S X G\n. . .", danger_mode="end", time_limit="100")
    lab.get_by_test_id("move-right").click()
    assert readout(lab)[2] == (
        f"{Event.DANGER.message}: −10. The episode {Ending.DANGER.words}. "
        f"Total −10 in 1 move. {AGAIN}"
    )
    _design(lab, "S . G\n. . .", danger_mode="continue", time_limit="2")
    lab.get_by_test_id("move-up").click()
    lab.get_by_test_id("move-up").click()
    assert readout(lab)[2] == (
        f"{Event.WALL.message}: −5. The episode {Ending.TIME_LIMIT.words}. "
        f"Total −10 in 2 moves. {AGAIN}"
    )
