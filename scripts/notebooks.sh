#!/usr/bin/env bash
# Re-execute the notebooks in notebooks/ in place, top to bottom in a fresh kernel, so that
# the outputs committed with them are the ones the code really prints (tests/notebooks
# fails when they are not). Run it after changing a notebook or the library it shows:
#   bash scripts/notebooks.sh                       # every notebooks/*.ipynb
#   bash scripts/notebooks.sh notebooks/03-mini-project.ipynb
# PYTHON picks another interpreter than .venv/bin/python (it needs nbclient and ipykernel).
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON="${PYTHON:-.venv/bin/python}"
if [ "$#" -eq 0 ]; then
    set -- notebooks/*.ipynb
fi
exec "$PYTHON" - "$@" <<'PY'
import sys
import tempfile
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

# The same settings as tests/notebooks/test_notebooks.py: no timings in the cell metadata
# (so a re-run changes nothing that did not change), one text per stream per cell, and a
# scratch working directory, so nothing a notebook writes lands in the repository; no
# widget state either (a widget draws itself again when its cell runs).
for name in sys.argv[1:]:
    path = Path(name)
    notebook = nbformat.read(path, as_version=4)
    notebook.metadata.pop("widgets", None)
    began = time.perf_counter()
    with tempfile.TemporaryDirectory() as scratch:
        NotebookClient(
            notebook,
            timeout=120,
            kernel_name="python3",
            record_timing=False,
            coalesce_streams=True,
            store_widget_state=False,
            resources={"metadata": {"path": scratch}},
        ).execute()
    nbformat.write(notebook, path)
    print(f"{path}: executed in {time.perf_counter() - began:.1f} s")
PY
