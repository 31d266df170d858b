"""A student and the teacher in two browser contexts: the teacher sees the student's work appear."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from playwright.sync_api import Browser, ConsoleMessage, Page, expect

from tests.web.conftest import live_server

pytestmark = pytest.mark.browser
TOKEN = "browser-test-teacher-token"


@pytest.fixture
def classroom_url(tmp_path: Path) -> Iterator[str]:
    with live_server(
        f"sqlite:///{tmp_path / 'class.sqlite3'}",
        classroom=True,
        teacher_token=TOKEN,
        session_secret="browser-test-secret",
    ) as url:
        yield url


def _watch(page: Page, problems: list[str]) -> None:
    def on_console(message: ConsoleMessage) -> None:
        refused = message.text.startswith(
            "Failed to load resource: the server responded with a status of 4"
        )
        if message.type == "error" and not refused:  # a CSP violation would land here
            problems.append(message.text)

    page.on("console", on_console)
    page.on("pageerror", lambda error: problems.append(str(error)))


def test_the_teacher_sees_a_students_attempt_and_robot_appear(
    browser: Browser, classroom_url: str, artifacts: Path
) -> None:
    problems: list[str] = []
    student = browser.new_context().new_page()
    teacher = browser.new_context().new_page()
    _watch(student, problems)
    _watch(teacher, problems)

    teacher.goto(f"{classroom_url}/teacher#token={TOKEN}")
    expect(teacher.locator("body")).to_have_attribute("data-ready", "yes")
    expect(teacher.get_by_test_id("teacher-students")).to_contain_text("Nobody has joined yet")

    student.goto(classroom_url + "/")
    bar = student.get_by_test_id("class-bar")
    bar.get_by_label("Your name").fill("Asha")
    bar.get_by_role("button", name="Join the class").click()
    expect(student.get_by_test_id("class-student")).to_have_text("Asha")
    expect(student.locator("body")).to_have_attribute("data-ready", "yes")

    # The teacher's view shows her once it polls again.
    expect(teacher.get_by_test_id("teacher-students")).to_contain_text("Asha", timeout=10_000)

    student.get_by_test_id("quiz-question").first.get_by_role("radio", name="True").check()
    student.get_by_test_id("quiz-submit").click()
    expect(student.get_by_test_id("quiz-score")).to_have_text("1")
    expect(student.get_by_test_id("quiz-attempts")).to_contain_text("Asha: 1")

    students = teacher.get_by_test_id("teacher-students")
    asha = students.get_by_role("row").filter(has_text="Asha")
    expect(asha.get_by_role("cell").nth(1)).to_have_text("1", timeout=10_000)
    questions = teacher.get_by_test_id("teacher-questions")
    expect(questions).to_contain_text("8.2 What is reinforcement learning?")

    bar.get_by_label("episodes").fill("300")
    bar.get_by_role("button", name="Train and hand in my robot").click()
    expect(student.get_by_test_id("class-result")).to_contain_text("Handed in", timeout=20_000)
    robots = teacher.get_by_test_id("teacher-submissions")
    expect(robots).to_contain_text("Asha", timeout=10_000)
    expect(robots).to_contain_text("classroom")

    student.screenshot(path=str(artifacts / "classroom-student.png"), full_page=False)
    teacher.screenshot(path=str(artifacts / "classroom-teacher.png"), full_page=True)
    assert problems == []


def test_a_second_student_does_not_see_the_first_ones_work(
    browser: Browser, classroom_url: str
) -> None:
    pages = []
    for name in ("Asha", "Ravi"):
        page = browser.new_context().new_page()
        page.goto(classroom_url + "/")
        page.get_by_test_id("class-bar").get_by_label("Your name").fill(name)
        page.get_by_role("button", name="Join the class").click()
        expect(page.get_by_test_id("class-student")).to_have_text(name)
        expect(page.locator("body")).to_have_attribute("data-ready", "yes")
        pages.append(page)
    asha, ravi = pages
    asha.get_by_test_id("quiz-question").first.get_by_role("radio", name="True").check()
    asha.get_by_test_id("quiz-submit").click()
    expect(asha.get_by_test_id("quiz-attempts")).to_contain_text("Asha: 1")
    ravi.reload()
    expect(ravi.locator("body")).to_have_attribute("data-ready", "yes")
    expect(ravi.get_by_test_id("quiz-attempts")).not_to_contain_text("Asha")


def test_the_teacher_page_without_the_token_says_what_it_needs(
    browser: Browser, classroom_url: str
) -> None:
    page = browser.new_context().new_page()
    page.goto(f"{classroom_url}/teacher#token=wrong")
    expect(page.locator("#teacher-status")).to_contain_text("needs the teacher's address")
