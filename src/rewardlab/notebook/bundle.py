"""The widgets' JavaScript: each widget's module with the page's modules it imports inlined.

A widget's front end is one ES module handed to anywidget as text, so it cannot fetch the
page's modules by relative path. Instead each relative import (``"../../web/static/js/
gridview.js"``) is replaced by a ``data:`` URL holding that module, whose own imports are
replaced the same way. A module imported twice (``format.js``) becomes the same URL both
times, so the browser evaluates it once, as on the page. The page's files are used as they
are, so the grid, the reward graph, the chart and the Q-table have one implementation each.
"""

from __future__ import annotations

import base64
import re
from functools import cache
from pathlib import Path

HERE = Path(__file__).parent
JS = HERE / "js"
PAGE_CSS = HERE.parent / "web" / "static" / "css" / "views.css"

RELATIVE_IMPORT = re.compile(r"""(\bfrom\s*|\bimport\s*)(["'])(\.{1,2}/[^"']+)\2""")
"""``from "./x.js"`` and ``import "./x.js"``: the only import forms the modules use."""


def inline_imports(path: Path) -> str:
    """The module at ``path`` with each relative import replaced by a ``data:`` URL."""
    source = path.read_text(encoding="utf-8")

    def replace(match: re.Match[str]) -> str:
        target = (path.parent / match[3]).resolve()
        return f'{match[1]}"{module_url(target)}"'

    return RELATIVE_IMPORT.sub(replace, source)


@cache
def module_url(path: Path) -> str:
    """A ``data:`` URL of the module at ``path``, its own imports inlined."""
    if not path.is_file():
        raise FileNotFoundError(f"a widget module imports {path}, which does not exist")
    encoded = base64.b64encode(inline_imports(path).encode("utf-8")).decode("ascii")
    return f"data:text/javascript;base64,{encoded}"


def widget_esm(name: str) -> str:
    """The front end of the widget ``name`` (``js/<name>.js``), ready for anywidget."""
    return inline_imports(JS / f"{name}.js")


def widget_css() -> str:
    """The page's view styles, then the widgets' own layout."""
    return PAGE_CSS.read_text(encoding="utf-8") + "\n" + (JS / "widgets.css").read_text("utf-8")
