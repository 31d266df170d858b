"""The store tests run on SQLite and on PostgreSQL (``$REWARDLAB_TEST_POSTGRES_URL``)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from sqlalchemy import MetaData, create_engine

POSTGRES_URL = os.environ.get("REWARDLAB_TEST_POSTGRES_URL")
"""Set by scripts/test.sh, which starts a local PostgreSQL (scripts/postgres.sh)."""


@pytest.fixture(params=["sqlite", "postgresql"])
def url(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    if request.param == "sqlite":
        return f"sqlite:///{tmp_path / 'lab.sqlite3'}"
    if POSTGRES_URL is None:
        message = "REWARDLAB_TEST_POSTGRES_URL is unset: run the suite with scripts/test.sh"
        if os.environ.get("CI"):
            pytest.fail(message)  # CI must test PostgreSQL, never skip it
        pytest.skip(message)
    engine = create_engine(POSTGRES_URL)
    tables = MetaData()
    tables.reflect(engine)
    tables.drop_all(engine)  # every test starts from an empty database
    engine.dispose()
    return POSTGRES_URL
