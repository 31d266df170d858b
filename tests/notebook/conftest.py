"""The JupyterLab tests open their own server's pages, so no base address is needed."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def base_url() -> str:
    # pytest-playwright's own base_url fixture is deprecated in form (a warning) and unused.
    return ""
