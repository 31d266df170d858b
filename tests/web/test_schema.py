"""The OpenAPI schema tells the truth: schemathesis runs every default check on every operation.

Requests run in-process against the ASGI app, with its own SQLite store in a temporary
directory (built at import: schemathesis reads the schema when the tests are collected, and
its ``from_fixture`` loader does not work with this pytest). Every
status an operation can answer must be listed with the body it carries, every wrong
method must get 405 with an ``Allow`` header listing the path's real methods, and no
input may cause a 500.
"""

from __future__ import annotations

import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis import Case
from schemathesis.checks import positive_data_acceptance

from rewardlab.web import Settings, create_app

_DATA = tempfile.TemporaryDirectory(prefix="rewardlab-schema-")
APP = create_app(Settings(database_url=f"sqlite:///{Path(_DATA.name) / 'lab.sqlite3'}"))
schema = schemathesis.openapi.from_asgi("/openapi.json", APP)


# The classroom's own operations, on an app in classroom mode, with the teacher's token:
# joining, handing in and the teacher's view must keep their schema too.
TOKEN = "schema-test-teacher-token"
CLASS_APP = create_app(
    Settings(
        database_url=f"sqlite:///{Path(_DATA.name) / 'class.sqlite3'}",
        classroom=True,
        teacher_token=TOKEN,
        session_secret="schema-test-secret",
    )
)
class_schema = schemathesis.openapi.from_asgi("/openapi.json", CLASS_APP).include(
    path_regex="^/api/(class|teacher)/"
)


@pytest.fixture(scope="module", autouse=True)
def _clean_up() -> Iterator[None]:
    yield
    APP.state.store.close()
    CLASS_APP.state.store.close()
    _DATA.cleanup()


# Operations whose schema-valid bodies can still be refused with 422, by rules JSON Schema
# cannot state: designed map text must have one S, a reachable G and rectangular rows (any
# string fits the schema); danger and slip do not apply to the 1-D map; and episodes ×
# max_steps must stay within 500,000 environment steps. For these, "schema-valid must be
# accepted" does not hold by design, so that one check is off; every other check still runs,
# and the 422 must still carry the error schema that names the field.
MAP_RULES = {"POST /api/maps/compile", "POST /api/solve", "POST /api/train", "POST /api/designs"}


@schema.parametrize()
@settings(
    max_examples=30,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
def test_every_operation_keeps_its_schema(case: Case) -> None:
    if case.operation.label in MAP_RULES:
        case.call_and_validate(excluded_checks=[positive_data_acceptance])
    else:
        case.call_and_validate()


CLASS_RULES = {"POST /api/class/submit"}
"""Handing in trains on the class map: 401 until a student has joined, whatever the body."""


@class_schema.parametrize()
@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_every_classroom_operation_keeps_its_schema(case: Case) -> None:
    headers = {"authorization": f"Bearer {TOKEN}"}
    if case.operation.label in CLASS_RULES or case.operation.label.startswith("GET /api/class"):
        case.call_and_validate(headers=headers, excluded_checks=[positive_data_acceptance])
    else:
        case.call_and_validate(headers=headers)
