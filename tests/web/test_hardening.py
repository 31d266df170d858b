"""The edge: security headers, the Host allow-list, JSON bodies only, names, races, pages."""

from __future__ import annotations

import re
import threading
from importlib.resources import files
from pathlib import Path

import httpx
import pytest
from fastapi.testclient import TestClient

from rewardlab.limits import MAX_PAGE_SIZE
from rewardlab.web.security import duplicate_key
from tests.web.conftest import live_server

DESIGN = {"name": "maze one", "text": "S . .\n. . G"}


@pytest.mark.parametrize(
    "path", ["/", "/static/js/main.js", "/api/maps", "/api/maps/nowhere", "/openapi.json"]
)
def test_every_response_carries_the_security_headers(client: TestClient, path: str) -> None:
    headers = client.get(path).headers
    policy = headers["content-security-policy"]
    assert "script-src 'self'" in policy and "style-src 'self'" in policy
    assert "unsafe-inline" not in policy and "frame-ancestors 'none'" in policy
    assert headers["x-content-type-options"] == "nosniff"
    assert headers["referrer-policy"] == "no-referrer"
    assert headers["x-frame-options"] == "DENY"


def test_refusals_carry_the_headers_too(client: TestClient) -> None:
    for answer in (
        client.post(
            "/api/train", content=b"x" * 70_000, headers={"content-type": "application/json"}
        ),
        client.get("/", headers={"host": "evil.example"}),
        client.delete("/api/maps"),
    ):
        assert answer.status_code in (400, 405, 413)
        assert "frame-ancestors 'none'" in answer.headers["content-security-policy"]


def test_the_page_has_no_inline_script_or_style() -> None:
    static = files("rewardlab.web") / "static"
    html = (static / "index.html").read_text(encoding="utf-8")
    assert re.findall(r"<script(?![^>]*\bsrc=)[^>]*>", html) == []
    assert "<style" not in html and not re.search(r"\sstyle=", html)
    assert not re.search(r"\son[a-z]+=", html)
    for script in (static / "js").iterdir():
        text = script.read_text(encoding="utf-8")
        assert not re.search(r"style=|eval\(|new Function|setAttribute\(\s*['\"]style", text), (
            script.name
        )


@pytest.mark.parametrize("host", ["127.0.0.1:8000", "localhost", "[::1]:8000", "testserver"])
def test_the_lab_answers_its_own_names(client: TestClient, host: str) -> None:
    assert client.get("/api/maps", headers={"host": host}).status_code == 200


@pytest.mark.parametrize("host", ["evil.example", "evil.example:8000", "127.0.0.1.evil.example"])
def test_another_host_name_is_refused(client: TestClient, host: str) -> None:
    answer = client.get("/api/maps", headers={"host": host})
    assert answer.status_code == 400
    assert "host name" in answer.json()["message"]


def test_configured_names_are_answered(tmp_path: Path) -> None:
    from rewardlab.web import Settings, create_app
    from rewardlab.web.security import host_names

    names = host_names("192.0.2.7", ["lab.school.example"])
    app = create_app(Settings(database_url=f"sqlite:///{tmp_path / 'l.db'}", allowed_hosts=names))
    with TestClient(app) as client:
        for host in ("192.0.2.7:8000", "LAB.school.example", "localhost"):
            assert client.get("/api/maps", headers={"host": host}).status_code == 200
        assert client.get("/api/maps").status_code == 400  # testserver is not among them


@pytest.mark.parametrize("kind", ["text/plain", "application/x-www-form-urlencoded", None])
def test_a_body_that_is_not_sent_as_json_gets_415(client: TestClient, kind: str | None) -> None:
    headers = {"content-type": kind} if kind else {}
    answer = client.post("/api/train", content=b'{"map": "chapter"}', headers=headers)
    assert answer.status_code == 415
    assert (answer.json()["field"], "application/json" in answer.json()["message"]) == (
        "body",
        True,
    )


def test_json_with_a_charset_is_json(client: TestClient) -> None:
    answer = client.post(
        "/api/maps/compile",
        content=b'{"text": "S .\\n. G"}',
        headers={"content-type": "application/json; charset=utf-8"},
    )
    assert answer.status_code == 200


def test_a_key_given_twice_is_refused_naming_it(client: TestClient) -> None:
    body = b'{"map": "chapter", "episodes": 5, "episodes": 4000}'
    answer = client.post("/api/train", content=body, headers={"content-type": "application/json"})
    assert answer.status_code == 400
    assert answer.json()["field"] == "episodes" and "twice" in answer.json()["message"]
    assert duplicate_key(b'{"rewards": {"goal": 1, "goal": 2}}') == "goal"
    assert duplicate_key(b'{"a": [{"b": 1}, {"b": 2}]}') is None


@pytest.mark.parametrize("name", ["", "   ", "\t\n"])
def test_a_blank_design_name_is_refused(client: TestClient, name: str) -> None:
    answer = client.post("/api/designs", json={**DESIGN, "name": name})
    assert answer.status_code == 422
    assert answer.json()["field"] == "name" and "The name" in answer.json()["message"]
    assert client.get("/api/designs").json()["designs"] == []


def test_a_blank_quiz_name_is_refused_but_none_is_fine(client: TestClient) -> None:
    assert client.post("/api/quiz/grade", json={"answers": {}, "name": "  "}).status_code == 422
    assert client.post("/api/quiz/grade", json={"answers": {}}).status_code == 200


def test_names_are_stored_stripped(client: TestClient) -> None:
    saved = client.post("/api/designs", json={**DESIGN, "name": "  my maze "}).json()
    assert saved["name"] == "my maze"


def test_twenty_saves_of_one_new_name_at_once_all_succeed_as_one_design(tmp_path: Path) -> None:
    with live_server(f"sqlite:///{tmp_path / 'lab.sqlite3'}") as url:
        statuses: list[int] = []
        go = threading.Barrier(20)

        def save(i: int) -> None:
            go.wait()
            text = "S " + ". " * (i % 5) + ".\n. " + ". " * (i % 5) + "G"
            answer = httpx.post(f"{url}/api/designs", json={**DESIGN, "text": text}, timeout=30)
            statuses.append(answer.status_code)

        threads = [threading.Thread(target=save, args=(i,)) for i in range(20)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        assert statuses == [200] * 20
        listing = httpx.get(f"{url}/api/designs").json()
        assert [d["name"] for d in listing["designs"]] == ["maze one"]


def test_the_design_list_comes_in_pages(client: TestClient) -> None:
    for i in range(5):
        client.post("/api/designs", json={**DESIGN, "name": f"design {i}"})
    first = client.get("/api/designs", params={"limit": 2}).json()
    assert [d["name"] for d in first["designs"]] == ["design 0", "design 1"]
    assert (first["total"], first["limit"], first["offset"], first["next_offset"]) == (5, 2, 0, 2)
    last = client.get("/api/designs", params={"limit": 2, "offset": 4}).json()
    assert [d["name"] for d in last["designs"]] == ["design 4"] and last["next_offset"] is None
    for bad in ({"limit": 0}, {"limit": MAX_PAGE_SIZE + 1}, {"offset": -1}):
        answer = client.get("/api/designs", params=bad)
        assert answer.status_code == 422 and answer.json()["field"] in bad


def test_the_pages_files_come_with_an_etag_and_revalidate(client: TestClient) -> None:
    first = client.get("/static/js/main.js")
    assert first.status_code == 200 and first.headers["content-type"].startswith("text/javascript")
    again = client.get("/static/js/main.js", headers={"if-none-match": first.headers["etag"]})
    assert again.status_code == 304 and again.content == b""
    assert client.get("/static/js/absent.js").status_code == 404
    assert client.get("/static/../app.py").status_code == 404
