"""The page in headless Chromium: the simulator, designer, trainer, examples and quiz."""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path

import pytest
from playwright.sync_api import ConsoleMessage, Page, expect

from tests.web.conftest import live_server

pytestmark = pytest.mark.browser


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
    assert readout(lab) == ("-1", "-1", "moved right: -1")
    lab.get_by_test_id("move-up").click()  # the top edge
    assert readout(lab) == ("-5", "-6", "hit the wall: -5")
    lab.get_by_test_id("move-right").click()
    lab.get_by_test_id("move-down").click()  # into the danger at row 2, column 3
    assert readout(lab) == ("-10", "-17", "entered danger: -10")
    bar_list = lab.get_by_test_id("reward-bar")
    expect(bar_list).to_have_count(4)
    assert [re.sub(r"\s+", " ", text).split(" ")[0] for text in bars(lab)] == [
        "-1",
        "-5",
        "-1",
        "-10",
    ]
    assert "negative" in (bar_list.nth(1).get_attribute("class") or "")
    expect(bar_list.nth(1)).to_have_attribute("aria-label", "Move 2, up, wall: reward -5")


def test_the_goal_ends_play_until_reset(lab: Page) -> None:
    for move in ["right"] * 4 + ["down"] * 4:
        lab.get_by_test_id(f"move-{move}").click()
    current, total, message = readout(lab)
    assert (current, total) == ("10", "3")
    assert message.startswith("reached the goal: +10")
    expect(lab.get_by_test_id("reward-bar").last).to_have_class(re.compile("positive"))
    lab.get_by_test_id("move-left").click()
    assert readout(lab)[2] == "The episode is over: press Reset to start again."
    expect(lab.get_by_test_id("reward-bar")).to_have_count(8)
    lab.get_by_test_id("reset").click()
    assert readout(lab) == ("0", "0", "Start moving the robot.")
    expect(lab.get_by_test_id("reward-bar")).to_have_count(0)
    expect(lab.locator("[data-testid=grid] td.robot")).to_have_attribute("data-state", "0")


def test_arrow_keys_move_the_robot(lab: Page) -> None:
    lab.get_by_test_id("grid").focus()
    lab.keyboard.press("ArrowRight")
    lab.keyboard.press("ArrowDown")
    lab.keyboard.press("ArrowUp")
    lab.keyboard.press("ArrowUp")
    assert readout(lab) == ("-5", "-8", "hit the wall: -5")
    expect(lab.get_by_test_id("reward-bar")).to_have_count(4)
    expect(lab.locator("[data-testid=grid] td.robot")).to_have_attribute("data-state", "1")


def test_the_map_picker_loads_another_map(lab: Page) -> None:
    lab.get_by_test_id("map-picker").select_option("classroom")
    expect(lab.locator("[data-testid=grid] tr")).to_have_count(6)
    expect(lab.locator("[data-testid=grid] td.kind-wall").first).to_contain_text("wall")
    lab.get_by_test_id("move-right").click()
    lab.get_by_test_id("move-down").click()  # onto a desk: a wall
    assert readout(lab) == ("-5", "-6", "hit the wall: -5")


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
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid 3 × 4")
    lab.locator("#design-name").fill("corridor")
    lab.locator("#design-save").click()
    expect(lab.get_by_test_id("design-status")).to_contain_text("Saved “corridor”")
    lab.locator("#design-text").fill("S . . .\n. . . .\n. . . .")
    expect(lab.get_by_test_id("design-status")).to_contain_text("no goal")
    lab.locator("#design-saved").select_option(label="corridor")
    lab.locator("#design-load").click()
    expect(lab.locator("#design-text")).to_have_value("S . . .\n. . . .\n. . . G")
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid 3 × 4")
    lab.locator("#design-play").click()
    for move in ["right"] * 3 + ["down"] * 2:
        lab.get_by_test_id(f"move-{move}").click()
    assert readout(lab)[:2] == ("20", "16")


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
    trainer.get_by_label("Episodes (1–5000)").fill("300")
    lab.get_by_test_id("train-run").click()
    expect(lab.get_by_test_id("train-status")).to_contain_text("reached the goal in 8 steps")
    expect(lab.get_by_test_id("learning-curve").locator("svg path")).to_have_count(2)
    expect(lab.get_by_test_id("q-table").locator("tbody tr")).to_have_count(25)
    expect(lab.get_by_test_id("policy-grid").locator("td .arrow")).to_have_count(24)
    lab.get_by_test_id("trace-next").click()
    expect(lab.get_by_test_id("trace")).to_contain_text("Update 2 of 60")
    formula = lab.get_by_test_id("trace").locator("[data-testid=trace-formula]")
    expect(formula).to_have_text(re.compile(r"^Q\(s,a\) ← -?[\d.]+ \+ 0\.1 × \(.*\) = -?[\d.]+$"))
    lab.get_by_test_id("train-animate").click()
    expect(lab.locator("#train-path")).to_contain_text(
        "Step 8 of 8: reached the goal", timeout=5000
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
    right = [0, 1, 0, 0, 0, 0]
    for index, option in enumerate(right):
        questions.nth(index).get_by_role("radio").nth(option).check()
    questions.nth(6).get_by_role("radio", name="False").check()
    questions.nth(7).get_by_role("radio", name="A large penalty").check()
    lab.locator("#quiz-name").fill("Zara")
    lab.get_by_test_id("quiz-submit").click()
    expect(lab.get_by_test_id("quiz-score")).to_have_text("5")
    expect(questions.nth(7)).to_contain_text("The answer is “A large positive reward”")
    expect(questions.nth(9)).to_contain_text("Left blank")
    expect(lab.get_by_test_id("quiz-attempts")).to_contain_text("Zara: 5")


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
