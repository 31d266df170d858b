"""The store keeps quiz attempts and designs across engines on the same database."""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path

import pytest
from sqlalchemy import (
    JSON,
    Column,
    DateTime,
    Integer,
    MetaData,
    String,
    Table,
    Text,
    create_engine,
)

from rewardlab.store import Store, default_database_url


def test_an_attempt_survives_reopening_the_database(url: str) -> None:
    first = Store(url)
    saved = first.add_attempt("Asha", 5.0, {"q1": "true", "q2": None})
    first.close()
    again = Store(url)
    [loaded] = again.attempts()
    assert (loaded.id, loaded.name, loaded.score) == (saved.id, "Asha", 5.0)
    assert loaded.answers == {"q1": "true", "q2": None}
    assert loaded.created_at.tzinfo is UTC
    again.close()


def test_attempts_come_newest_first_and_are_capped(url: str) -> None:
    store = Store(url)
    for score in range(5):
        store.add_attempt(f"learner {score}", float(score), {})
    assert [a.score for a in store.attempts(limit=3)] == [4.0, 3.0, 2.0]


def test_saving_a_design_under_the_same_name_replaces_it(url: str) -> None:
    store = Store(url)
    first = store.save_design("room", "S . G\n", {"goal": 10.0})
    second = store.save_design("room", "S # G\n. . .\n", {"goal": 5.0})
    store.save_design("another", "S G\n", {})
    assert first.id == second.id
    assert [d.name for d in store.designs()] == ["another", "room"]
    loaded = store.design(first.id)
    assert loaded is not None
    assert (loaded.text, loaded.rewards) == ("S # G\n. . .\n", {"goal": 5.0})
    assert store.design(9999) is None


def test_a_designs_rules_survive_reopening_the_database(url: str) -> None:
    first = Store(url)
    rules = {"danger": "restart", "slip": 0.2, "max_steps": 50}
    saved = first.save_design("cliff walk", "S X G\n", {"danger": -100.0}, rules)
    plain = first.save_design("plain", "S G\n", {})
    first.close()
    again = Store(url)
    loaded = again.design(saved.id)
    assert loaded is not None and loaded.rules == rules == saved.rules
    assert [d.rules for d in again.designs()] == [rules, {}]
    assert plain.rules == {}
    again.save_design("cliff walk", "S X G\n", {}, {"danger": "end"})
    assert [d.rules for d in again.designs()] == [{"danger": "end"}, {}]
    again.close()


def test_a_database_from_before_design_rules_is_upgraded_in_place(url: str) -> None:
    # The designs table as the version before 0.1.0 created it: no rules column.
    old = MetaData()
    designs = Table(
        "designs",
        old,
        Column("id", Integer, primary_key=True),
        Column("name", String(80), unique=True),
        Column("text", Text),
        Column("rewards", JSON),
        Column("created_at", DateTime(timezone=True)),
    )
    engine = create_engine(url)
    old.create_all(engine)
    with engine.begin() as connection:
        connection.execute(
            designs.insert().values(
                name="old room", text="S G", rewards={"goal": 1.0}, created_at=datetime.now(UTC)
            )
        )
    engine.dispose()
    store = Store(url)
    [kept] = store.designs()
    assert (kept.name, kept.text, kept.rewards, kept.rules) == (
        "old room",
        "S G",
        {"goal": 1.0},
        {},
    )
    store.close()


def test_the_default_url_follows_the_environment(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.delenv("REWARDLAB_DATABASE_URL", raising=False)
    monkeypatch.setenv("REWARDLAB_DATA_DIR", str(tmp_path / "data"))
    assert default_database_url() == f"sqlite:///{tmp_path / 'data' / 'lab.sqlite3'}"
    Store().close()
    assert (tmp_path / "data" / "lab.sqlite3").exists()
    monkeypatch.setenv("REWARDLAB_DATABASE_URL", "sqlite://")
    assert default_database_url() == "sqlite://"
