"""Run files: a training run saved and loaded whole, never by pickle, damaged files refused."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import rewardlab as rl


def test_save_load_round_trip(tmp_path: Path) -> None:
    result = rl.train("cliff", algo="sarsa", episodes=100, seed=2, trace=3)
    path = rl.save_run(result, tmp_path / "run")
    assert path.name == "run.npz"
    loaded = rl.load_run(path)
    assert loaded.q.tobytes() == result.q.tobytes()
    assert loaded.returns.tobytes() == result.returns.tobytes()
    assert (loaded.algo, loaded.seed, loaded.config) == (result.algo, result.seed, result.config)
    assert loaded.trace == result.trace
    assert loaded.path is not None and result.path is not None
    assert loaded.path.states == result.path.states
    assert [p.name for p in tmp_path.iterdir()] == ["run.npz"]  # no temp file left behind


def test_a_planted_pickle_is_refused_and_never_run(tmp_path: Path) -> None:
    import pickle

    marker = tmp_path / "ran"

    class Payload:
        def __reduce__(self) -> tuple[Any, ...]:
            return (marker.write_text, ("pwned",))

    planted = tmp_path / "run.npz"
    planted.write_bytes(pickle.dumps(Payload()))
    with pytest.raises(rl.RunFileError, match="pickled data is refused"):
        rl.load_run(planted)
    arrays: dict[str, Any] = {
        name: np.zeros(1) for name in ("returns", "lengths", "epsilons", "successes", "explored")
    }
    np.savez(
        tmp_path / "object.npz",
        q=np.array([Payload()], dtype=object),
        meta=np.array("{}"),
        **arrays,
    )
    with pytest.raises(rl.RunFileError):
        rl.load_run(tmp_path / "object.npz")
    assert not marker.exists()


def test_loading_a_missing_or_foreign_file_says_what_is_wrong(tmp_path: Path) -> None:
    with pytest.raises(rl.RunFileError, match="no run file at"):
        rl.load_run(tmp_path / "absent.npz")
    np.savez(tmp_path / "other.npz", weights=np.zeros(3))
    with pytest.raises(rl.RunFileError, match="is not a rewardlab run file"):
        rl.load_run(tmp_path / "other.npz")


def test_exports_are_csv_and_json(tmp_path: Path) -> None:
    import json

    from rewardlab.agents.saving import export_run

    result = rl.train("line", episodes=20, seed=0)
    export_run(result, tmp_path)
    q_rows = (tmp_path / "q.csv").read_text().splitlines()
    assert q_rows[0] == "state,left,right" and len(q_rows) == 6
    assert float(q_rows[4].split(",")[2]) == result.q[3, 1]
    curves = (tmp_path / "curves.csv").read_text().splitlines()
    assert len(curves) == 21
    document = json.loads((tmp_path / "run.json").read_text())
    assert document["q"] == result.q.tolist()


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"meta": lambda m: [1, 2]}, "is not a rewardlab run file"),
        ({"meta": lambda m: {**m, "version": 99}}, "is a version 99 run file"),
        ({"meta": lambda m: {k: v for k, v in m.items() if k != "seed"}}, "'seed' is missing"),
        ({"meta": lambda m: {**m, "config": {**m["config"], "colour": 1}}}, "is damaged"),
        ({"meta": lambda m: {**m, "config": {**m["config"], "alpha": 7}}}, "alpha must be in"),
        ({"q": np.zeros((3, 4))}, r"its Q-table has shape \(3, 4\) but its world has 25 states"),
        ({"returns": np.zeros(3)}, "its curves are not one per episode"),
    ],
)
def test_a_damaged_run_file_is_refused_by_name(
    tmp_path: Path, changes: dict[str, Any], message: str
) -> None:
    saved = rl.save_run(rl.train("chapter", episodes=20, seed=0), tmp_path / "run")
    with pytest.raises(rl.RunFileError, match=message):
        rl.load_run(_resave(saved, tmp_path, **changes))


def test_a_gymnasium_run_keeps_its_model(tmp_path: Path) -> None:
    result = rl.train(gym.make("CliffWalking-v1"), episodes=200, seed=1, alpha=0.5, gamma=1.0)
    loaded = rl.load_run(rl.save_run(result, tmp_path / "cliff"))
    assert loaded.mdp is not None and loaded.world is None
    assert loaded.mdp.action_names == ("up", "right", "down", "left")
    assert loaded.path is not None and result.path is not None
    assert loaded.path.states == result.path.states
    assert loaded.optimal == result.optimal
    assert loaded.evaluate(20).success_rate == result.evaluate(20).success_rate


def test_saved_files_are_readable_and_a_failed_save_keeps_the_old_one(tmp_path: Path) -> None:
    import os
    import stat

    from rewardlab.agents.saving import atomic_write

    target = rl.save_run(rl.train("line", episodes=5, seed=0), tmp_path / "run.npz")
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask
    before = target.read_bytes()

    def fail_half_way(file: Any) -> None:
        file.write(b"half a file")
        raise RuntimeError("disk unplugged")

    with pytest.raises(RuntimeError, match="disk unplugged"):
        atomic_write(target, fail_half_way)
    assert target.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.npz"]


def test_saving_where_no_folder_can_be_made_names_the_path(tmp_path: Path) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    with pytest.raises(rl.RunFileError, match=r"cannot write '.*a-file/run.npz'"):
        rl.save_run(rl.train("line", episodes=5, seed=0), blocker / "run.npz")


def _resave(path: Path, tmp_path: Path, **changes: Any) -> Path:
    """A copy of the run file at ``path`` with some entries replaced."""
    import json

    with np.load(path, allow_pickle=False) as archive:
        entries = {key: archive[key] for key in archive.files}
    meta = json.loads(str(entries["meta"]))
    for key, value in changes.items():
        if key == "meta":
            meta = value(meta)
        else:
            entries[key] = value
    entries["meta"] = np.array(json.dumps(meta))
    damaged = tmp_path / "damaged.npz"
    np.savez(damaged, **entries)
    return damaged
