"""The page as an instrument: what a person sees when they use it, measured in Chromium.

Each test stands for one thing a learner must be able to see: glyphs that never run into
each other, a path drawn on top of the shading, a learning curve that can be read, the
simulator on one screen, runs side by side, fresh feedback, a visible focus ring.
"""

from __future__ import annotations

import io
import re
from pathlib import Path

import pytest
from PIL import Image
from playwright.sync_api import Page, expect

from rewardlab.limits import DEFAULT_TRACE, MAX_COMPARED_RUNS, WEB_MAX_SIDE
from tests.web.test_browser import EPISODES, lab, readout

__all__ = ["lab"]

pytestmark = pytest.mark.browser

# Every glyph of a grid view checked against its cell and the other glyphs in it.
GLYPH_BOXES = (Path(__file__).parent / "glyphs.js").read_text(encoding="utf-8")


def train(page: Page, **fields: str) -> None:
    trainer = page.locator("#trainer")
    for label, value in fields.items():
        if label == "map":
            page.locator("#train-map").select_option(value)
        else:
            trainer.get_by_label(label, exact=True).fill(value)
    before = page.get_by_test_id("run").count()
    page.get_by_test_id("train-run").click()
    expect(page.get_by_test_id("run")).to_have_count(min(before + 1, MAX_COMPARED_RUNS))
    expect(page.get_by_test_id("train-status")).to_contain_text("Trained")


@pytest.mark.parametrize("width", [1280, 390])
def test_no_two_policy_glyphs_overlap_on_the_cliff(lab: Page, width: int) -> None:
    lab.set_viewport_size({"width": width, "height": 900})
    # One episode: nearly every cell is a four-way tie, the most arrows a grid can hold.
    for episodes in ("1", "500"):
        train(lab, map="cliff", **{EPISODES: episodes})
        grid = lab.get_by_test_id("policy-grid")
        expect(grid.locator("[role=row]")).to_have_count(4)
        found = grid.evaluate(GLYPH_BOXES)
        assert found["arrows"] >= 36, found
        assert found["problems"] == [], found
        # The robot stands on the start: its icon keeps clear of the start's arrows too.
        expect(grid.locator(".cell.robot .icon")).to_have_text("🤖")
        assert lab.evaluate("document.documentElement.scrollWidth") <= width


def test_no_two_policy_glyphs_overlap_on_the_chapter_map(lab: Page) -> None:
    train(lab, **{EPISODES: "300"})
    found = lab.get_by_test_id("policy-grid").evaluate(GLYPH_BOXES)
    assert found["problems"] == [] and found["arrows"] >= 24, found
    # Big cells carry their value as a number with two decimals and a true minus.
    values = lab.get_by_test_id("policy-grid").locator(".cell .value").all_inner_texts()
    assert values and all(re.fullmatch(r"−?\d+\.\d\d", v) for v in values), values


def test_no_two_policy_glyphs_overlap_on_the_largest_design(lab: Page) -> None:
    side = f"{WEB_MAX_SIDE}"
    lab.locator("#design-rows").fill(side)
    lab.locator("#design-cols").fill(side)
    lab.locator("#design-resize").click()
    expect(lab.get_by_test_id("design-status")).to_contain_text(f"Valid {side} × {side}")
    lab.locator("#design-train").click()
    train(lab, **{EPISODES: "2"})
    grid = lab.get_by_test_id("policy-grid")
    expect(grid.locator("[role=row]")).to_have_count(WEB_MAX_SIDE)
    found = grid.evaluate(GLYPH_BOXES)
    assert found["arrows"] > WEB_MAX_SIDE * WEB_MAX_SIDE, found
    assert found["problems"] == [], found
    panel = lab.locator("#trainer").bounding_box()
    box = grid.locator(".gv").bounding_box()
    assert panel and box and box["x"] + box["width"] <= panel["x"] + panel["width"]


def _pixel(page: Page, x: float, y: float) -> tuple[int, int, int]:
    shot = Image.open(io.BytesIO(page.screenshot())).convert("RGB")
    scale = shot.width / page.viewport_size["width"]  # type: ignore[index]
    return shot.getpixel((round(x * scale), round(y * scale)))  # type: ignore[return-value]


def test_the_learned_path_is_drawn_above_the_value_shading(lab: Page) -> None:
    train(lab, **{EPISODES: "300"})
    lab.get_by_test_id("train-animate").click()
    status = lab.get_by_test_id("walk-status")
    expect(status).to_have_text(
        "Step 8 of 8 · return so far +3: reached the goal in 8 steps (total reward +3).",
        timeout=5000,
    )
    grid = lab.get_by_test_id("policy-grid")
    trail = grid.get_by_test_id("trail")
    expect(trail).to_have_count(1)
    # The trail's layer is above the cells (whose background is the shading).
    order = grid.evaluate(
        """(box) => ({
          overlay: Number(getComputedStyle(box.querySelector('.gv-overlay')).zIndex),
          cellShaded: box.querySelectorAll('.cell.heat').length,
          cellZ: getComputedStyle(box.querySelector('.cell')).zIndex,
        })"""
    )
    assert order["overlay"] >= 1 and order["cellZ"] == "auto" and order["cellShaded"] > 10
    # And a person sees it: between the first two cells of the path the pixel is the trail's
    # orange, not the blue of the shading.
    first, second = (grid.locator(f".cell[data-state='{s}']") for s in (0, 1))
    a, b = first.bounding_box(), second.bounding_box()
    assert a and b
    x = (a["x"] + a["width"] / 2) * 0.4 + (b["x"] + b["width"] / 2) * 0.6
    y = a["y"] + a["height"] * 0.6
    red, green, blue = _pixel(lab, x, y)
    assert red > 180 and blue < 120, (red, green, blue)


def test_your_own_play_leaves_a_trail_with_a_counter_and_total(lab: Page) -> None:
    for move in ["right", "right", "right"]:
        lab.get_by_test_id(f"move-{move}").click()
    trail = lab.get_by_test_id("grid").get_by_test_id("trail")
    expect(trail).to_have_attribute("d", re.compile(r"^M[\d.]+,[\d.]+(L[\d.]+,[\d.]+){3}$"))
    assert readout(lab)[:2] == ("−1", "−3")
    expect(lab.get_by_test_id("move-count")).to_have_text("3")


def test_the_learning_curve_has_axes_and_shows_the_learning(lab: Page) -> None:
    train(lab, map="cliff")
    chart = lab.get_by_test_id("learning-curve")
    ticks = chart.locator("text.tick").evaluate_all("ts => ts.map((t) => t.textContent)")
    numbers = [float(t.replace("−", "-").replace("+", "")) for t in ticks]
    assert len(numbers) >= 8, ticks  # y ticks and episode ticks
    assert "1" in ticks and "500" in ticks
    # The first episode's −2274 is clipped and marked; the scale shows the learning.
    assert min(numbers) > -1000, ticks
    expect(chart.get_by_test_id("clipped-marks")).to_have_count(1)
    expect(chart.locator(".clip-note")).to_contain_text("lowest −2274")
    expect(chart.get_by_test_id("final-average")).to_have_count(1)
    chart.locator("rect.catcher").hover(position={"x": 5, "y": 20})
    expect(chart.get_by_test_id("curve-readout")).to_have_text(
        re.compile(
            r"^Episode \d+ · map cliff, Q-learning, ε = 0\.1: training return, exploring "
            r"−\d+ this episode, average −\d+(\.\d\d)?; greedy policy, no exploring −\d+(\.\d\d)? "
            r"(before any training|after \d+ episodes?)$"
        )
    )
    chart.get_by_test_id("curve-zoom").click()
    all_ticks = chart.locator("text.tick").evaluate_all("ts => ts.map((t) => t.textContent)")
    assert min(float(t.replace("−", "-")) for t in all_ticks) <= -2000, all_ticks
    expect(chart.get_by_test_id("clipped-marks")).to_have_count(0)
    # From the keyboard too.
    chart.locator(".chart-svg").focus()
    lab.keyboard.press("End")
    expect(chart.get_by_test_id("curve-readout")).to_contain_text("Episode 500 ·")


def test_the_curves_labels_are_readable_on_a_phone(lab: Page) -> None:
    lab.set_viewport_size({"width": 390, "height": 844})
    train(lab, map="cliff")
    sizes = (
        lab.get_by_test_id("learning-curve")
        .locator("text.tick")
        .evaluate_all("ts => ts.map((t) => t.getBoundingClientRect().height)")
    )
    assert min(sizes) >= 11, sizes


def _inside(page: Page, selector: str) -> bool:
    return bool(
        page.locator(selector).first.evaluate(
            """(el) => { const r = el.getBoundingClientRect();
          return r.width > 0 && r.top >= 0 && r.left >= 0
            && r.bottom <= innerHeight && r.right <= innerWidth; }"""
        )
    )


def test_the_simulator_and_its_reward_graph_fit_one_desktop_screen(lab: Page) -> None:
    lab.set_viewport_size({"width": 1280, "height": 800})
    lab.get_by_test_id("move-right").click()
    lab.evaluate("window.scrollTo(0, 0)")
    parts = ["[data-testid=grid] .gv", "[data-testid=reset]", "[data-testid=reward-graph]"]
    parts += [f"[data-testid=move-{move}]" for move in ("up", "down", "left", "right")]
    parts += ["[data-testid=current-reward]", "[data-testid=total-reward]"]
    parts += ["[data-testid=message]", "[data-testid=reward-bar]"]
    assert [part for part in parts if not _inside(lab, part)] == []


def test_the_simulator_fits_a_phone_screen(lab: Page) -> None:
    lab.set_viewport_size({"width": 390, "height": 844})
    lab.evaluate("window.scrollTo(0, 0)")
    parts = ["[data-testid=grid] .gv", "[data-testid=reset]"]
    parts += [f"[data-testid=move-{move}]" for move in ("up", "down", "left", "right")]
    parts += ["[data-testid=current-reward]", "[data-testid=total-reward]"]
    assert [part for part in parts if not _inside(lab, part)] == []


def test_a_wall_bump_and_a_danger_step_show_on_the_grid(lab: Page) -> None:
    grid = lab.get_by_test_id("grid")
    lab.get_by_test_id("move-up").click()  # the top edge
    robot = grid.locator(".cell.robot")
    expect(robot).to_have_class(re.compile("cue-wall"))
    assert robot.evaluate("c => getComputedStyle(c).animationName") == "bump"
    expect(grid.locator(".gv-bump")).to_have_count(1)
    for move in ["right", "right", "down"]:  # into the danger at row 2, column 3
        lab.get_by_test_id(f"move-{move}").click()
    expect(robot).to_have_class(re.compile("cue-danger"))
    assert robot.evaluate("c => getComputedStyle(c).animationName") == "flash"


def test_the_cues_keep_still_for_reduced_motion(lab: Page) -> None:
    lab.emulate_media(reduced_motion="reduce")
    lab.get_by_test_id("move-up").click()
    robot = lab.get_by_test_id("grid").locator(".cell.robot")
    expect(robot).to_have_class(re.compile("cue-wall"))
    style = robot.evaluate(
        "c => ({ name: getComputedStyle(c).animationName, frame: getComputedStyle(c).boxShadow })"
    )
    assert style["name"] == "none" and "inset" in style["frame"], style
    # And no smooth scrolling either.
    assert lab.evaluate("getComputedStyle(document.documentElement).scrollBehavior") == "auto"
    lab.emulate_media(reduced_motion="no-preference")
    assert lab.evaluate("getComputedStyle(document.documentElement).scrollBehavior") == "smooth"


def test_the_robot_comes_first_and_the_section_bar_stays(lab: Page) -> None:
    tops = lab.evaluate(
        """() => ['#play', '#s8-1', '#s8-5', '#s8-8', '#s8-9', '#s8-17', '#s8-18']
          .map((id) => document.querySelector(id).getBoundingClientRect().top + scrollY)"""
    )
    assert tops == sorted(tops)
    ids = lab.evaluate("[...document.querySelectorAll('main section[id^=s8-]')].map((s) => s.id)")
    assert ids == [f"s8-{n}" for n in range(1, 19)]  # the chapter's reading order
    lab.locator("#s8-17").evaluate("s => s.scrollIntoView({ behavior: 'instant' })")
    bar = lab.get_by_role("navigation", name="Sections")
    box = bar.bounding_box()
    assert box is not None and abs(box["y"]) < 1
    expect(bar.get_by_role("link", name="Train")).to_be_visible()
    bar.get_by_text("Sections").click()
    expect(bar.get_by_role("link", name="8.18 Summary")).to_be_visible()


def test_two_runs_show_two_labelled_curves_and_either_on_the_grid(lab: Page) -> None:
    train(lab, map="two-goals", **{"ε exploration": "0"})
    train(lab, **{"ε exploration": "0.5"})
    chart = lab.get_by_test_id("learning-curve")
    expect(chart.get_by_test_id("curve")).to_have_count(2)
    legend = lab.get_by_test_id("run")
    expect(legend.nth(0)).to_contain_text("ε = 0")
    expect(legend.nth(1)).to_contain_text("ε = 0.5")
    assert "map" not in legend.nth(0).inner_text()  # only what differs names a run
    expect(lab.get_by_test_id("train-compare")).to_contain_text("Trained robot: +7")
    legend.nth(0).get_by_role("button", name=re.compile("ε = 0$")).click()
    expect(lab.get_by_test_id("train-compare")).to_contain_text("Trained robot: +1")
    expect(legend.nth(0).locator("button.run-name")).to_have_attribute("aria-pressed", "true")


def test_several_seeds_draw_a_mean_and_a_band(lab: Page) -> None:
    lab.locator("#trainer").get_by_label(EPISODES).fill("200")
    lab.get_by_test_id("train-seeds").click()
    expect(lab.get_by_test_id("train-status")).to_contain_text("Trained 5 seeds × 200 episodes")
    chart = lab.get_by_test_id("learning-curve")
    expect(chart.locator("path.band")).to_have_count(1)
    expect(lab.get_by_test_id("run")).to_contain_text("mean of 5 seeds")


def test_the_chart_keeps_at_most_the_lab_limit_of_runs(lab: Page) -> None:
    lab.locator("#trainer").get_by_label(EPISODES).fill("20")
    for seed in range(MAX_COMPARED_RUNS + 1):
        train(lab, Seed=f"{seed}")
    expect(lab.get_by_test_id("run")).to_have_count(MAX_COMPARED_RUNS)
    expect(lab.get_by_test_id("run").first).to_contain_text("seed 1")


def test_old_results_go_when_the_map_changes_or_training_fails(lab: Page) -> None:
    train(lab, **{EPISODES: "100"})
    expect(lab.locator("#train-learned")).to_be_visible()
    lab.locator("#train-map").select_option("maze")
    expect(lab.locator("#train-learned")).to_be_hidden()
    expect(lab.locator("#train-results")).to_be_hidden()
    expect(lab.get_by_test_id("train-status")).to_contain_text("Map changed to “maze")
    train(lab)
    expect(lab.locator("#train-learned")).to_be_visible()
    lab.locator("#trainer").get_by_label("α learning rate").fill("2")
    lab.get_by_test_id("train-run").click()
    expect(lab.get_by_test_id("train-status")).to_contain_text("Not trained")
    expect(lab.locator("#train-learned")).to_be_hidden()


def test_a_design_finished_by_hand_is_compared_with_the_robot(lab: Page) -> None:
    lab.locator("#design-rows").fill("2")
    lab.locator("#design-cols").fill("3")
    lab.locator("#design-resize").click()
    expect(lab.locator("#design-name")).to_have_value("my 2 × 3 grid")
    expect(lab.get_by_test_id("design-status")).to_contain_text("Valid 2 × 3")
    lab.locator("#design-play").click()
    for move in ["right", "right", "down"]:
        lab.get_by_test_id(f"move-{move}").click()
    expect(lab.get_by_test_id("message")).to_contain_text("reached the goal")
    lab.locator("#design-train").click()
    train(lab)
    expect(lab.get_by_test_id("train-compare")).to_contain_text(
        "Your best by hand on “my 2 × 3 grid”: +8"
    )


def _luminance(rgb: tuple[float, float, float]) -> float:
    def channel(c: float) -> float:
        c = c / 255
        return c / 12.92 if c <= 0.03928 else ((c + 0.055) / 1.055) ** 2.4

    r, g, b = (channel(c) for c in rgb)
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def _rgb(css: str) -> tuple[float, float, float]:
    r, g, b = (float(x) for x in re.findall(r"[\d.]+", css)[:3])
    return r, g, b


def test_the_focus_ring_has_enough_contrast(lab: Page) -> None:
    lab.keyboard.press("Tab")  # the skip link, then into the page
    lab.get_by_test_id("move-up").focus()
    lab.keyboard.press("Shift+Tab")
    lab.keyboard.press("Tab")
    style = lab.get_by_test_id("move-up").evaluate(
        """(b) => ({ outline: getComputedStyle(b).outlineColor,
          width: getComputedStyle(b).outlineWidth,
          page: getComputedStyle(document.body).backgroundColor,
          panel: getComputedStyle(b.closest('.panel')).backgroundColor })"""
    )
    ring = _luminance(_rgb(style["outline"]))
    for around in (style["page"], style["panel"]):
        back = _luminance(_rgb(around))
        light, dark = max(ring, back), min(ring, back)
        assert (light + 0.05) / (dark + 0.05) >= 3, style
    assert float(style["width"].rstrip("px")) >= 2


def test_the_stepper_reaches_the_last_episode_and_names_ties(lab: Page) -> None:
    train(lab, **{EPISODES: "300"})
    trace = lab.get_by_test_id("trace")
    # At first every Q-value is 0: the first choice is a tie, and is called one.
    expect(trace).to_contain_text(f"Q-learning update 1 of {DEFAULT_TRACE} · episode 1 of 300")
    expect(trace).to_contain_text("had a tie: up, right, down and left were all its best at 0.00")
    expect(lab.get_by_test_id("trace-grid").locator(".cell.highlight")).to_have_attribute(
        "data-state", "0"
    )
    expect(lab.get_by_test_id("q-table").locator("tr.highlight")).to_have_attribute(
        "data-state", "0"
    )
    lab.get_by_test_id("trace-last").click()
    expect(trace).to_contain_text("episode 300 of 300, move 1")
    # By the last episode the goal's reward has flowed back: the start is worth something.
    expect(trace).to_contain_text("took its best-known move")
    row = lab.get_by_test_id("trace-qrow")
    expect(row.locator("td.changed")).to_have_count(1)
    following = lab.get_by_test_id("trace-next")
    for _ in range(DEFAULT_TRACE):
        if following.is_disabled():
            break
        following.click()
    expect(trace).to_contain_text(
        "It reached the goal (+10) in row 5, column 5, which ends the episode"
    )


def test_the_q_table_and_the_grid_point_at_each_other(lab: Page) -> None:
    train(lab, **{EPISODES: "100"})
    table = lab.get_by_test_id("q-table")
    table.locator("tr[data-state='7']").hover()
    expect(lab.get_by_test_id("policy-grid").locator(".cell.highlight")).to_have_attribute(
        "data-state", "7"
    )
    lab.get_by_test_id("policy-grid").locator(".cell[data-state='12']").hover()
    expect(table.locator("tr.highlight")).to_have_attribute("data-state", "12")
    numbers = table.locator("td").all_inner_texts()
    assert all(re.fullmatch(r"−?\d+\.\d\d★?", n) for n in numbers), numbers[:8]


def test_the_q_table_fits_a_phone(lab: Page) -> None:
    lab.set_viewport_size({"width": 390, "height": 844})
    train(lab, **{EPISODES: "100"})
    box = lab.get_by_test_id("q-table")
    last_column = box.locator("thead th").last.bounding_box()
    assert last_column is not None and last_column["x"] + last_column["width"] <= 390


def test_the_values_can_be_watched_spreading_back_from_the_goal(lab: Page) -> None:
    train(lab, **{EPISODES: "200"})
    grid = lab.get_by_test_id("trace-grid")
    lab.get_by_test_id("trace-spread").click()
    trace = lab.get_by_test_id("trace")
    # Episodes 1, 2, 3, 5, 8, 13, …: by episode 13 some cell has learned something.
    expect(trace).to_contain_text("episode 13 of 200", timeout=15000)
    values = grid.locator(".cell .value").all_inner_texts()
    assert any(v != "0.00" for v in values), values
    lab.get_by_test_id("trace-spread").click()  # stop
    expect(lab.get_by_test_id("trace-spread")).to_have_text("▶ Watch the values spread")
