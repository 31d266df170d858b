"""The training pool: a full queue, a student training too often, a deadline, a client gone."""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from rewardlab.web import Settings, create_app
from rewardlab.web.pool import Job
from tests.web.conftest import live_server

SMALL = {"map": "chapter", "episodes": 20}


def _client(tmp_path: Path, **pool: float) -> TestClient:
    settings = Settings(database_url=f"sqlite:///{tmp_path / 'lab.sqlite3'}", **pool)  # type: ignore[arg-type]
    return TestClient(create_app(settings))


@pytest.fixture
def blocked() -> Iterator[threading.Event]:
    """An event a job waits on: the test sets it to let the pool's one thread go."""
    release = threading.Event()
    yield release
    release.set()


def _occupy(client: TestClient, release: threading.Event) -> None:
    pool = client.app.state.pool  # type: ignore[attr-defined]
    started = threading.Event()

    def hold(job: Job) -> None:
        started.set()
        release.wait(30)

    pool.submit(hold, Job(deadline=time.monotonic() + 60))
    assert started.wait(10)


def test_training_works_through_the_pool(client: TestClient) -> None:
    body = client.post("/api/train", json=SMALL).json()
    assert body["backend"] == "numba" and len(body["returns"]) == 20
    assert client.app.state.pool.counts.done == 1  # type: ignore[attr-defined]


def test_the_pool_gives_the_same_run_as_the_library(client: TestClient) -> None:
    import rewardlab

    body = client.post("/api/train", json={**SMALL, "seed": 3}).json()
    alone = rewardlab.train("chapter", episodes=20, seed=3, backend="python")
    assert body["returns"] == alone.returns.tolist() and body["q"] == alone.q.tolist()


def test_a_request_over_the_queue_limit_gets_503_with_retry_after(
    tmp_path: Path, blocked: threading.Event
) -> None:
    with _client(tmp_path, train_workers=1, train_queue=0) as client:
        _occupy(client, blocked)
        for path, body in (("/api/train", SMALL), ("/api/solve", {"map": "chapter"})):
            answer = client.post(path, json=body)
            assert answer.status_code == 503
            assert int(answer.headers["retry-after"]) >= 1
            assert "busy" in answer.json()["message"]
        blocked.set()


def test_a_student_training_too_often_gets_429_with_retry_after(tmp_path: Path) -> None:
    with _client(tmp_path, train_burst=2, train_rate_per_minute=1) as client:
        assert [client.post("/api/train", json=SMALL).status_code for _ in range(2)] == [200, 200]
        answer = client.post("/api/train", json=SMALL)
        assert answer.status_code == 429
        assert int(answer.headers["retry-after"]) >= 1
        assert "wait" in answer.json()["message"]


def test_a_run_past_its_deadline_gets_503_and_stops(tmp_path: Path) -> None:
    with _client(tmp_path, train_deadline=0) as client:
        answer = client.post("/api/train", json=SMALL)
        assert answer.status_code == 503 and "retry-after" in answer.headers
        assert client.app.state.pool.counts.expired == 1  # type: ignore[attr-defined]


def test_a_bad_request_in_the_pool_still_names_its_field(client: TestClient) -> None:
    answer = client.post("/api/train", json={"map": "chapter", "episodes": 5000, "max_steps": 1000})
    assert answer.status_code == 422 and answer.json()["field"] == "episodes"


def test_work_for_a_client_that_has_gone_is_dropped(
    tmp_path: Path, blocked: threading.Event
) -> None:
    app_box: list[object] = []
    with live_server(f"sqlite:///{tmp_path / 'lab.sqlite3'}", app_box, train_workers=1) as url:
        app = app_box[0]
        pool = app.state.pool  # type: ignore[attr-defined]
        started = threading.Event()

        def hold(job: Job) -> None:
            started.set()
            blocked.wait(30)

        pool.submit(hold, Job(deadline=time.monotonic() + 60))
        assert started.wait(10)
        host, port = url.removeprefix("http://").split(":")
        body = b'{"map": "chapter", "episodes": 20}'
        with socket.create_connection((host, int(port))) as sock:
            sock.sendall(
                b"POST /api/train HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                b"Content-Type: application/json\r\n"
                + f"Content-Length: {len(body)}\r\n\r\n".encode()
                + body
            )
            deadline = time.monotonic() + 10
            while pool.load < 2 and time.monotonic() < deadline:
                time.sleep(0.02)
            assert pool.load == 2  # the request's job waits behind the held one
        deadline = time.monotonic() + 10
        while pool.counts.dropped == 0 and time.monotonic() < deadline:
            time.sleep(0.02)
        assert pool.counts.dropped == 1
        blocked.set()
        while pool.load and time.monotonic() < deadline:
            time.sleep(0.02)
        # The dropped job never trained: it stopped at its first check.
        assert (pool.counts.stopped, pool.counts.done) == (1, 0)
