"""The page in headless Chromium: the simulator, designer, trainer, examples and quiz."""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path

import pytest
from playwright.sync_api import ConsoleMessage, Page, expect

from rewardlab.agents.config import SCHEDULES
from rewardlab.agents.learners import LEARNERS
from rewardlab.cli.quiz import guessing
from rewardlab.envs.mdp import Event, describe
from rewardlab.lessons.quiz import MARK_BLANK, MARK_RIGHT, MARK_WRONG, QUESTIONS, served
from rewardlab.limits import (
    DEFAULT_TRACE,
    MAX_EPISODES,
    MAX_STEPS_WEB,
    NAME_LENGTH,
    SLIP_BELOW,
    WEB_MAX_SIDE,
    WEB_MIN_SIDE,
)
from rewardlab.web.fields import FIELDS
from tests.web.conftest import live_server

pytestmark = pytest.mark.browser

# The labels the page builds from the limits it is served.
EPISODES = f"Episodes (1–{MAX_EPISODES})"
TIME_LIMIT = f"Time limit in moves (1–{MAX_STEPS_WEB})"
SLIP = f"Slip chance (0 to below {SLIP_BELOW:g})"


@pytest.fixture
def lab(page: Page, base_url: str) -> Iterator[Page]:
    """The lab page, fully loaded, failing the test on any JavaScript error."""
    problems: list[str] = []

    def on_console(message: ConsoleMessage) -> None:
        # Chromium logs every 4xx answer; the tests provoke those on purpose.
        refused = message.text.startswith(
            "Failed to load resource: the server responded with a status of 4"
        )
        if message.type == "error" and not refused:
            problems.append(message.text)

    page.on("console", on_console)
    page.on("pageerror", lambda error: problems.append(str(error)))
    page.goto(base_url + "/")
    expect(page.locator("body")).to_have_attribute("data-ready", "yes")
    yield page
    assert problems == []


def readout(page: Page) -> tuple[str, str, str]:
    return (
        page.get_by_test_id("current-reward").inner_text(),
        page.get_by_test_id("total-reward").inner_text(),
        page.get_by_test_id("message").inner_text(),
    )


def bars(page: Page) -> list[str]:
    return page.get_by_test_id("reward-graph").get_by_test_id("reward-bar").all_inner_texts()


def test_moves_pay_the_chapter_rewards_and_add_labelled_bars(lab: Page) -> None:
    expect(lab.get_by_test_id("grid")).to_contain_text("🤖")
    assert readout(lab) == ("0", "0", "Start moving the robot.")
    lab.get_by_test_id("move-right").click()
    assert readout(lab) == ("−1", "−1", "moved right: −1")
    lab.get_by_test_id("move-up").click()  # the top edge
    assert readout(lab) == ("−5", "−6", "hit the wall: −5")
    lab.get_by_test_id("move-right").click()
    lab.get_by_test_id("move-down").click()  # into the danger at row 2, column 3
    assert readout(lab) == ("−10", "−17", "entered danger: −10")
    bar_list = lab.get_by_test_id("reward-bar")
    expect(bar_list).to_have_count(4)
    assert [re.sub(r"\s+", " ", text).split(" ")[0] for text in bars(lab)] == [
        "−1",
        "−5",
        "−1",
        "−10",
    ]
    assert "negative" in (bar_list.nth(1).get_attribute("class") or "")
    # A bar names what happened in the library's words: "hit the wall", not its label "wall".
    expect(bar_list.nth(1)).to_have_attribute(
        "aria-label", f"Move 2, up, {Event.WALL.message}: reward −5"
    )
    expect(bar_list.nth(0)).to_have_attribute("aria-label", "Move 1, right: reward −1")


def test_the_goal_ends_play_until_reset(lab: Page) -> None:
    for move in ["right"] * 4 + ["down"] * 4:
        lab.get_by_test_id(f"move-{move}").click()
    current, total, message = readout(lab)
    assert (current, total) == ("+10", "+3")  # signed, as on the bars
    assert message == "reached the goal: +10. Total +3 in 8 moves. Press Reset to play again."
    expect(lab.get_by_test_id("reward-bar").last).to_have_class(re.compile("positive"))
    lab.get_by_test_id("move-left").click()
    lab.get_by_test_id("move-left").click()
    # The summary already says what to do: it stays as it was, and the Reset button is nudged.
    assert (
        readout(lab)[2] == "reached the goal: +10. Total +3 in 8 moves. Press Reset to play again."
    )
    expect(lab.get_by_test_id("reset")).to_have_class(re.compile("nudge"))
    expect(lab.get_by_test_id("reward-bar")).to_have_count(8)
    lab.get_by_test_id("reset").click()
    assert readout(lab) == ("0", "0", "Start moving the robot.")
    expect(lab.get_by_test_id("reward-bar")).to_have_count(0)
    expect(lab.locator("[data-testid=grid] .cell.robot")).to_have_attribute("data-state", "0")


def test_arrow_keys_move_the_robot(lab: Page) -> None:
    lab.get_by_test_id("grid").focus()
    lab.keyboard.press("ArrowRight")
    lab.keyboard.press("ArrowDown")
    lab.keyboard.press("ArrowUp")
    lab.keyboard.press("ArrowUp")
    assert readout(lab) == ("−5", "−8", "hit the wall: −5")
    expect(lab.get_by_test_id("reward-bar")).to_have_count(4)
    expect(lab.locator("[data-testid=grid] .cell.robot")).to_have_attribute("data-state", "1")


def test_the_map_picker_loads_another_map(lab: Page) -> None:
    lab.get_by_test_id("map-picker").select_option("classroom")
    expect(lab.locator("[data-testid=grid] [role=row]")).to_have_count(6)
    expect(lab.locator("[data-testid=grid] .cell.kind-wall").first).to_contain_text("wall")
    lab.get_by_test_id("move-right").click()
    lab.get_by_test_id("move-down").click()  # onto a desk: a wall
    assert readout(lab) == ("−5", "−6", "hit the wall: −5")


def test_the_designer_shows_validation_errors_in_place(lab: Page) -> None:
    status = lab.get_by_test_id("design-status")
    expect(status).to_contain_text("Valid 5 × 5")
    lab.get_by_label("🧱 Wall").check()
    lab.get_by_role("gridcell", name="Row 4, column 5: empty").click()
    lab.get_by_role("gridcell", name="Row 5, column 4: empty").click()
    expect(status).to_contain_text("no goal can be reached from the start")
    expect(lab.locator("#design-text")).to_have_attribute("aria-invalid", "true")
    expect(lab.locator("#design-play")).to_be_disabled()
    lab.get_by_label("⬜ Empty").check()
    lab.get_by_role("gridcell", name="Row 4, column 5: wall").click()
    expect(status).to_contain_text("Valid")
    lab.get_by_role("gridcell", name="Row 1, column 1: start").click()
    expect(status).to_contain_text("no start")
    lab.get_by_label("🚪 Start").check()
    lab.get_by_role("gridcell", name="Row 1, column 1: empty").click()
    lab.get_by_label("Reach goal").fill("")
    expect(lab.locator("#err-goal")).to_contain_text("goal")
    expect(lab.get_by_label("Reach goal")).to_have_attribute("aria-invalid", "true")
    lab.get_by_label("Reach goal").fill("50")
    expect(status).to_contain_text("Valid")


def test_a_design_is_saved_reloaded_and_played(lab: Page) -> None:
    lab.locator("#design-rows").fill("3")
    lab.locator("#design-cols").fill("4")
    lab.locator("#design-resize").click()
    lab.get_by_label("Reach goal").fill("20")
    danger_mode = lab.locator("#design-rules [name=danger_mode]")
    time_limit = lab.get_by_label(TIME_LIMIT)
    danger_mode.select_option("end")
    time_limit.fill("30")
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid 3 × 4")
    lab.locator("#design-name").fill("corridor")
    lab.locator("#design-save").click()
    expect(lab.get_by_test_id("design-status")).to_contain_text("Saved “corridor”")
    lab.locator("#design-text").fill("S . . .\n. . . .\n. . . .")
    danger_mode.select_option("restart")
    time_limit.fill("100")
    expect(lab.get_by_test_id("design-status")).to_contain_text("no goal")
    lab.locator("#design-saved").select_option(label="corridor")
    lab.locator("#design-load").click()
    expect(lab.locator("#design-text")).to_have_value("S . . .\n. . . .\n. . . G")
    expect(danger_mode).to_have_value("end")
    expect(time_limit).to_have_value("30")
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid 3 × 4")
    lab.locator("#design-play").click()
    for move in ["right"] * 3 + ["down"] * 2:
        lab.get_by_test_id(f"move-{move}").click()
    assert readout(lab)[:2] == ("+20", "+16")


def test_the_designer_works_from_the_keyboard(lab: Page) -> None:
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid")
    lab.get_by_role("gridcell", name="Row 1, column 1: start").focus()
    lab.keyboard.press("ArrowRight")
    lab.keyboard.press("ArrowDown")
    lab.keyboard.press("Enter")  # the palette starts on danger
    expect(lab.get_by_role("gridcell", name="Row 2, column 2: danger")).to_be_focused()
    expect(lab.locator("#design-text")).to_have_value(re.compile(r"^S \. \. \. \.\n\. X X"))


def test_a_training_run_is_shown(lab: Page) -> None:
    trainer = lab.locator("#trainer")
    trainer.get_by_label(EPISODES).fill("300")
    lab.get_by_test_id("train-run").click()
    expect(lab.get_by_test_id("train-status")).to_contain_text("reached the goal in 8 steps")
    curve = lab.get_by_test_id("learning-curve")
    expect(curve.get_by_test_id("curve")).to_have_count(1)
    expect(curve.locator("path.raw")).to_have_count(1)
    expect(lab.get_by_test_id("q-table").locator("tbody tr")).to_have_count(25)
    # Every cell but the goal has at least one best-move arrow.
    arrows = lab.get_by_test_id("policy-grid").locator(".gv-arrow")
    assert len(set(arrows.evaluate_all("a => a.map((x) => x.dataset.state)"))) == 24
    lab.get_by_test_id("trace-next").click()
    expect(lab.get_by_test_id("trace")).to_contain_text(f"Q-learning update 2 of {DEFAULT_TRACE}")
    formula = lab.get_by_test_id("trace").locator("[data-testid=trace-formula]")
    expect(formula).to_have_text(
        re.compile(r"^Q\(s,a\) ← −?\d+\.\d\d \+ 0\.1 × \(.*\) = −?\d+\.\d\d$")
    )
    lab.get_by_test_id("train-animate").click()
    expect(lab.locator("#train-path")).to_have_text(
        "Step 8 of 8 · return so far +3: reached the goal in 8 steps (total reward +3).",
        timeout=5000,
    )
    expect(lab.get_by_test_id("train-compare")).to_contain_text("Trained robot: +3 in 8 moves")


def test_training_compares_with_manual_play(lab: Page) -> None:
    for move in ["down"] * 4 + ["right"] * 4:
        lab.get_by_test_id(f"move-{move}").click()
    lab.get_by_test_id("train-run").click()
    expect(lab.get_by_test_id("train-compare")).to_contain_text(
        "Your best by hand on “chapter”: +3"
    )


def test_a_bad_setting_is_named_next_to_its_field(lab: Page) -> None:
    lab.locator("#trainer").get_by_label("α learning rate").fill("2")
    lab.get_by_test_id("train-run").click()
    expect(lab.locator("#err-alpha")).to_contain_text("alpha")
    expect(lab.get_by_test_id("train-status")).to_contain_text("Not trained")


def test_the_examples_show_their_real_output(lab: Page) -> None:
    expect(lab.locator("[data-example='8.12'] .output")).to_contain_text(
        "Updated Q-Value: 1.4500000000000002"
    )
    expect(lab.locator("[data-example='8.10'] .code")).to_contain_text("robot_position = 0")


def test_the_quiz_scores_mixed_answers_and_stores_the_attempt(lab: Page) -> None:
    questions = lab.get_by_test_id("quiz-question")
    expect(questions).to_have_count(10)
    expect(questions.first.get_by_role("radio")).to_have_count(2)
    right = ["True", "The agent", "True", QUESTIONS[3].right().text, "True", "True"]
    for index, text in enumerate(right):
        questions.nth(index).get_by_role("radio", name=text, exact=True).check()
    questions.nth(6).get_by_role("radio", name="False").check()
    questions.nth(7).get_by_role("radio", name="A large penalty").check()
    lab.locator("#quiz-name").fill("Zara")
    with lab.expect_request("**/api/quiz/grade") as sent:
        lab.get_by_test_id("quiz-submit").click()
    body = sent.value.post_data_json
    assert body is not None
    answers = body["answers"]
    assert (answers["q2"], answers["q8"], answers["q10"]) == ("agent", "large-penalty", None)
    expect(lab.get_by_test_id("quiz-score")).to_have_text("5")
    shown = [text.strip() for text in questions.nth(7).locator("label").all_inner_texts()]
    place = shown.index("A large positive reward") + 1
    expect(questions.nth(7)).to_contain_text(
        f"The answer is option {place}, “A large positive reward”"
    )
    expect(questions.nth(9)).to_contain_text("Left blank")
    expect(lab.get_by_test_id("quiz-attempts")).to_contain_text("Zara: 5")


def test_the_page_shows_the_options_in_the_order_its_attempt_number_gives(lab: Page) -> None:
    with lab.expect_response(re.compile(r"/api/quiz$")) as answer:
        lab.reload()
    expect(lab.locator("body")).to_have_attribute("data-ready", "yes")
    questions = lab.get_by_test_id("quiz-question")
    for index, question in enumerate(served(answer.value.json()["attempt"])):
        radios = questions.nth(index).get_by_role("radio")
        values = radios.evaluate_all("inputs => inputs.map((input) => input.value)")
        assert values == [option.id for option in question.options]
        shown = questions.nth(index).locator("label").all_inner_texts()
        assert [text.strip() for text in shown] == [option.text for option in question.options]


def test_the_quiz_says_what_a_blind_guess_is_worth(lab: Page) -> None:
    # The page works it out from the marks it is served; the terminal from the bank's.
    expect(lab.get_by_test_id("quiz-guessing")).to_have_text(guessing(QUESTIONS))
    expect(lab.locator("#s8-17")).not_to_contain_text("guessing has a cost")


def test_a_stored_attempt_survives_a_server_restart(page: Page, tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'restart.sqlite3'}"
    with live_server(url) as first:
        page.goto(first + "/")
        expect(page.locator("body")).to_have_attribute("data-ready", "yes")
        page.get_by_test_id("quiz-question").first.get_by_role("radio", name="True").check()
        page.locator("#quiz-name").fill("Omar")
        page.get_by_test_id("quiz-submit").click()
        expect(page.get_by_test_id("quiz-score")).to_have_text("1")
    with live_server(url) as second:
        page.goto(second + "/")
        expect(page.get_by_test_id("quiz-attempts")).to_contain_text("Omar: 1")


def train(page: Page, **fields: str) -> None:
    """Fill the trainer's fields by label, press Train and wait for the result."""
    trainer = page.locator("#trainer")
    for label, value in fields.items():
        trainer.get_by_label(label, exact=True).fill(value)
    status = page.get_by_test_id("train-status")
    page.get_by_test_id("train-run").click()
    expect(status).not_to_have_text("Training on the server…")


def test_the_training_status_reads_as_sentences(lab: Page) -> None:
    lab.locator("#trainer").get_by_label(EPISODES).fill("1")
    lab.get_by_test_id("train-run").click()
    status = lab.get_by_test_id("train-status")
    expect(status).to_have_text(
        re.compile(
            r"^Trained 1 episode of Q-learning in [\d.]+ s \(\w+\)\. Its learned path: "
            r"[a-z][^.]*\. In 100 test runs following its policy, \d+% reached the goal"
            r"( and \d+% ran out of time)?\. Its greedy policy is (optimal|not optimal)"
        )
    )
    # One episode is one point on the curve: drawn as a dot.
    expect(lab.get_by_test_id("learning-curve").locator("svg circle.dot")).to_have_count(1)


def test_tied_best_moves_are_marked_in_the_policy_grid(lab: Page) -> None:
    lab.locator("#trainer").get_by_label(EPISODES).fill("1")
    lab.get_by_test_id("train-run").click()
    grid = lab.get_by_test_id("policy-grid")
    # After one episode the far corner has never been tried: all four moves tie at 0, and
    # the cell shows an arrow for each (up, right, down, left), in the tie colour.
    corner = grid.locator(".gv-arrow.tie[data-state='23']")
    expect(corner).to_have_count(4)
    assert corner.evaluate_all("a => a.map((x) => x.dataset.move)") == [
        "up",
        "right",
        "down",
        "left",
    ]
    expect(grid.locator(".cell[data-state='23']")).to_contain_text(
        "best moves tie: up or right or down or left"
    )
    expect(lab.locator("#train-learned .legend")).to_contain_text(
        "several arrows from one cell are a tie"
    )


def test_retraining_stops_the_path_animation(lab: Page) -> None:
    lab.locator("#train-map").select_option("maze")
    lab.get_by_test_id("train-run").click()
    expect(lab.get_by_test_id("train-status")).to_contain_text("Its learned path")
    lab.get_by_test_id("train-animate").click()
    expect(lab.locator("#train-path")).to_have_text(re.compile(r"^Step [0-9] of 14 · "))
    lab.locator("#train-map").select_option("line")
    lab.get_by_test_id("train-run").click()
    expect(lab.get_by_test_id("policy-grid").locator("[role=row]")).to_have_count(1)
    lab.wait_for_timeout(1000)  # three ticks of the old timer, had it kept running
    expect(lab.locator("#train-path")).to_have_text("")
    expect(lab.get_by_test_id("policy-grid").locator("[role=row]")).to_have_count(1)
    expect(lab.get_by_test_id("policy-grid").locator(".cell.robot")).to_have_attribute(
        "data-state", "0"
    )


def test_the_schedule_decides_which_exploration_fields_apply(lab: Page) -> None:
    trainer = lab.locator("#trainer")
    schedule = trainer.get_by_label("Exploration schedule")
    epsilon = trainer.locator("[name=epsilon]")
    floor = trainer.get_by_label("ε floor")
    tau = trainer.get_by_label("τ temperature")
    expect(floor).to_be_hidden()
    expect(tau).to_be_hidden()
    schedule.select_option("linear")
    expect(floor).to_be_enabled()
    expect(trainer.locator("#train-epsilon-label")).to_have_text("ε at the start")
    expect(lab.get_by_test_id("schedule-hint")).to_contain_text("to the floor over the first 80%")
    schedule.select_option("softmax")
    expect(epsilon).to_be_disabled()
    expect(floor).to_be_hidden()
    expect(tau).to_be_enabled()
    expect(trainer.locator("#train-epsilon-label")).to_have_text("ε (not used by softmax)")
    tau.fill("0")
    lab.get_by_test_id("train-run").click()
    expect(lab.locator("#err-temperature")).to_contain_text("temperature")
    expect(tau).to_have_attribute("aria-invalid", "true")
    tau.fill("0.5")
    lab.get_by_test_id("train-run").click()
    expect(lab.get_by_test_id("train-status")).to_contain_text("Trained 500 episodes")
    schedule.select_option("random")
    expect(epsilon).to_be_disabled()
    expect(tau).to_be_hidden()


def test_a_played_design_can_be_picked_again(lab: Page) -> None:
    lab.locator("#design-rows").fill("3")
    lab.locator("#design-cols").fill("4")
    lab.locator("#design-resize").click()
    lab.locator("#design-name").fill("corridor")
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid 3 × 4")
    lab.locator("#design-play").click()
    picker = lab.get_by_test_id("map-picker")
    expect(picker.locator("option:checked")).to_have_text("corridor (your design)")
    picker.select_option("chapter")
    expect(lab.locator("[data-testid=grid] [role=row]")).to_have_count(5)
    picker.select_option(label="corridor (your design)")
    expect(lab.locator("[data-testid=grid] [role=row]")).to_have_count(3)
    lab.get_by_test_id("move-right").click()
    assert readout(lab) == ("−1", "−1", "moved right: −1")


def test_the_trainer_keeps_the_design_and_trains_on_its_current_state(lab: Page) -> None:
    lab.locator("#design-rows").fill("3")
    lab.locator("#design-cols").fill("4")
    lab.locator("#design-resize").click()
    lab.get_by_label("Reach goal").fill("20")
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid 3 × 4")
    lab.locator("#design-train").click()
    picker = lab.locator("#train-map")
    picker.select_option("chapter")
    picker.select_option("design")
    lab.get_by_label("Reach goal").fill("50")  # an edit after "Train on it"
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid 3 × 4")
    lab.get_by_test_id("train-run").click()
    expect(lab.get_by_test_id("train-compare")).to_contain_text("Trained robot: +46 in 5 moves")
    expect(lab.get_by_test_id("policy-grid").locator("[role=row]")).to_have_count(3)


def test_copying_a_map_keeps_its_rules(lab: Page) -> None:
    designer = lab.locator("#designer")
    designer.locator("#design-from").select_option("cliff")
    designer.locator("#design-copy").click()
    expect(designer.get_by_label("Enter danger")).to_have_value("-100")
    expect(designer.locator("[name=danger_mode]")).to_have_value("restart")
    expect(designer.get_by_label(TIME_LIMIT)).to_have_value("1000")
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid 4 × 12")
    designer.locator("#design-play").click()
    expect(lab.locator("#sim-rules")).to_have_text(
        "Rewards: goal −1, normal move −1, wall or edge −1, danger −100 (then the robot goes "
        "back to the start). Time limit: 1000 moves, then the episode stops."
    )
    lab.get_by_test_id("move-right").click()  # off the cliff, and back to the start
    assert readout(lab) == ("−100", "−100", "entered danger: −100, back to the start")
    expect(lab.locator("[data-testid=grid] .cell.robot")).to_have_attribute("data-state", "36")

    designer.locator("#design-from").select_option("slippery")
    designer.locator("#design-copy").click()
    expect(designer.get_by_label(SLIP)).to_have_value("0.6667")
    expect(designer.locator("[name=danger_mode]")).to_have_value("end")
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid 4 × 4")
    designer.locator("#design-play").click()
    expect(lab.locator("#sim-rules")).to_contain_text("Slippery: a move goes sideways 67%")

    designer.locator("#design-from").select_option("two-goals")
    designer.locator("#design-copy").click()
    expect(designer.get_by_label("Reach small goal ⭐")).to_have_value("2")
    designer.get_by_label("⭐ Small goal").check()
    lab.get_by_role("gridcell", name="Row 1, column 1: empty").click()
    expect(lab.get_by_role("gridcell", name="Row 1, column 1: small goal")).to_have_text("⭐")
    expect(lab.locator("#design-text")).to_have_value(re.compile(r"^g \. \. "))


def test_a_slip_names_the_direction_the_robot_really_went(lab: Page) -> None:
    said = lab.evaluate(
        """async () => {
          const { World, describe, direction } = await import("/static/js/world.js");
          const meta = await (await fetch("/api/meta")).json();
          const world = new World(await (await fetch("/api/maps/slippery")).json());
          const right = world.actionIndex("right");
          const out = [];
          world.prob[0][right].forEach((p, k) => {
            const outcome = {
              nextState: world.next_state[0][right][k], reward: world.reward[0][right][k],
              event: world.event[0][right][k], slipped: world.slipped[0][right][k],
            };
            const went = outcome.slipped ? direction(world, 0, outcome.nextState) : "right";
            out.push(describe(outcome, meta, went));
          });
          return out.sort();
        }"""
    )
    # From the start (top left), "right" goes right, or slips down (ice) or up (the edge).
    assert said == ["moved right: +0", "slipped and hit the wall: +0", "slipped and moved down: +0"]


REWARDS = [-5.0, 0.0, 10.0, -0.5, 2.25, 1 / 3, 100.0625, 1e-5, -1000.0, 123.4567]


def test_the_page_describes_every_outcome_in_the_librarys_words(lab: Page) -> None:
    cases = [
        {"event": event.label, "slipped": slipped, "reward": reward}
        for event in Event
        for slipped in (False, True)
        for reward in REWARDS
    ]
    said = lab.evaluate(
        """async (cases) => {
          const { describe } = await import("/static/js/world.js");
          const meta = await (await fetch("/api/meta")).json();
          return cases.map((outcome) => [describe(outcome, meta), describe(outcome, meta, "left")]);
        }""",
        cases,
    )
    for case, (plain, directed) in zip(cases, said, strict=True):
        event, reward, slipped = str(case["event"]), float(case["reward"]), bool(case["slipped"])
        library = describe(Event[event.upper()], reward, slipped)
        assert plain == library, case
        # A move also says which way it went; nothing else changes.
        moved = Event.MOVE.message
        if case["event"] == "move":
            library = library.replace(moved, f"{moved} left", 1)
        assert directed == library, case


def _js(value: float) -> str:
    """A number as JavaScript writes it in an attribute: 1, not 1.0."""
    return str(int(value)) if float(value).is_integer() else str(value)


LIMITED_INPUTS = {
    "#design-rows": "side",
    "#design-cols": "side",
    "#design-rules [name=slip]": "slip",
    "#design-rules [name=max_steps]": "max_steps",
    **{f"#design-rewards [name={name}]": "reward" for name in ("goal", "step", "wall", "danger")},
    "#design-rewards [name=small_goal]": "reward",
    **{
        f"#train-form [name={name}]": name
        for name in (
            "alpha",
            "gamma",
            "epsilon",
            "epsilon_min",
            "temperature",
            "episodes",
            "seed",
            "seeds",
        )
    },
}


def test_the_inputs_carry_the_limits_the_server_serves(lab: Page) -> None:
    served = lab.evaluate("async () => (await (await fetch('/api/meta')).json()).limits.fields")
    for selector, field in LIMITED_INPUTS.items():
        bound = served[field]
        assert (bound["min"], bound["max"]) == (FIELDS[field].low, FIELDS[field].high), field
        expect(lab.locator(selector)).to_have_attribute("min", _js(bound["min"]))
        expect(lab.locator(selector)).to_have_attribute("max", _js(bound["max"]))
    assert served["side"]["max"] == WEB_MAX_SIDE and served["slip"]["max"] == SLIP_BELOW
    expect(lab.locator("#design-cols")).to_have_attribute("max", f"{WEB_MAX_SIDE}")
    expect(lab.locator("#train-form [name=episodes]")).to_have_attribute("max", f"{MAX_EPISODES}")
    expect(lab.locator("#designer legend").first).to_have_text(
        f"Grid size ({WEB_MIN_SIDE}–{WEB_MAX_SIDE})"
    )
    for label in (EPISODES, TIME_LIMIT, SLIP):
        expect(lab.get_by_label(label)).to_have_count(1)
    for name in ("#design-name", "#quiz-name"):
        expect(lab.locator(name)).to_have_attribute("maxlength", f"{NAME_LENGTH}")
    lab.locator("#design-rows").fill(f"{WEB_MAX_SIDE + 1}")
    lab.locator("#design-resize").click()
    expect(lab.get_by_test_id("design-status")).to_have_text(
        f"Rows and columns must each be {FIELDS['side'].words()} (got {WEB_MAX_SIDE + 1} × 5)."
    )


def test_the_pickers_offer_the_librarys_learners_and_schedules(lab: Page) -> None:
    algo = lab.locator("#train-form [name=algo] option")
    expect(algo).to_have_count(len(LEARNERS))
    for index, learner in enumerate(LEARNERS.values()):
        expect(algo.nth(index)).to_have_attribute("value", learner.name)
        expect(algo.nth(index)).to_have_text(learner.label)
        expect(algo.nth(index)).to_have_attribute("title", learner.summary)
    schedule = lab.locator("#train-form [name=schedule] option")
    assert schedule.evaluate_all("options => options.map((o) => o.value)") == list(SCHEDULES)
    expect(lab.locator("#train-form [name=algo]")).to_have_value(next(iter(LEARNERS)))


def test_the_quiz_rules_quote_the_marks_the_server_grades_with(lab: Page) -> None:
    marks = lab.locator("#s8-17 [data-mark]")
    assert marks.all_inner_texts() == [f"{MARK_RIGHT:+g}", f"−{-MARK_WRONG:g}", f"{MARK_BLANK:g}"]


def test_a_line_map_shows_only_left_and_right_and_its_time_limit(lab: Page) -> None:
    lab.get_by_test_id("map-picker").select_option("line")
    expect(lab.get_by_test_id("move-up")).to_be_hidden()
    expect(lab.get_by_test_id("move-down")).to_be_hidden()
    expect(lab.get_by_test_id("move-right")).to_be_visible()
    expect(lab.locator("#sim-rules")).to_contain_text("Time limit: ")
    lab.get_by_test_id("map-picker").select_option("chapter")
    expect(lab.get_by_test_id("move-up")).to_be_visible()


def test_a_phone_keeps_its_place_and_fits_the_cliff(lab: Page) -> None:
    lab.set_viewport_size({"width": 390, "height": 800})
    # Scroll anchoring off: any scrolling left is the page's own doing.
    lab.evaluate("document.documentElement.style.overflowAnchor = 'none'")
    lab.get_by_test_id("grid").evaluate(
        "g => { g.scrollIntoView({ block: 'start', behavior: 'instant' });"
        " g.focus({ preventScroll: true }); }"
    )
    before = lab.evaluate("window.scrollY")
    assert before > 0
    for move in ["ArrowRight", "ArrowLeft"] * 7:  # keys: no click scrolls the page for us
        lab.keyboard.press(move)
    expect(lab.get_by_test_id("reward-bar")).to_have_count(14)
    lab.wait_for_timeout(500)
    assert lab.evaluate("window.scrollY") == before
    graph = lab.get_by_test_id("reward-graph")
    assert graph.evaluate("g => g.scrollLeft + g.clientWidth >= g.scrollWidth - 1")
    lab.get_by_test_id("map-picker").select_option("cliff")
    expect(lab.locator("[data-testid=grid] [role=row]")).to_have_count(4)
    goal = lab.locator("[data-testid=grid] .cell.kind-goal")
    box = goal.bounding_box()
    assert box is not None and box["x"] + box["width"] <= 390
    assert lab.evaluate("document.documentElement.scrollWidth") <= 390


def test_a_32_by_32_design_stays_inside_its_panel(lab: Page) -> None:
    lab.set_viewport_size({"width": 1280, "height": 900})
    lab.locator("#design-rows").fill("32")
    lab.locator("#design-cols").fill("32")
    lab.locator("#design-resize").click()
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid 32 × 32")
    panel = lab.locator("#designer").bounding_box()
    assert panel is not None
    for part in ["#design-grid", "#design-text"]:
        box = lab.locator(part).bounding_box()
        assert box is not None and box["x"] + box["width"] <= panel["x"] + panel["width"], part
    assert lab.locator("#design-text").get_attribute("wrap") == "off"
    assert lab.evaluate("document.documentElement.scrollWidth") <= 1280


def test_the_designer_shows_an_error_once_beside_its_field(lab: Page) -> None:
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid")
    lab.get_by_label(SLIP).fill("1")
    expect(lab.locator("#err-slip")).to_have_text(
        "✗ The slip chance must be a number from 0 up to, but not including, 1 (got 1)."
    )
    status = lab.get_by_test_id("design-status")
    expect(status).to_have_text(
        "✗ Not valid yet: one setting needs fixing (marked in red, with the reason beside it)."
    )
    expect(lab.get_by_label(SLIP)).to_have_attribute("aria-invalid", "true")


def test_clearing_the_quiz_keeps_the_name_and_an_empty_attempt_is_not_saved(lab: Page) -> None:
    questions = lab.get_by_test_id("quiz-question")
    expect(questions).to_have_count(10)
    lab.locator("#quiz-name").fill("Lena")
    lab.get_by_test_id("quiz-submit").click()
    expect(lab.locator("#quiz-summary")).to_have_text(
        " Nothing answered yet, so nothing was saved: choose an answer for at least one "
        "question, then submit."
    )
    expect(lab.get_by_test_id("quiz-attempts")).not_to_contain_text("Lena")
    questions.first.get_by_role("radio", name="True").check()
    lab.get_by_test_id("quiz-submit").click()
    expect(lab.get_by_test_id("quiz-score")).to_have_text("1")
    expect(lab.locator("#quiz-summary")).to_have_text(
        " out of 10: 1 right (+1), 0 wrong (0), 9 blank (0)."
    )
    lab.locator("#quiz-clear").click()
    expect(lab.locator("#quiz-name")).to_have_value("Lena")
    expect(questions.first.get_by_role("radio", name="True")).not_to_be_checked()
    expect(lab.get_by_test_id("quiz-score")).to_have_text("0")
