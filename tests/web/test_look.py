"""Accessibility (axe) and screenshots of every section at desktop and phone widths.

The screenshots go to test-artifacts/ for a person to look at; the axe scan fails the
test on any serious or critical violation.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from axe_playwright_python.sync_playwright import Axe
from playwright.sync_api import Page, expect

pytestmark = pytest.mark.browser

SECTIONS = ["play", "s8-1", "s8-5", "s8-8", "s8-9", "s8-12", "s8-16", "s8-17"]
WIDTHS = {"desktop": 1280, "phone": 390}


def played(page: Page, base_url: str, width: int) -> Page:
    """The page with every interactive part used once, so the scan sees it all."""
    page.set_viewport_size({"width": width, "height": 900})
    page.goto(base_url + "/")
    expect(page.locator("body")).to_have_attribute("data-ready", "yes")
    for move in ["right", "up", "right", "down", "down", "right"]:
        page.get_by_test_id(f"move-{move}").click()
    page.get_by_test_id("train-run").click()
    expect(page.get_by_test_id("q-table").locator("table")).to_be_visible()
    page.get_by_test_id("quiz-question").first.get_by_role("radio").first.check()
    page.get_by_test_id("quiz-submit").click()
    expect(page.get_by_test_id("quiz-score")).to_have_text("1")
    return page


@pytest.mark.parametrize("form_factor", list(WIDTHS))
def test_no_serious_accessibility_violations(
    page: Page, base_url: str, form_factor: str, artifacts: Path
) -> None:
    played(page, base_url, WIDTHS[form_factor])
    results = Axe().run(page)
    serious = [
        f"{v['id']} ({v['impact']}): {v['help']} at {[n['target'] for n in v['nodes']][:3]}"
        for v in results.response["violations"]
        if v["impact"] in {"serious", "critical"}
    ]
    (artifacts / f"axe-{form_factor}.txt").write_text(results.generate_report())
    assert serious == []


@pytest.mark.parametrize("form_factor", list(WIDTHS))
def test_screenshots_of_every_section(
    page: Page, base_url: str, form_factor: str, artifacts: Path
) -> None:
    played(page, base_url, WIDTHS[form_factor])
    for section in SECTIONS:
        target = page.locator(f"#{section}")
        target.scroll_into_view_if_needed()
        target.screenshot(
            path=str(artifacts / f"{form_factor}-{section}.png"), animations="disabled"
        )
        assert (artifacts / f"{form_factor}-{section}.png").stat().st_size > 5_000
    page.screenshot(path=str(artifacts / f"{form_factor}-top.png"))
