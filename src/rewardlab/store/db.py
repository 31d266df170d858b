"""The lab's two tables and the :class:`Store` that reads and writes them."""

from __future__ import annotations

import os
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from sqlalchemy import (
    JSON,
    DateTime,
    Float,
    Integer,
    String,
    Text,
    create_engine,
    func,
    inspect,
    select,
)
from sqlalchemy.engine import Engine
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import DeclarativeBase, Mapped, Session, mapped_column

from rewardlab.errors import StoreSchemaError
from rewardlab.limits import NAME_LENGTH

DATABASE_URL_VARIABLE = "REWARDLAB_DATABASE_URL"
DATA_DIR_VARIABLE = "REWARDLAB_DATA_DIR"
SAVE_ATTEMPTS = 3
"""Rounds of an upsert that lost a race for a new name (one retry always suffices)."""


def data_dir() -> Path:
    """Where the lab keeps its files: ``$REWARDLAB_DATA_DIR``, else the XDG data directory."""
    explicit = os.environ.get(DATA_DIR_VARIABLE)
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(xdg) / "rewardlab"


def default_database_url() -> str:
    """``$REWARDLAB_DATABASE_URL`` if set, else a SQLite file in :func:`data_dir`."""
    explicit = os.environ.get(DATABASE_URL_VARIABLE)
    if explicit:
        return explicit
    return f"sqlite:///{data_dir() / 'lab.sqlite3'}"


class _Base(DeclarativeBase):
    pass


class _AttemptRow(_Base):
    __tablename__ = "quiz_attempts"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(NAME_LENGTH), default="")
    score: Mapped[float] = mapped_column(Float)
    answers: Mapped[dict[str, Any]] = mapped_column(JSON)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))


class _DesignRow(_Base):
    __tablename__ = "designs"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    name: Mapped[str] = mapped_column(String(NAME_LENGTH), unique=True)
    text: Mapped[str] = mapped_column(Text)
    rewards: Mapped[dict[str, float]] = mapped_column(JSON)
    rules: Mapped[dict[str, Any]] = mapped_column(JSON, default=dict, server_default="{}")
    """The design's world rules: ``danger``, ``slip`` and ``max_steps`` (missing: defaults)."""
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True))


@dataclass(frozen=True)
class QuizAttempt:
    """One graded quiz attempt as stored."""

    id: int
    name: str
    score: float
    answers: dict[str, int | None]
    created_at: datetime


@dataclass(frozen=True)
class Design:
    """A saved grid design: map text, its reward table and its rules."""

    id: int
    name: str
    text: str
    rewards: dict[str, float]
    rules: dict[str, Any]
    """``danger``, ``slip`` and ``max_steps`` as saved; a rule left out means its default."""
    created_at: datetime


def _aware(moment: datetime) -> datetime:
    # SQLite hands datetimes back without their zone even when they were stored in UTC;
    # PostgreSQL hands them back in the session's zone. Either way, answer in UTC.
    return moment.replace(tzinfo=UTC) if moment.tzinfo is None else moment.astimezone(UTC)


class Store:
    """Quiz attempts and designs in one SQL database (tables are created on first use)."""

    def __init__(self, url: str | None = None) -> None:
        self.url = url or default_database_url()
        if self.url.startswith("sqlite:///") and ":memory:" not in self.url:
            Path(self.url.removeprefix("sqlite:///")).parent.mkdir(parents=True, exist_ok=True)
        self.engine: Engine = create_engine(self.url)
        _Base.metadata.create_all(self.engine)
        self._check_columns()

    def _check_columns(self) -> None:
        # create_all leaves an existing table as it is, so a database made by an earlier
        # version would fail later with a raw SQL error on the first query that names a
        # new column. Say so now, in words.
        found = inspect(self.engine)
        for table in _Base.metadata.sorted_tables:
            have = {column["name"] for column in found.get_columns(table.name)}
            missing = [column.name for column in table.columns if column.name not in have]
            if missing:
                where = self.engine.url.render_as_string(hide_password=True)
                self.engine.dispose()
                raise StoreSchemaError(
                    f"the database at {where} was made by an earlier rewardlab: its "
                    f"{table.name} table has no {', '.join(missing)} column; move that "
                    f"database aside (or point ${DATABASE_URL_VARIABLE} at a new one) and "
                    "the lab creates a fresh one"
                )

    def close(self) -> None:
        self.engine.dispose()

    def add_attempt(self, name: str, score: float, answers: dict[str, int | None]) -> QuizAttempt:
        """Store one graded attempt and return it with its id and time."""
        row = _AttemptRow(
            name=name[:NAME_LENGTH], score=score, answers=answers, created_at=datetime.now(UTC)
        )
        with Session(self.engine, expire_on_commit=False) as session:
            session.add(row)
            session.commit()
        return _attempt(row)

    def attempts(self, limit: int = 20, offset: int = 0) -> list[QuizAttempt]:
        """The newest attempts first: ``limit`` of them from ``offset``."""
        query = select(_AttemptRow).order_by(_AttemptRow.id.desc()).offset(offset).limit(limit)
        with Session(self.engine) as session:
            return [_attempt(row) for row in session.scalars(query)]

    def save_design(
        self,
        name: str,
        text: str,
        rewards: dict[str, float],
        rules: dict[str, Any] | None = None,
    ) -> Design:
        """Save a design under ``name``, replacing an earlier design of the same name.

        Saving is an upsert: when two requests save a new name at once, one inserts and
        the other, refused by the unique name, updates that row (the last one wins).

        Args:
            rules: ``danger``, ``slip`` and ``max_steps``; those left out mean their defaults.
        """
        for attempt in range(SAVE_ATTEMPTS):
            try:
                with Session(self.engine, expire_on_commit=False) as session:
                    row = session.scalar(select(_DesignRow).where(_DesignRow.name == name))
                    if row is None:
                        row = _DesignRow(name=name)
                        session.add(row)
                    row.text, row.rewards, row.rules = text, rewards, dict(rules or {})
                    row.created_at = datetime.now(UTC)
                    session.commit()
                return _design(row)
            except IntegrityError:
                # Another request inserted this name between our read and our write: the
                # next round finds its row and updates it.
                if attempt == SAVE_ATTEMPTS - 1:
                    raise
        raise AssertionError("unreachable")

    def designs(self, limit: int | None = None, offset: int = 0) -> list[Design]:
        """Saved designs by name (then id): ``limit`` of them from ``offset`` (None: all)."""
        query = select(_DesignRow).order_by(_DesignRow.name, _DesignRow.id).offset(offset)
        if limit is not None:
            query = query.limit(limit)
        with Session(self.engine) as session:
            return [_design(row) for row in session.scalars(query)]

    def count_designs(self) -> int:
        with Session(self.engine) as session:
            return int(session.scalar(select(func.count()).select_from(_DesignRow)) or 0)

    def design(self, design_id: int) -> Design | None:
        with Session(self.engine) as session:
            row = session.get(_DesignRow, design_id)
            return None if row is None else _design(row)


def _attempt(row: _AttemptRow) -> QuizAttempt:
    return QuizAttempt(row.id, row.name, row.score, dict(row.answers), _aware(row.created_at))


def _design(row: _DesignRow) -> Design:
    return Design(
        row.id, row.name, row.text, dict(row.rewards), dict(row.rules or {}), _aware(row.created_at)
    )
