"""The schema is kept by the shipped Alembic migrations: old databases are upgraded in place."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from sqlalchemy import create_engine, inspect, text

from rewardlab.store import Store, StoreSchemaError, migrate

RELEASE_0_1 = Path(__file__).with_name("fixtures") / "release-0.1.sqlite3"
"""Made by rewardlab 0.1.0 itself (fixtures/make_release_0_1_database.py)."""


def test_a_database_made_by_release_0_1_is_upgraded_in_place(tmp_path: Path) -> None:
    copy = tmp_path / "lab.sqlite3"
    shutil.copy(RELEASE_0_1, copy)
    address = f"sqlite:///{copy}"
    assert migrate.revision_of(create_engine(address)) is None
    store = Store(address)
    assert migrate.revision_of(store.engine) == migrate.head()
    attempts = store.attempts()
    assert [(a.name, a.score, a.answers) for a in attempts] == [
        ("", -1.0, {"q1": 2}),
        ("Asha", 7.5, {"q1": 0, "q2": 1, "q3": None}),
    ]
    assert all(a.student_id is None for a in attempts)
    designs = store.designs()
    assert [(d.name, d.rules, d.owner, d.shared) for d in designs] == [
        ("corridor", {"slip": 0.1}, 0, False),
        ("detour", {}, 0, False),
    ]
    # The upgraded database takes new rows of every kind, and keeps upserting by name.
    asha = store.add_student("Asha")
    store.add_attempt("Asha", 1.0, {}, student_id=asha.id)
    again = store.save_design("corridor", "S G", {})
    assert again.id == designs[0].id and store.count_designs() == 2
    assert store.save_design("corridor", "S G", {}, owner=asha.id).id != again.id
    store.close()
    # Opening it again is a no-op.
    Store(address).close()


def test_the_upgrade_keeps_the_sqlite_file_in_wal_mode(tmp_path: Path) -> None:
    store = Store(f"sqlite:///{tmp_path / 'lab.sqlite3'}")
    with store.engine.connect() as connection:
        assert connection.exec_driver_sql("PRAGMA journal_mode").scalar() == "wal"
        timeout = connection.exec_driver_sql("PRAGMA busy_timeout").scalar()
        assert timeout is not None and timeout >= 1000
    store.close()


def test_a_new_database_gets_every_table(url: str) -> None:
    store = Store(url)
    tables = set(inspect(store.engine).get_table_names())
    assert {"students", "quiz_attempts", "designs", "submissions", "alembic_version"} <= tables
    store.close()


def test_a_database_from_a_newer_rewardlab_is_refused_in_words(url: str) -> None:
    Store(url).close()
    engine = create_engine(url)
    with engine.begin() as connection:
        connection.execute(text("UPDATE alembic_version SET version_num = '9999'"))
    engine.dispose()
    with pytest.raises(StoreSchemaError, match="made by a newer rewardlab"):
        Store(url)


def test_two_stores_opening_a_new_database_at_once_both_work(url: str) -> None:
    import threading

    stores: list[Store] = []
    errors: list[BaseException] = []

    def open_one() -> None:
        try:
            stores.append(Store(url))
        except BaseException as error:  # pragma: no cover - reported below
            errors.append(error)

    threads = [threading.Thread(target=open_one) for _ in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert errors == [] and len(stores) == 2
    stores[0].add_student("Ravi")
    assert [s.name for s in stores[1].students()] == ["Ravi"]
    for store in stores:
        store.close()
