"""The page's sources restate no limit, name, word or mark: it reads them from GET /api/meta.

Each pattern below is something the page once hard-coded; finding one again means a number
or a word has a second home that can drift from the library's.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from rewardlab.agents.learners import ALGORITHMS

STATIC = Path(__file__).resolve().parents[2] / "src" / "rewardlab" / "web" / "static"
SOURCES = sorted([*STATIC.rglob("*.js"), *STATIC.rglob("*.html")])

RESTATED = {
    "the largest designed side": r"\b32\b",
    "the episode limit": r"\b5_?000\b",
    "the seed limit": r"\b4294967295\b",
    "a slip limit below the schema's": r"0\.99",
    "a range label's numbers": r"\(\d+\s*(–|to)\s*\d+\)",
    "a trace length": r"trace:\s*\d",
    "the evaluation's episode count": r"of 100 test runs",
    "the page's own word for the end of an episode": r"nothing happened",
    "the page's own slip wording": r"you asked for",
    **{f"the algorithm id {name}": rf"\b{name}\b" for name in ALGORITHMS},
}


@pytest.mark.parametrize("what", list(RESTATED))
def test_no_static_source_restates(what: str) -> None:
    pattern = re.compile(RESTATED[what])
    found = [
        f"{path.relative_to(STATIC)}:{number}: {line.strip()}"
        for path in SOURCES
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if pattern.search(line)
    ]
    assert found == [], f"{what} is restated in the page's sources"


def test_the_quiz_quotes_no_mark_of_its_own() -> None:
    html = (STATIC / "index.html").read_text(encoding="utf-8")
    section = html[html.index('<section id="s8-17"') : html.index('<section id="s8-18"')]
    script = (STATIC / "js" / "quiz.js").read_text(encoding="utf-8")
    for source in (section, script):
        # +1, −0.5, or a count times 0.5: the marks come with the questions.
        assert re.findall(r"[+−-]\s?(?:1|0\.5)\b(?![.\d])|\*\s*0\.5", source) == []


def test_the_html_leaves_every_bound_to_the_limits_it_is_served() -> None:
    html = (STATIC / "index.html").read_text(encoding="utf-8")
    assert re.findall(r"\s(min|max|maxlength)=", html) == []
    # Every input that has bounds names the limit the page fills in.
    assert len(re.findall(r'data-limit="\w+"', html)) == 16
    assert set(re.findall(r'data-range="(\w+)"', html)) == {"side", "slip", "max_steps", "episodes"}
