"""Every kind of damaged run file is a RunFileError; killed saves leave nothing for long."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import rewardlab as rl
from rewardlab.agents.saving import remove_orphans
from rewardlab.limits import ORPHAN_SECONDS


@pytest.fixture(scope="module")
def good(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return rl.save_run(rl.train("chapter", episodes=20, seed=0), tmp_path_factory.mktemp("r") / "r")


def _entries(path: Path) -> dict[str, Any]:
    with np.load(path, allow_pickle=False) as archive:
        return {key: archive[key] for key in archive.files}


def _rewrite(good: Path, tmp: Path, change: Callable[[dict[str, np.ndarray]], None]) -> Path:
    entries = _entries(good)
    change(entries)
    target = tmp / "damaged.npz"
    np.savez(target, **entries)
    return target


def _meta(change: Callable[[dict[str, Any]], object]) -> Callable[[dict[str, np.ndarray]], None]:
    def apply(entries: dict[str, np.ndarray]) -> None:
        entries["meta"] = np.array(json.dumps(change(json.loads(str(entries["meta"])))))

    return apply


def _set(key: str, value: object) -> Callable[[dict[str, np.ndarray]], None]:
    def apply(entries: dict[str, np.ndarray]) -> None:
        entries[key] = np.asarray(value)

    return apply


def _drop(key: str) -> Callable[[dict[str, np.ndarray]], None]:
    def apply(entries: dict[str, np.ndarray]) -> None:
        del entries[key]

    return apply


DAMAGE: dict[str, Callable[[dict[str, np.ndarray]], None]] = {
    "q holds text": _set("q", np.full((25, 4), "x")),
    "q is 1-D": _set("q", np.zeros(100)),
    "q is 3-D": _set("q", np.zeros((25, 4, 1))),
    "q holds NaN": _set("q", np.full((25, 4), np.nan)),
    "returns is 2-D": _set("returns", np.zeros((20, 2))),
    "lengths are floats": _set("lengths", np.zeros(20)),
    "meta is a number": _set("meta", np.array(3)),
    "meta is a list of texts": _set("meta", np.array(["{}", "{}"])),
    "meta is not JSON": _set("meta", np.array("{not json")),
    "meta is a JSON list": _meta(lambda m: [m]),
    "an array is missing": _drop("explored"),
    "meta is missing": _drop("meta"),
    "a meta key is missing": _meta(lambda m: {k: v for k, v in m.items() if k != "config"}),
    "config is not an object": _meta(lambda m: {**m, "config": [1]}),
    "config has a wrong type": _meta(
        lambda m: {**m, "config": {**dict(m["config"]), "episodes": "x"}}
    ),
    "the world is garbage": _meta(lambda m: {**m, "world": {"kind": "?", "rows": 5}}),
    "the world is a number": _meta(lambda m: {**m, "world": 5}),
    "the trace is a number": _meta(lambda m: {**m, "trace": 5}),
    "the trace holds numbers": _meta(lambda m: {**m, "trace": [1, 2]}),
    "seed is text": _meta(lambda m: {**m, "seed": "0"}),
}


@pytest.mark.parametrize("damage", DAMAGE, ids=list(DAMAGE))
def test_damaged_members_are_a_run_file_error(good: Path, tmp_path: Path, damage: str) -> None:
    with pytest.raises(rl.RunFileError, match=r"damaged|not a rewardlab run file|cannot read"):
        rl.load_run(_rewrite(good, tmp_path, DAMAGE[damage]))


def _plain_npy(target: Path) -> None:
    np.save(target.with_suffix(".npy"), np.zeros(3))
    target.with_suffix(".npy").rename(target)


def _truncated(good: Path, target: Path) -> None:
    target.write_bytes(good.read_bytes()[: good.stat().st_size // 2])


def _flipped(good: Path, target: Path) -> None:
    data = bytearray(good.read_bytes())
    with zipfile.ZipFile(good) as archive:
        info = archive.getinfo("q.npy")
    # Inside the compressed data of q.npy: a CRC or zlib error when read.
    at = info.header_offset + 30 + len(info.filename) + len(info.extra) + 20
    data[at : at + 8] = bytes(255 - b for b in data[at : at + 8])
    target.write_bytes(bytes(data))


FILES: dict[str, Callable[[Path, Path], object]] = {
    "truncated zip": _truncated,
    "corrupted compressed member": _flipped,
    "empty file": lambda good, target: target.write_bytes(b""),
    "text file": lambda good, target: target.write_text("hello"),
    "a plain .npy array": lambda good, target: _plain_npy(target),
    "a zip of other things": lambda good, target: zipfile.ZipFile(target, "w").close(),
}


@pytest.mark.parametrize("damage", FILES, ids=list(FILES))
def test_damaged_files_are_a_run_file_error(good: Path, tmp_path: Path, damage: str) -> None:
    target = tmp_path / "damaged.npz"
    FILES[damage](good, target)
    with pytest.raises(rl.RunFileError):
        rl.load_run(target)


def test_an_old_orphan_is_removed_by_the_next_save_and_a_young_one_kept(tmp_path: Path) -> None:
    target = tmp_path / "run.npz"
    old = tmp_path / ".run.npz.killed1.tmp"
    young = tmp_path / ".run.npz.inflight.tmp"
    other = tmp_path / ".other.npz.killed2.tmp"
    for orphan in (old, young, other):
        orphan.write_bytes(b"half")
    long_ago = time.time() - ORPHAN_SECONDS - 5
    os.utime(old, (long_ago, long_ago))
    os.utime(other, (long_ago, long_ago))
    rl.save_run(rl.train("line", episodes=5, seed=0), target)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [target.name, young.name, other.name]
    )
    assert remove_orphans(tmp_path / "other.npz") == [other]


SAVER = """
import sys, rewardlab as rl
result = rl.train("maze", episodes=300, seed=0)
print("ready", flush=True)
while True:
    rl.save_run(result, sys.argv[1])
"""


def test_a_save_killed_by_sigkill_leaves_the_old_file_and_no_orphan_for_long(
    tmp_path: Path,
) -> None:
    target = tmp_path / "run.npz"
    rl.save_run(rl.train("line", episodes=5, seed=0), target)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    saver = subprocess.Popen(
        [sys.executable, "-c", SAVER, str(target)], stdout=subprocess.PIPE, env=env, text=True
    )
    try:
        assert saver.stdout is not None and saver.stdout.readline().strip() == "ready"
        time.sleep(0.3)
    finally:
        saver.send_signal(signal.SIGKILL)
        saver.wait(10)
    rl.load_run(target)  # whole: the old file or a complete new one
    leftovers = [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    long_ago = time.time() - ORPHAN_SECONDS - 5
    for orphan in leftovers:
        os.utime(orphan, (long_ago, long_ago))
    rl.save_run(rl.train("line", episodes=5, seed=0), target)
    assert [p.name for p in tmp_path.iterdir()] == ["run.npz"]
