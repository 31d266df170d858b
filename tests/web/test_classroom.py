"""Classroom mode: students join with a name and see only their own work; the teacher's view."""

from __future__ import annotations

import csv
import io
from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient

from rewardlab.lessons.quiz import QUESTIONS
from rewardlab.web import Settings, create_app

TOKEN = "teacher-token-for-tests"
TEACHER = {"authorization": f"Bearer {TOKEN}"}
DESIGN = {"name": "my maze", "text": "S . .\n. . G"}
RIGHT_ANSWERS = {q.id: q.right().id for q in QUESTIONS}
WRONG = {q.id: next(o.id for o in q.options if o.id != q.right().id) for q in QUESTIONS}
"""Answers are option ids: a right one and a wrong one for each question."""


@pytest.fixture
def app(tmp_path: Path) -> Iterator[FastAPI]:
    settings = Settings(
        database_url=f"sqlite:///{tmp_path / 'class.sqlite3'}",
        classroom=True,
        teacher_token=TOKEN,
        session_secret="cookie-secret-for-tests",
    )
    application = create_app(settings)
    yield application
    application.state.store.close()


def _student(app: FastAPI, name: str | None) -> TestClient:
    client = TestClient(app)
    if name is not None:
        answer = client.post("/api/class/join", json={"name": name})
        assert answer.status_code == 200, answer.text
    return client


@pytest.fixture
def asha(app: FastAPI) -> TestClient:
    return _student(app, "Asha")


@pytest.fixture
def ravi(app: FastAPI) -> TestClient:
    return _student(app, "Ravi")


@pytest.fixture
def teacher(app: FastAPI) -> TestClient:
    return TestClient(app, headers=TEACHER)


def test_a_student_joins_with_a_name_and_a_signed_cookie(app: FastAPI, asha: TestClient) -> None:
    assert asha.get("/api/class/me").json()["name"] == "Asha"
    cookie = asha.cookies.get("rewardlab_student")
    assert cookie and "Asha" not in cookie
    answer = asha.post("/api/class/join", json={"name": " Asha "})
    assert answer.status_code == 409 and answer.json()["field"] == "name"
    assert _student(app, None).get("/api/class/me").status_code == 401


def test_a_blank_name_cannot_join(app: FastAPI) -> None:
    answer = TestClient(app).post("/api/class/join", json={"name": "   "})
    assert answer.status_code == 422 and answer.json()["field"] == "name"


def test_a_forged_or_tampered_cookie_is_nobody(app: FastAPI, asha: TestClient) -> None:
    from rewardlab.web.classroom import Signer

    forged = TestClient(app, cookies={"rewardlab_student": Signer("wrong").sign(1)})
    assert forged.get("/api/class/me").status_code == 401
    cookie = asha.cookies["rewardlab_student"]
    tampered = TestClient(app, cookies={"rewardlab_student": "2" + cookie[1:]})
    assert tampered.get("/api/class/me").status_code == 401


def test_without_joining_nothing_is_written(app: FastAPI) -> None:
    stranger = _student(app, None)
    assert stranger.post("/api/quiz/grade", json={"answers": {}}).status_code == 401
    assert stranger.get("/api/quiz/attempts").status_code == 401
    assert stranger.post("/api/designs", json=DESIGN).status_code == 401
    assert stranger.get("/api/designs").json()["designs"] == []
    assert stranger.post("/api/class/submit", json={}).status_code == 401


def test_students_see_only_their_own_quiz_attempts(asha: TestClient, ravi: TestClient) -> None:
    graded = asha.post("/api/quiz/grade", json={"answers": RIGHT_ANSWERS, "name": "Mallory"})
    assert graded.status_code == 200
    [mine] = asha.get("/api/quiz/attempts").json()["attempts"]
    assert mine["name"] == "Asha"  # the session's name, not the one in the body
    assert ravi.get("/api/quiz/attempts").json() == {"attempts": [], "total": 0}


def test_students_cannot_read_or_overwrite_each_others_designs(
    asha: TestClient, ravi: TestClient
) -> None:
    hers = asha.post("/api/designs", json=DESIGN).json()
    assert (hers["mine"], hers["shared"]) == (True, False)
    assert ravi.get(f"/api/designs/{hers['id']}").status_code == 404
    assert ravi.get("/api/designs").json()["designs"] == []
    his = ravi.post("/api/designs", json={**DESIGN, "text": "S .\n. G"}).json()
    assert his["id"] != hers["id"]
    again = asha.get(f"/api/designs/{hers['id']}").json()
    assert again["text"] == hers["text"]
    assert [d["id"] for d in asha.get("/api/designs").json()["designs"]] == [hers["id"]]


def test_a_shared_design_is_seen_by_the_class_and_can_be_taken_down(
    asha: TestClient, ravi: TestClient, teacher: TestClient
) -> None:
    hers = asha.post("/api/designs", json=DESIGN).json()
    shared = teacher.post(f"/api/teacher/designs/{hers['id']}/share", json={"shared": True})
    assert shared.status_code == 200 and shared.json()["shared"] is True
    [seen] = ravi.get("/api/designs").json()["designs"]
    assert (seen["id"], seen["mine"], seen["shared"]) == (hers["id"], False, True)
    assert ravi.get(f"/api/designs/{hers['id']}").status_code == 200
    # Saving under the same name makes Ravi's own design; the shared one is untouched.
    ravi.post("/api/designs", json={**DESIGN, "text": "S .\n. G"})
    assert asha.get(f"/api/designs/{hers['id']}").json()["text"] == hers["text"]
    teacher.post(f"/api/teacher/designs/{hers['id']}/share", json={"shared": False})
    assert ravi.get(f"/api/designs/{hers['id']}").status_code == 404
    assert teacher.delete(f"/api/teacher/designs/{hers['id']}").status_code == 204
    assert asha.get(f"/api/designs/{hers['id']}").status_code == 404


@pytest.mark.parametrize(
    "headers",
    [{}, {"authorization": "Bearer wrong"}, {"authorization": TOKEN}, {"authorization": "Bearer"}],
)
def test_teacher_endpoints_refuse_a_missing_or_wrong_token(
    app: FastAPI, headers: dict[str, str]
) -> None:
    client = TestClient(app, headers=headers)
    for method, path in (
        ("GET", "/api/teacher/class"),
        ("GET", "/api/teacher/export.csv"),
        ("POST", "/api/teacher/designs/1/share"),
        ("DELETE", "/api/teacher/designs/1"),
    ):
        answer = client.request(method, path, json={"shared": True} if method == "POST" else None)
        assert answer.status_code == 401, (method, path)
        assert answer.headers["www-authenticate"] == "Bearer"
        assert "token" in answer.json()["message"]


def test_a_student_cookie_is_not_a_teacher_token(asha: TestClient) -> None:
    assert asha.get("/api/teacher/class").status_code == 401


def test_the_teacher_sees_results_per_student_and_per_question(
    asha: TestClient, ravi: TestClient, teacher: TestClient
) -> None:
    asha.post("/api/quiz/grade", json={"answers": {**RIGHT_ANSWERS, "q6": WRONG["q6"]}})
    ravi.post(
        "/api/quiz/grade", json={"answers": {**RIGHT_ANSWERS, "q6": WRONG["q6"], "q4": WRONG["q4"]}}
    )
    ravi.post("/api/quiz/grade", json={"answers": {**RIGHT_ANSWERS, "q6": WRONG["q6"]}})
    view = teacher.get("/api/teacher/class").json()
    students = {s["name"]: s for s in view["students"]}
    assert students["Ravi"]["attempts"] == 2 and students["Asha"]["attempts"] == 1
    assert students["Asha"]["questions"]["q6"] == "wrong"
    questions = {q["id"]: q for q in view["questions"]}
    # Per question from each student's latest attempt: Ravi fixed q4, both miss q6.
    assert (questions["q6"]["wrong"], questions["q6"]["wrong_by"]) == (2, ["Asha", "Ravi"])
    assert questions["q6"]["section"] == "8.6"
    assert questions["q4"]["wrong"] == 0 and questions["q1"]["correct"] == 2


def test_a_submission_is_scored_by_the_server_and_shown_to_the_teacher(
    asha: TestClient, teacher: TestClient
) -> None:
    sent = asha.post("/api/class/submit", json={"episodes": 300, "seed": 1}).json()
    assert sent["student"] == "Asha" and sent["map"] == "classroom"
    assert isinstance(sent["optimal"], bool) and sent["steps"] >= 1
    [mine] = asha.get("/api/class/submissions").json()
    assert mine["id"] == sent["id"]
    view = teacher.get("/api/teacher/class").json()
    assert view["submissions"][0]["total_return"] == sent["total_return"]
    assert view["students"][0]["submission"]["id"] == sent["id"]


def test_the_class_exports_as_csv(app: FastAPI, teacher: TestClient) -> None:
    sneaky = _student(app, "=HYPERLINK(1)")
    sneaky.post("/api/quiz/grade", json={"answers": RIGHT_ANSWERS})
    answer = teacher.get("/api/teacher/export.csv")
    assert answer.headers["content-type"].startswith("text/csv")
    rows = list(csv.DictReader(io.StringIO(answer.text)))
    assert rows[0]["student"] == "'=HYPERLINK(1)"  # never a formula in a spreadsheet
    assert (rows[0]["attempts"], rows[0]["best_score"], rows[0]["q1"]) == ("1", "10.0", "correct")


def test_the_teacher_page_is_served_in_classroom_mode(app: FastAPI) -> None:
    page = TestClient(app).get("/teacher")
    assert page.status_code == 200 and "Teacher's view" in page.text


def test_one_learner_mode_has_no_class(client: TestClient) -> None:
    assert client.get("/api/class/me").status_code == 404
    assert client.post("/api/class/join", json={"name": "Asha"}).status_code == 404
    assert client.get("/teacher").status_code == 404
    assert client.get("/api/teacher/class", headers=TEACHER).status_code == 404
    client.post("/api/quiz/grade", json={"answers": {}, "name": "solo"})
    assert [a["name"] for a in client.get("/api/quiz/attempts").json()["attempts"]] == ["solo"]
