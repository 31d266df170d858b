"""Many seeds at once: same bytes as one seed at a time, whatever the number of workers."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from rewardlab import train
from rewardlab.batch.parallel import check_workers, parse_seed_range, train_many
from rewardlab.errors import ConfigError


def test_parse_seed_range() -> None:
    assert parse_seed_range("0-3") == [0, 1, 2, 3]
    assert parse_seed_range("7") == [7]
    assert parse_seed_range("0-1, 5,9-10") == [0, 1, 5, 9, 10]


@pytest.mark.parametrize("text", ["", "a-b", "5-2", "1,1", "-3"])
def test_bad_seed_text_is_refused(text: str) -> None:
    with pytest.raises(ConfigError):
        parse_seed_range(text)


@pytest.mark.parametrize("backend", ["python", "numba"])
def test_workers_do_not_change_results(backend: str) -> None:
    settings: dict[str, Any] = {"algo": "sarsa", "episodes": 60, "backend": backend}
    one = train_many("cliff", seeds="0-5", workers=1, **settings)
    two = train_many("cliff", seeds="0-5", workers=2, **settings)
    assert one.seeds == two.seeds == [0, 1, 2, 3, 4, 5]
    assert two.workers == 2
    alone = train("cliff", seed=4, **settings)
    for a, b in zip(one.results, two.results, strict=True):
        assert a.q.tobytes() == b.q.tobytes()
    assert two.results[4].q.tobytes() == alone.q.tobytes()
    assert two.results[4].mdp is not None


def test_summary_holds_mean_and_spread() -> None:
    many = train_many("chapter", seeds=range(4), workers=2, episodes=30)
    summary = many.summary()
    assert np.allclose(summary["mean_returns"], many.returns.mean(axis=0))
    assert np.allclose(summary["std_returns"], many.returns.std(axis=0))
    assert summary["seeds"] == [0, 1, 2, 3]
    assert len(summary["mean_returns"]) == 30


def test_bad_arguments_fail_before_any_worker() -> None:
    with pytest.raises(ConfigError, match="alpha"):
        train_many("chapter", seeds=range(3), alpha=5.0)
    with pytest.raises(ConfigError, match="workers"):
        train_many("chapter", seeds=range(3), workers=0)


@pytest.mark.parametrize("workers", [0, -1, 1.5, True, "2"])
def test_check_workers_refuses_anything_but_a_whole_number_from_1(workers: object) -> None:
    with pytest.raises(ConfigError, match=f"got {workers!r}; leave it out") as caught:
        check_workers(workers)
    assert caught.value.field == "workers"


def test_check_workers_passes_good_counts_through() -> None:
    assert check_workers(None) is None
    assert check_workers(3) == 3


def test_too_many_seeds_counts_every_range() -> None:
    with pytest.raises(ConfigError, match=r"^at most 100000 seeds at once, got 100006 "):
        parse_seed_range("0-5,10-100009")
