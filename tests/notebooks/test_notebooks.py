"""The notebooks in notebooks/ run from top to bottom and print what is stored in them.

Each notebook is executed afresh in a Jupyter kernel, in a temporary working directory so
that nothing it writes lands in the repository. A failing assertion cell fails the test,
and every code cell's fresh text output must equal its stored one, so a notebook whose
stored outputs are not the real ones fails too. ``bash scripts/notebooks.sh`` re-executes
the notebooks and stores their real outputs.

Compared per code cell: the text of each stream (all of a cell's stdout as one text, and
likewise stderr, because the kernel may split one print into several chunks) and the
``text/plain`` of each result and display. Images, HTML and widget views are not compared
(they carry ids and float noise), but a cell that stored one must still produce one, and
no more. A cell whose text output cannot be the same twice is tagged
``nondeterministic`` in its metadata: only its comparison is skipped; it still runs, so
its assertions still count. No notebook writes to stderr: that is where warnings go.
"""

from __future__ import annotations

import difflib
import re
from pathlib import Path
from typing import Any

import nbformat
import pytest
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

pytestmark = pytest.mark.notebook

NOTEBOOK_DIR = Path(__file__).resolve().parents[2] / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("*.ipynb"))
CELL_TIMEOUT = 120
"""Seconds one cell may run (the slowest takes about a second here)."""
NONDETERMINISTIC = "nondeterministic"
WIDGET = "application/vnd.jupyter.widget-view+json"
UNCOMPARED = {
    "image/png": "image",
    "image/svg+xml": "image",
    "image/jpeg": "image",
    "text/html": "html",
    WIDGET: "widget",
}
"""Output types whose content is not compared, only that the cell still shows one."""
ANSI_COLOUR = re.compile(r"\x1b\[[0-9;]*m")
"""IPython colours its tracebacks; a test report reads better without the escapes."""


def read(path: Path) -> Any:
    """The notebook stored at ``path``, as nbformat's version 4 nodes."""
    # nbformat's read() carries no annotations, so strict mypy needs this one exemption.
    return nbformat.read(path, as_version=4)  # type: ignore[no-untyped-call]


def code_cells(notebook: Any) -> list[tuple[int, Any]]:
    """(position in the notebook, cell) of every code cell that has code in it."""
    return [
        (index, cell)
        for index, cell in enumerate(notebook.cells)
        if cell.cell_type == "code" and cell.source.strip()
    ]


def comparable(cell: Any) -> str:
    """A cell's outputs as the text the comparison reads.

    Each stream as one text, then in order each result's and display's ``text/plain``,
    and a marker such as ``[display_data: image]`` for content that is not compared.
    """
    streams: dict[str, str] = {}
    shown: list[str] = []
    for output in cell.get("outputs", []):
        kind = output["output_type"]
        if kind == "stream":
            streams[output["name"]] = streams.get(output["name"], "") + output["text"]
        elif kind == "error":
            shown.append(f"[error] {output['ename']}: {output['evalue']}")
        else:
            data = output.get("data", {})
            sorts = sorted({UNCOMPARED[mime] for mime in data if mime in UNCOMPARED})
            shown.extend(f"[{kind}: {sort}]" for sort in sorts)
            # A figure's text/plain ("<Figure size 700x400 with 1 Axes>") is compared; a
            # widget's is not: its repr may name its model.
            if "text/plain" in data and WIDGET not in data:
                shown.append(f"[{kind}: text/plain]\n{data['text/plain']}")
    texts = [f"[{name}]\n{text}" for name, text in sorted(streams.items())]
    return "\n".join(texts + shown)


def where(path: Path, index: int, cell: Any) -> str:
    """How a learner finds the cell: notebook, position, execution count and first line."""
    first = cell.source.strip().splitlines()[0]
    return f"{path.name}, cell {index + 1} (In [{cell.get('execution_count')}]: {first})"


def execute(path: Path, folder: Path) -> Any:
    """Run a copy of the notebook in a fresh kernel, as scripts/notebooks.sh does."""
    notebook = read(path)
    client = NotebookClient(
        notebook,
        timeout=CELL_TIMEOUT,
        kernel_name="python3",
        record_timing=False,
        coalesce_streams=True,
        store_widget_state=False,
        resources={"metadata": {"path": str(folder)}},
    )
    try:
        client.execute()
    except CellExecutionError as error:
        failure = ANSI_COLOUR.sub("", str(error))
    else:
        return notebook
    failed = [
        where(path, index, cell)
        for index, cell in code_cells(notebook)
        if any(output["output_type"] == "error" for output in cell.get("outputs", []))
    ]
    pytest.fail(f"{', '.join(failed) or path.name} raised:\n{failure}", pytrace=False)


def test_there_are_notebooks() -> None:
    assert NOTEBOOKS, f"no notebooks in {NOTEBOOK_DIR}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda path: path.name)
def test_notebook_starts_with_a_title(path: Path) -> None:
    first = read(path).cells[0]
    assert first.cell_type == "markdown" and first.source.startswith("# "), (
        f"{path.name} should open with a markdown title cell ('# ...')"
    )


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda path: path.name)
def test_notebook_is_stored_executed(path: Path) -> None:
    """Committed with outputs: every code cell run once, top to bottom, in one kernel."""
    cells = code_cells(read(path))
    counts = [cell.execution_count for _, cell in cells]
    assert counts == list(range(1, len(cells) + 1)), (
        f"{path.name} is not stored executed top to bottom (execution counts {counts}); "
        "run bash scripts/notebooks.sh"
    )


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda path: path.name)
def test_notebook_runs_and_prints_what_is_stored(path: Path, tmp_path: Path) -> None:
    stored = read(path)
    fresh = execute(path, tmp_path)
    problems: list[str] = []
    for (index, old), (_, new) in zip(code_cells(stored), code_cells(fresh), strict=True):
        if any(output.get("name") == "stderr" for output in new.get("outputs", [])):
            problems.append(f"{where(path, index, new)} writes to stderr (a warning?)")
        if NONDETERMINISTIC in old.metadata.get("tags", []):
            continue
        before, after = comparable(old), comparable(new)
        if before != after:
            diff = difflib.unified_diff(
                before.splitlines(), after.splitlines(), "stored", "fresh", lineterm=""
            )
            problems.append(f"{where(path, index, old)} now prints:\n" + "\n".join(diff))
    assert not problems, (
        "\n\n".join(problems) + "\n\nIf the new output is right, run bash scripts/notebooks.sh"
    )
