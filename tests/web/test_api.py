"""The HTTP API: maps and their tables, limits, quiz grading, designs, examples."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

import rewardlab
from rewardlab import limits
from rewardlab.agents.config import SCHEDULES
from rewardlab.agents.learners import ALGORITHMS, LEARNERS
from rewardlab.envs.maps import load_map, map_names
from rewardlab.envs.mdp import SLIP_PREFIX, Event
from rewardlab.jsonable import jsonable
from rewardlab.lessons.quiz import MARK_BLANK, MARK_RIGHT, MARK_WRONG, QUESTIONS, served
from rewardlab.planning import value_iteration
from rewardlab.web import Settings, create_app

UP, RIGHT, DOWN, LEFT = range(4)
# The right option of each question of the chapter's quiz, in order (q1 … q10).
RIGHT_ANSWERS = [q.answer for q in QUESTIONS]


def test_the_map_list_names_every_builtin_map(client: TestClient) -> None:
    body = client.get("/api/maps").json()
    assert body["names"] == map_names()
    chapter = body["maps"][0]
    assert (chapter["name"], chapter["n_rows"], chapter["n_cols"]) == ("chapter", 5, 5)


def test_the_chapter_map_sends_its_rewards_and_tables(client: TestClient) -> None:
    body = client.get("/api/maps/chapter").json()
    assert body["rows"] == ["S....", "..X..", ".X...", "...X.", "....G"]
    chapter_table = {"goal": 10.0, "step": -1.0, "wall": -5.0, "danger": -10.0}
    assert chapter_table.items() <= body["rewards"].items()
    assert body["start"] == 0
    # From the start: up bumps the edge (−5, stays), right moves on (−1).
    assert (body["next_state"][0][UP], body["reward"][0][UP], body["event"][0][UP]) == (
        [0],
        [-5.0],
        ["wall"],
    )
    assert (body["next_state"][0][RIGHT], body["reward"][0][RIGHT]) == ([1], [-1.0])
    # State 6 is row 1, column 1; the danger cell (1, 2) is to its right.
    assert body["reward"][6][RIGHT] == [-10.0] and body["event"][6][RIGHT] == ["danger"]
    assert body["reward"][23][RIGHT] == [10.0] and body["terminated"][23][RIGHT] == [True]
    assert body["terminal"][24] and not any(body["blocked"])


def test_a_slippery_map_sends_three_outcomes_per_move(client: TestClient) -> None:
    body = client.get("/api/maps/slippery").json()
    assert body["slip"] == pytest.approx(2 / 3)
    assert body["prob"][0][RIGHT] == pytest.approx([1 / 3, 1 / 3, 1 / 3])
    assert body["slipped"][0][RIGHT] == [False, True, True]


def test_the_line_map_has_two_actions(client: TestClient) -> None:
    body = client.get("/api/maps/line").json()
    assert body["rows"] == ["S...G"] and body["action_names"] == ["left", "right"]


def test_an_unknown_map_is_404_and_never_read_from_disk(client: TestClient) -> None:
    assert client.get("/api/maps/atlantis").status_code == 404
    response = client.post("/api/solve", json={"map": "/etc/passwd"})
    assert response.status_code == 422 and response.json()["field"] == "map"


def test_compiling_a_design_gives_the_same_tables_as_a_builtin(client: TestClient) -> None:
    text = "S . . . .\n. . X . .\n. X . . .\n. . . X .\n. . . . G\n"
    compiled = client.post("/api/maps/compile", json={"text": text, "name": "copy"}).json()
    builtin = client.get("/api/maps/chapter").json()
    for table in ("next_state", "prob", "reward", "terminated", "event", "rows"):
        assert compiled[table] == builtin[table]
    assert compiled["name"] == "copy"


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (". . G\n. . .", "no start"),
        ("S . .\n. . .", "no goal"),
        ("S # .\n# . G", "no goal can be reached"),
        ("S . G\n. .", "row 2 has 2 cells"),
        ("S G", "1 row, but a map needs 2 to 32 rows"),
        ("S" + "." * 31 + "G\n" + "." * 33, "33 columns"),
        ("S . Q\n. . G", "found 'Q'"),
    ],
)
def test_a_broken_design_is_refused_naming_the_text(
    client: TestClient, text: str, words: str
) -> None:
    response = client.post("/api/maps/compile", json={"text": text})
    assert response.status_code == 422
    assert response.json()["field"] == "text"
    assert words in response.json()["message"]


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"text": "S . G\n. . .", "rewards": {"goal": "NaN"}}, "goal"),
        ({"text": "S . G\n. . .", "rewards": {"wall": 1e9}}, "wall"),
        ({"text": "S . G\n. . .", "rewards": {"treasure": 3}}, "treasure"),
        ({"text": "S . G\n. . .", "slip": 1.0}, "slip"),
        ({"text": "S . G\n. . .", "danger": "explode"}, "danger"),
    ],
)
def test_bad_rules_are_refused_naming_the_field(
    client: TestClient, body: dict[str, object], field: str
) -> None:
    response = client.post("/api/maps/compile", json=body)
    assert response.status_code == 422
    assert response.json()["field"] == field


def test_infinity_in_raw_json_is_refused(client: TestClient) -> None:
    response = client.post(
        "/api/solve",
        content=b'{"map": "chapter", "gamma": Infinity}',
        headers={"content-type": "application/json"},
    )
    assert response.status_code == 422 and response.json()["field"] == "gamma"


def test_malformed_json_is_400(client: TestClient) -> None:
    response = client.post(
        "/api/solve", content=b"{oops", headers={"content-type": "application/json"}
    )
    assert response.status_code == 400 and response.json()["field"] == "body"


def test_a_body_over_64_kib_is_413(client: TestClient) -> None:
    response = client.post("/api/maps/compile", json={"text": "." * 70_000})
    assert response.status_code == 413 and response.json()["field"] == "body"


def test_a_chunked_body_over_the_limit_is_413(database_url: str) -> None:
    small = create_app(Settings(database_url=database_url, max_body_bytes=100))
    with TestClient(small) as client:
        chunks = iter([b'{"text": "', b"." * 200, b'"}'])
        response = client.post(
            "/api/maps/compile", content=chunks, headers={"content-type": "application/json"}
        )
    assert response.status_code == 413


def test_solve_gives_the_exact_chapter_values(client: TestClient) -> None:
    body = client.post("/api/solve", json={"map": "chapter", "gamma": 0.9}).json()
    # Eight moves: seven at −1, then +10; the start's value discounts them by γ.
    expected = sum(-(0.9**t) for t in range(7)) + 10 * 0.9**7
    assert body["v"][0] == pytest.approx(expected)
    assert body["path"] == [0, 1, 2, 3, 4, 9, 14, 19, 24]
    assert body["rollout"]["reached_goal"] and body["rollout"]["steps"] == 8
    assert body["rollout"]["total_reward"] == 3.0
    assert body["policy"][24] is None


def test_solve_refuses_slip_on_the_line_world(client: TestClient) -> None:
    response = client.post("/api/solve", json={"map": "line", "slip": 0.2})
    assert response.status_code == 422 and response.json()["field"] == "slip"


def test_the_quiz_is_the_chapters_ten_questions_without_answers(client: TestClient) -> None:
    body = client.get("/api/quiz", params={"attempt": 3}).json()
    questions = body["questions"]
    assert body["attempt"] == 3
    assert [q["id"] for q in questions] == [f"q{i}" for i in range(1, 11)]
    assert questions[0]["text"] == "Reinforcement Learning learns through rewards and penalties."
    assert questions[0]["options"] == [
        {"id": "true", "text": "True"},
        {"id": "false", "text": "False"},
    ]
    assert len(questions[1]["options"]) == 4
    assert all(set(q) == {"id", "text", "options"} for q in questions)
    assert all(set(o) == {"id", "text"} for q in questions for o in q["options"])
    assert body["marks"] == {"right": 1.0, "wrong": -0.5, "blank": 0.0}


def test_an_attempt_number_fixes_the_order_of_the_options(client: TestClient) -> None:
    picked = client.get("/api/quiz").json()
    again = client.get("/api/quiz", params={"attempt": picked["attempt"]}).json()
    assert again == picked
    expected = [[o.id for o in q.options] for q in served(picked["attempt"])]
    assert [[o["id"] for o in q["options"]] for q in picked["questions"]] == expected
    orders = {
        tuple(
            o["id"] for o in client.get(f"/api/quiz?attempt={n}").json()["questions"][1]["options"]
        )
        for n in range(8)
    }
    assert len(orders) > 1


@pytest.mark.parametrize("attempt", ["-1", str(limits.MAX_SEED + 1), "1.5", "two"])
def test_an_attempt_number_out_of_range_is_refused(client: TestClient, attempt: str) -> None:
    response = client.get("/api/quiz", params={"attempt": attempt})
    assert response.status_code == 422 and response.json()["field"] == "attempt"


def test_six_right_two_wrong_two_blank_scores_five(client: TestClient) -> None:
    answers: dict[str, str | None] = {}
    for index, right in enumerate(RIGHT_ANSWERS[:6]):
        answers[f"q{index + 1}"] = right
    answers["q7"] = "false"  # wrong
    answers["q8"] = "large-penalty"  # wrong
    answers["q9"] = None
    body = client.post("/api/quiz/grade", json={"answers": answers, "name": "Ravi"}).json()
    assert (body["score"], body["correct"], body["wrong"], body["blank"]) == (5.0, 6, 2, 2)
    verdicts = [item["verdict"] for item in body["feedback"]]
    assert verdicts == ["correct"] * 6 + ["wrong", "wrong", "blank", "blank"]
    assert body["feedback"][7] == {
        "id": "q8",
        "chosen": "large-penalty",
        "answer": "large-reward",
        "answer_text": "A large positive reward",
        "verdict": "wrong",
        "explanation": QUESTIONS[7].explanation,
    }
    [stored] = client.get("/api/quiz/attempts").json()["attempts"]
    assert (stored["id"], stored["name"], stored["score"]) == (body["attempt_id"], "Ravi", 5.0)
    assert stored["answers"]["q8"] == "large-penalty"


def test_an_attempt_stored_as_positions_is_listed_as_option_ids(client: TestClient) -> None:
    # Before options had ids the grader stored positions in the bank's order.
    store = client.app.state.store  # type: ignore[attr-defined]
    store.add_attempt("Old", 1.0, {"q1": 0, "q8": 2, "q9": None})
    [stored] = client.get("/api/quiz/attempts").json()["attempts"]
    assert stored["answers"] == {"q1": "true", "q8": "large-reward", "q9": None}


@pytest.mark.parametrize(
    "answers",
    [{"q11": "true"}, {"q1": "maybe"}, {"q2": "true"}, {"q2": 1}, {"q1": 0}, {"q1": True}],
)
def test_bad_answers_are_refused(client: TestClient, answers: dict[str, object]) -> None:
    response = client.post("/api/quiz/grade", json={"answers": answers})
    assert response.status_code == 422
    assert response.json()["field"] in {"answers", "q1", "q2"}


def test_an_attempt_survives_a_restart(database_url: str) -> None:
    with TestClient(create_app(Settings(database_url=database_url))) as first:
        first.post("/api/quiz/grade", json={"answers": {"q1": "true"}, "name": "Mei"})
    with TestClient(create_app(Settings(database_url=database_url))) as second:
        [attempt] = second.get("/api/quiz/attempts").json()["attempts"]
    assert (attempt["name"], attempt["score"]) == ("Mei", 1.0)


def test_designs_are_saved_normalised_and_reloaded(client: TestClient) -> None:
    saved = client.post(
        "/api/designs", json={"name": " door ", "text": "S..\n.#G", "rewards": {"goal": 20}}
    ).json()
    assert saved["name"] == "door" and saved["text"] == "S . .\n. # G\n"
    assert saved["rewards"]["goal"] == 20.0 and saved["rewards"]["step"] == -1.0
    assert [d["name"] for d in client.get("/api/designs").json()["designs"]] == ["door"]
    assert client.get(f"/api/designs/{saved['id']}").json()["text"] == "S . .\n. # G\n"
    assert client.get("/api/designs/999").status_code == 404


def test_a_designs_rules_are_saved_and_come_back(client: TestClient) -> None:
    rules = {"danger": "restart", "slip": 0.2, "max_steps": 50}
    body = {"name": "cliff", "text": "S X G\n. . .", **rules}
    saved = client.post("/api/designs", json=body).json()
    assert {key: saved[key] for key in rules} == rules
    loaded = client.get(f"/api/designs/{saved['id']}").json()
    assert {key: loaded[key] for key in rules} == rules
    [listed] = client.get("/api/designs").json()["designs"]
    assert {key: listed[key] for key in rules} == rules


def test_a_design_saved_without_rules_gets_the_defaults(client: TestClient) -> None:
    saved = client.post("/api/designs", json={"name": "plain", "text": "S .\n. G"}).json()
    loaded = client.get(f"/api/designs/{saved['id']}").json()
    assert (loaded["danger"], loaded["slip"], loaded["max_steps"]) == ("continue", 0.0, 100)


@pytest.mark.parametrize(
    ("rule", "value"),
    [("danger", "explode"), ("slip", 1.0), ("slip", -0.1), ("max_steps", 0), ("max_steps", 1001)],
)
def test_a_design_with_a_bad_rule_is_refused_naming_it(
    client: TestClient, rule: str, value: object
) -> None:
    response = client.post("/api/designs", json={"name": "bad", "text": "S .\n. G", rule: value})
    assert response.status_code == 422 and response.json()["field"] == rule
    assert client.get("/api/designs").json()["designs"] == []


def test_an_invalid_design_is_not_saved(client: TestClient) -> None:
    response = client.post("/api/designs", json={"name": "bad", "text": "S . .\n. . ."})
    assert response.status_code == 422 and response.json()["field"] == "text"
    assert client.get("/api/designs").json()["designs"] == []


def test_the_examples_carry_their_real_output(client: TestClient) -> None:
    examples = client.get("/api/examples").json()["examples"]
    assert [e["id"] for e in examples] == ["8.10", "8.11", "8.12", "8.13", "activity-3"]
    one_update = client.get("/api/examples/8.12").json()
    assert one_update["output"] == "Updated Q-Value: 1.4500000000000002\n"
    assert client.get("/api/examples/9.99").status_code == 404


def test_the_page_and_its_modules_are_served_from_the_package(
    client: TestClient, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    page = client.get("/")
    assert page.status_code == 200 and 'data-testid="grid"' in page.text
    assert client.get("/static/js/main.js").headers["content-type"].startswith("text/javascript")


def test_the_openapi_schema_lists_the_refusals(client: TestClient) -> None:
    paths = client.get("/openapi.json").json()["paths"]
    for path in ("/api/train", "/api/solve", "/api/maps/compile", "/api/quiz/grade"):
        assert {"200", "400", "405", "413", "422"} <= set(paths[path]["post"]["responses"])
    assert {"404", "405"} <= set(paths["/api/maps/{name}"]["get"]["responses"])


@pytest.mark.parametrize(
    ("method", "path", "allow"),
    [
        ("PUT", "/api/designs", "GET, POST"),
        ("OPTIONS", "/api/designs", "GET, POST"),
        ("GET", "/api/maps/compile", "POST"),
        ("OPTIONS", "/api/maps/compile", "POST"),
        ("DELETE", "/api/designs/1", "GET"),
    ],
)
def test_a_wrong_method_is_405_allowing_every_method_of_the_path(
    client: TestClient, method: str, path: str, allow: str
) -> None:
    response = client.request(method, path)
    assert response.status_code == 405 and response.headers["allow"] == allow
    assert allow in response.json()["message"]


def test_a_missing_design_or_map_is_404_naming_the_parameter(client: TestClient) -> None:
    assert client.get("/api/designs/999").json()["field"] == "design_id"
    assert client.get("/api/maps/atlantis").json()["field"] == "name"
    response = client.get(f"/api/designs/{2**63}")
    assert response.status_code == 422 and response.json()["field"] == "design_id"


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"map": "chapter", "gamma": True}, "gamma"),
        ({"map": "chapter", "gamma": "0.5"}, "gamma"),
        ({"map": "chapter", "max_steps": "10"}, "max_steps"),
        ({"map": "chapter", "max_steps": 10.5}, "max_steps"),
        ({"map": "chapter", "rewards": {"step": True}}, "step"),
    ],
)
def test_a_field_takes_only_the_json_type_its_schema_names(
    client: TestClient, body: dict[str, object], field: str
) -> None:
    response = client.post("/api/solve", json=body)
    assert response.status_code == 422 and response.json()["field"] == field


def test_a_whole_float_counts_as_an_integer(client: TestClient) -> None:
    assert client.post("/api/solve", json={"map": "chapter", "max_steps": 10.0}).status_code == 200


def _trained(client: TestClient, **settings: object) -> dict[str, object]:
    response = client.post("/api/train", json={"trace": 0, **settings})
    assert response.status_code == 200, response.json()
    body: dict[str, object] = response.json()
    return body


@pytest.mark.parametrize(
    ("settings", "total", "optimal"),
    [
        # The recipes of 8.6 and Activity 4, on two-goals with 500 episodes (seed 0).
        ({"epsilon": 0.0}, 1.0, False),  # settles for the small goal
        ({"epsilon": 0.3}, 1.0, False),  # not enough exploration in 500 episodes
        ({"epsilon": 0.3, "episodes": 2000}, 7.0, True),
        ({"epsilon": 0.5}, 7.0, True),  # finds the real goal
        ({"epsilon": 1.0, "schedule": "linear"}, 7.0, True),
    ],
)
def test_the_exploration_recipes_show_their_lesson_on_two_goals(
    client: TestClient, settings: dict[str, object], total: float, optimal: bool
) -> None:
    body = _trained(client, map="two-goals", **settings)
    rollout = body["rollout"]
    assert isinstance(rollout, dict)
    assert (rollout["total_reward"], body["optimal"]) == (total, optimal)


@pytest.mark.parametrize("name", ["chapter", "maze"])
def test_no_exploration_still_finds_a_best_path_where_every_step_costs(
    client: TestClient, name: str
) -> None:
    # What 8.6 says: untried moves (Q = 0) beat tried ones (Q < 0), so ε = 0 still explores.
    assert _trained(client, map=name, epsilon=0.0)["optimal"] is True


def test_training_lists_every_action_tied_for_best(client: TestClient) -> None:
    body = _trained(client, map="chapter", episodes=1)
    q, policy, ties = body["q"], body["policy"], body["best_actions"]
    assert isinstance(q, list) and isinstance(policy, list) and isinstance(ties, list)
    assert ties[24] == []  # the goal decides nothing
    untouched = [
        state for state, row in enumerate(q) if row == [0.0] * 4 and policy[state] is not None
    ]
    assert untouched and all(ties[state] == [UP, RIGHT, DOWN, LEFT] for state in untouched)
    assert all(policy[s] == ties[s][0] for s in range(25) if policy[s] is not None)


@pytest.mark.parametrize(
    ("body", "field", "message"),
    [
        (
            {"alpha": 0},
            "alpha",
            "The learning rate α (alpha) must be a number greater than 0 and at most 1 (got 0).",
        ),
        (
            {"episodes": None},
            "episodes",
            "The number of episodes is empty: enter a whole number from 1 to 5000.",
        ),
        (
            {"rewards": {"danger": 2000}},
            "danger",
            "The reward for entering danger must be a number from -1000 to 1000 (got 2000).",
        ),
        (
            {"danger": "explode"},
            "danger",
            "The danger rule must be one of continue, end or restart (got 'explode').",
        ),
        (
            {"gamma": "0.5"},
            "gamma",
            "The discount γ (gamma) must be a number from 0 to 1, written as a number, "
            "not the text '0.5'.",
        ),
    ],
)
def test_refusals_name_the_field_and_its_allowed_range(
    client: TestClient, body: dict[str, object], field: str, message: str
) -> None:
    response = client.post("/api/train", json={"map": "chapter", **body})
    assert response.status_code == 422
    assert (response.json()["field"], response.json()["message"]) == (field, message)


def test_a_map_of_one_row_is_refused_in_words(client: TestClient) -> None:
    response = client.post("/api/maps/compile", json={"text": "S . G"})
    assert response.status_code == 422 and response.json()["field"] == "text"
    assert response.json()["message"] == (
        "the map has 1 row, but a map needs 2 to 32 rows: add some (one line of text per row)"
    )


def test_empty_map_text_is_refused_in_words(client: TestClient) -> None:
    response = client.post("/api/maps/compile", json={"text": ""})
    assert response.status_code == 422 and response.json()["field"] == "text"
    assert response.json()["message"] == (
        f"The map text is empty: enter 1 to {limits.MAX_MAP_TEXT} characters, one line per row "
        "like 'S . . G'."
    )


def test_a_solve_whose_values_never_settle_names_gamma(client: TestClient) -> None:
    # γ = 1 and a reward for every move: wandering pays without end.
    body = {"map": "line", "gamma": 1.0, "rewards": {"step": 1.0}}
    response = client.post("/api/solve", json=body)
    assert response.status_code == 422 and response.json()["field"] == "gamma"
    assert "did not converge" in response.json()["message"]


def test_meta_serves_the_librarys_limits(client: TestClient) -> None:
    served = client.get("/api/meta").json()["limits"]
    constants = served["constants"]
    for name in (
        "WEB_MIN_SIDE",
        "WEB_MAX_SIDE",
        "MAX_EPISODES",
        "MAX_ENV_STEPS",
        "MAX_TRACE",
        "DEFAULT_TRACE",
        "MAX_MAP_TEXT",
        "MAX_BODY_BYTES",
        "NAME_LENGTH",
        "MAX_SEED",
        "REWARD_BOUND",
        "MAX_TEMPERATURE",
        "MAX_STEPS_WEB",
        "SLIP_BELOW",
        "DEFAULT_MAX_STEPS",
    ):
        assert constants[name.lower()] == getattr(limits, name), name
    fields = {
        name: (bound["min"], bound["max"], bound["min_exclusive"], bound["max_exclusive"])
        for name, bound in served["fields"].items()
    }
    assert fields == {
        "side": (limits.WEB_MIN_SIDE, limits.WEB_MAX_SIDE, False, False),
        "episodes": (1, limits.MAX_EPISODES, False, False),
        "seed": (0, limits.MAX_SEED, False, False),
        "trace": (0, limits.MAX_TRACE, False, False),
        "max_steps": (1, limits.MAX_STEPS_WEB, False, False),
        "alpha": (0, 1, True, False),
        "gamma": (0, 1, False, False),
        "epsilon": (0, 1, False, False),
        "epsilon_min": (0, 1, False, False),
        "temperature": (0, limits.MAX_TEMPERATURE, True, False),
        "slip": (0, limits.SLIP_BELOW, False, True),
        "reward": (-limits.REWARD_BOUND, limits.REWARD_BOUND, False, False),
        "seeds": (2, limits.MAX_SEEDS_WEB, False, False),
        "trace_from": (0, limits.MAX_EPISODES - 1, False, False),
    }
    assert served["fields"]["max_steps"]["words"] == "a whole number of moves from 1 to 1000"


def _bounds(schema: dict[str, Any]) -> tuple[str, float, float, bool, bool]:
    """A JSON-schema number's type, min, max and whether each end is exclusive."""
    schema = next(part for part in schema.get("anyOf", [schema]) if part.get("type") != "null")
    low_open, high_open = "exclusiveMinimum" in schema, "exclusiveMaximum" in schema
    low = schema["exclusiveMinimum" if low_open else "minimum"]
    high = schema["exclusiveMaximum" if high_open else "maximum"]
    return schema["type"], low, high, low_open, high_open


def test_the_limits_served_are_the_limits_the_schemas_enforce(client: TestClient) -> None:
    served = client.get("/api/meta").json()["limits"]["fields"]
    schemas = client.get("/openapi.json").json()["components"]["schemas"]
    train = {
        **schemas["TrainIn"]["properties"],
        **schemas["TrainSeedsIn"]["properties"],
        **schemas["TraceIn"]["properties"],
    }
    # Sides bound the map text's rows and columns, which no schema can state.
    enforced = {name: train[name] for name in served if name not in ("side", "reward")}
    enforced["reward"] = schemas["RewardsIn"]["properties"]["goal"]
    for name, schema in enforced.items():
        bound = served[name]
        kind = "integer" if bound["whole"] else "number"
        assert _bounds(schema) == (
            kind,
            bound["min"],
            bound["max"],
            bound["min_exclusive"],
            bound["max_exclusive"],
        ), name


def test_meta_serves_the_learner_table_words_and_marks(client: TestClient) -> None:
    meta = client.get("/api/meta").json()
    assert meta["algorithms"] == [learner.to_dict() for learner in LEARNERS.values()]
    assert [learner["name"] for learner in meta["algorithms"]] == list(ALGORITHMS)
    assert meta["schedules"] == list(SCHEDULES)
    assert meta["events"] == {
        "move": "moved",
        "wall": "hit the wall",
        "danger": "entered danger",
        "goal": "reached the goal",
        "stay": "the episode is over",
        "small_goal": "reached the small goal",
    }
    assert meta["events"] == {event.label: event.message for event in Event}
    # How an episode ends, one vocabulary: a success is the goal, the small goal said apart.
    assert meta["endings"] == {
        "time_limit": "ran out of time",
        "goal": "reached the goal",
        "small_goal": "reached the small goal",
        "danger": "ended in danger",
    }
    assert meta["slip_prefix"] == SLIP_PREFIX
    assert meta["restart_suffix"] == ", back to the start"
    assert meta["marks"] == {"right": MARK_RIGHT, "wrong": MARK_WRONG, "blank": MARK_BLANK}
    assert meta["marks"] == client.get("/api/quiz").json()["marks"]
    assert meta["default_trace"] == limits.DEFAULT_TRACE
    operation = client.get("/openapi.json").json()["paths"]["/api/meta"]["get"]
    schema = operation["responses"]["200"]["content"]["application/json"]["schema"]
    assert schema == {"$ref": "#/components/schemas/MetaOut"}


def test_the_algorithm_and_schedule_choices_are_the_librarys(client: TestClient) -> None:
    properties = client.get("/openapi.json").json()["components"]["schemas"]["TrainIn"]
    assert properties["properties"]["algo"]["enum"] == list(ALGORITHMS)
    assert properties["properties"]["schedule"]["enum"] == list(SCHEDULES)
    refused = client.post("/api/train", json={"algo": "dqn"}).json()
    assert (refused["field"], refused["message"]) == (
        "algo",
        "The algorithm must be one of q_learning, sarsa, expected_sarsa, double_q or "
        "monte_carlo (got 'dqn').",
    )


def test_training_answers_the_runs_one_json_form(client: TestClient) -> None:
    settings = {"map": "two-goals", "episodes": 40, "seed": 3, "epsilon": 0.3, "trace": 5}
    body = client.post("/api/train", json=settings).json()
    # The server trains with the compiled kernel (the same numbers as CPython's).
    result = rewardlab.train(
        load_map("two-goals"),
        algo="q_learning",
        episodes=40,
        seed=3,
        epsilon=0.3,
        trace=5,
        backend="numba",
    )
    expected = jsonable(result.to_dict())
    assert list(body) == list(expected)
    assert {**body, "seconds": 0} == {**expected, "seconds": 0}
    assert body["path"] == body["rollout"]["path"] and body["evaluation"]["episodes"] == 100
    assert len(body["trace"]) == 5


def test_solving_answers_the_plans_one_json_form(client: TestClient) -> None:
    body = client.post("/api/solve", json={"map": "maze", "gamma": 0.95}).json()
    assert body == value_iteration(load_map("maze"), gamma=0.95).to_dict()
    assert body["path"] == body["rollout"]["path"] and body["rollout"]["reached_goal"]


def test_several_seeds_are_the_same_run_for_each_seed(client: TestClient) -> None:
    settings = {"map": "chapter", "episodes": 30, "seed": 4, "epsilon": 0.2}
    body = client.post("/api/train/seeds", json={**settings, "seeds": 3}).json()
    assert [run["seed"] for run in body["runs"]] == [4, 5, 6]
    for run in body["runs"]:
        alone = rewardlab.train(load_map("chapter"), episodes=30, seed=run["seed"], epsilon=0.2)
        assert run["returns"] == alone.returns.tolist()
        assert alone.path is not None
        assert run["path_return"] == alone.path.total_reward


def test_several_seeds_share_one_requests_step_budget(client: TestClient) -> None:
    # The cliff's 1000-move time limit: 3 × 200 × 1000 steps is over the budget.
    refused = client.post("/api/train/seeds", json={"map": "cliff", "episodes": 200, "seeds": 3})
    assert refused.status_code == 422 and refused.json()["field"] == "episodes"
    assert refused.json()["message"].startswith(
        "seeds × episodes × max_steps = 3 × 200 × 1000 = 600,000 environment steps"
    )
    too_many = client.post("/api/train/seeds", json={"seeds": limits.MAX_SEEDS_WEB + 1})
    assert too_many.status_code == 422 and too_many.json()["field"] == "seeds"


def test_a_trace_can_start_at_any_episode_of_the_same_run(client: TestClient) -> None:
    settings = {"map": "chapter", "episodes": 50, "seed": 2, "trace": 20}
    whole = client.post("/api/train", json=settings).json()
    late = client.post("/api/train/trace", json={**settings, "trace_from": 49}).json()
    assert late["trace_from"] == 49 and late["trace"][0]["episode"] == 49
    q = late["trace_q"]
    for update in late["trace"]:
        assert q[update["state"]][update["action"]] == update["old_q"]
        q[update["state"]][update["action"]] = update["new_q"]
    # The last episode's updates end on the run's own learned table.
    if late["trace"][-1]["terminated"] and len(late["trace"]) < 20:
        assert q == whole["q"]
    refused = client.post("/api/train/trace", json={**settings, "trace_from": 50})
    assert refused.status_code == 422 and refused.json()["field"] == "trace_from"
