"""Saving runs: arrays in ``.npz``, metadata as JSON inside it, written atomically; no pickle.

A run file is a NumPy ``.npz`` archive holding the Q-table and the curves, plus one
entry ``meta`` with a JSON document (algorithm, config, seed, backend, the world to rebuild
it). Loading uses ``allow_pickle=False`` throughout, so a planted pickle cannot run code:
it is refused with a :class:`RunFileError`. Files are written to a temporary file in the
same folder, flushed to disk, then renamed over the target, so a crash never leaves half
a file. CSV and JSON exports are for spreadsheets and other tools.
"""

from __future__ import annotations

import csv
import glob
import io
import json
import os
import tempfile
import time
import zipfile
import zlib
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

import numpy as np
from numpy.lib.npyio import NpzFile
from numpy.typing import NDArray

from rewardlab.agents.config import TDConfig
from rewardlab.agents.result import GreedyCurve, TrainResult
from rewardlab.envs.mdp import ENDINGS, Ending, TabularMDP
from rewardlab.errors import RewardLabError, RunFileError
from rewardlab.limits import ORPHAN_SECONDS, step_cap

FORMAT = "rewardlab-run"
VERSION = 2
"""Version 2 keeps how each episode ended (``endings``), the greedy curve and the late
Q-table; version 1 kept only whether each episode reached a goal (``successes``)."""
READS = (1, 2)
ARRAYS = ("q", "returns", "lengths", "epsilons", "endings", "explored")
VERSION_1_ARRAYS = ("q", "returns", "lengths", "epsilons", "successes", "explored")
GREEDY_ARRAYS = ("greedy_episodes", "greedy_returns", *(f"greedy_{e.label}" for e in ENDINGS))
"""The greedy curve, when the run has one."""
MODEL_ARRAYS = ("next_state", "prob", "reward", "terminated", "start", "terminal")
"""A run without a rewardlab world (a Gymnasium env's model) keeps these, prefixed ``mdp_``."""
META_FIELDS = {"algo": str, "seed": int, "backend": str, "seconds": float, "config": dict}


def atomic_write(path: str | Path, write: Callable[[IO[bytes]], None]) -> Path:
    """Write ``path`` through ``write(file)`` into a temp file, fsync, then rename over it.

    A crash or an error part-way leaves the old file (or none) in place, never half a
    file. The new file gets the usual permissions (``0o666`` less the umask).

    Raises:
        RunFileError: the folder cannot be made or written to (naming ``path``).
    """
    target = Path(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        remove_orphans(target)
        handle, temp_name = tempfile.mkstemp(
            dir=target.parent, prefix=_temp_prefix(target), suffix=TEMP_SUFFIX
        )
    except OSError as error:
        raise RunFileError(
            f"cannot write {str(target)!r}: {error.strerror or error}; "
            "give a path in a folder you can write to"
        ) from None
    try:
        # mkstemp makes owner-only files; a saved run should be as readable as any file.
        os.fchmod(handle, 0o666 & ~_umask())
        with os.fdopen(handle, "wb") as file:
            write(file)
            file.flush()
            os.fsync(file.fileno())
        os.replace(temp_name, target)
    except BaseException:
        Path(temp_name).unlink(missing_ok=True)
        raise
    return target


TEMP_SUFFIX = ".tmp"


def _temp_prefix(target: Path) -> str:
    return f".{target.name}."


def remove_orphans(target: Path, older_than: float = ORPHAN_SECONDS) -> list[Path]:
    """Delete temp files an earlier write of ``target`` left when it was killed.

    Only those at least ``older_than`` seconds old go: a younger one may belong to a
    write still under way in another process. Returns the files removed.
    """
    removed = []
    now = time.time()
    for candidate in target.parent.glob(f"{glob.escape(_temp_prefix(target))}*{TEMP_SUFFIX}"):
        try:
            if now - candidate.stat().st_mtime >= older_than:
                candidate.unlink()
                removed.append(candidate)
        except OSError:
            continue  # gone already, or not ours to remove: the save goes on
    return removed


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _world_description(world: Any) -> dict[str, Any] | None:
    """The world's own spec (see :meth:`rewardlab.envs.World.spec`), or ``None``.

    A run trained on a Gymnasium model, or on a user's object with only ``.mdp()``,
    has no world to rebuild; its model arrays are saved instead.
    """
    spec = getattr(world, "spec", None)
    return spec() if callable(spec) else None


def _rebuild_world(description: dict[str, Any] | None) -> Any:
    from rewardlab.envs.maps import world_from_spec

    return world_from_spec(description) if description is not None else None


def save_run(result: TrainResult, path: str | Path) -> Path:
    """Save ``result`` to ``path`` (``.npz`` is added when missing), atomically.

    Returns:
        The path written.
    """
    target = Path(path)
    if target.suffix != ".npz":
        target = target.with_name(target.name + ".npz")
    meta = {
        "format": FORMAT,
        "version": VERSION,
        "algo": result.algo,
        "seed": result.seed,
        "backend": result.backend,
        "seconds": result.seconds,
        "env_name": result.env_name,
        "config": result.config.as_dict(),
        "world": _world_description(result.world),
        "trace": result.trace,
    }
    arrays = {name: np.asarray(getattr(result, name)) for name in ARRAYS}
    if result.greedy is not None:
        arrays["greedy_episodes"] = result.greedy.episodes
        arrays["greedy_returns"] = result.greedy.returns
        for ending in ENDINGS:
            arrays[f"greedy_{ending.label}"] = result.greedy.chances[ending.label]
    if result.late_q is not None:
        arrays["late_q"] = result.late_q
    mdp = result.mdp
    if result.world is None and mdp is not None:
        for name in MODEL_ARRAYS:
            value = getattr(mdp, name)
            arrays[f"mdp_{name}"] = np.asarray(mdp.terminal_mask if value is None else value)
        meta["mdp"] = {
            "name": mdp.name,
            "action_names": list(mdp.action_names),
            "shape": list(mdp.shape) if mdp.shape else None,
            "max_steps": mdp.max_steps,
        }
    arrays["meta"] = np.array(json.dumps(meta))

    def write(file: IO[bytes]) -> None:
        np.savez_compressed(file, **arrays)  # type: ignore[arg-type]

    return atomic_write(target, write)


def load_run(path: str | Path) -> TrainResult:
    """Load a run saved by :func:`save_run`; never unpickles anything.

    Raises:
        RunFileError: the file is missing, not a rewardlab run, or damaged.
    """
    source = Path(path)
    name = repr(str(source))
    if not source.exists():
        raise RunFileError(f"no run file at {name}; save one with --save PATH")
    try:
        loaded = np.load(source, allow_pickle=False)
        if not isinstance(loaded, NpzFile):
            raise RunFileError(f"{name} is not a rewardlab run file (not an .npz archive)")
        with loaded as archive:
            needed = ARRAYS if "endings" in archive.files else VERSION_1_ARRAYS
            missing = [key for key in (*needed, "meta") if key not in archive.files]
            if missing:
                raise RunFileError(
                    f"{name} is not a rewardlab run file (missing {', '.join(missing)})"
                )
            arrays = {key: archive[key] for key in archive.files if key != "meta"}
            meta_array = archive["meta"]
            if meta_array.shape != () or meta_array.dtype.kind != "U":
                raise RunFileError(f"run file {name} is damaged: its meta entry is not text")
            meta = json.loads(str(meta_array))
    except RunFileError:
        raise
    except (
        ValueError,
        OSError,
        EOFError,
        zipfile.BadZipFile,
        zlib.error,
        json.JSONDecodeError,
    ) as error:
        raise RunFileError(
            f"cannot read run file {name}: {error} (only rewardlab .npz runs load; "
            "pickled data is refused)"
        ) from None
    _check_meta(meta, name)
    _check_arrays(arrays, name)
    try:
        return _result(meta, arrays, name)
    except RunFileError:
        raise
    except (RewardLabError, TypeError, ValueError, KeyError, AttributeError, IndexError) as error:
        raise RunFileError(f"run file {name} is damaged: {error}") from None


_KINDS = {
    "q": "fiu",
    "returns": "fiu",
    "lengths": "iu",
    "epsilons": "fiu",
    "explored": "biu",
}
_ENDING_KINDS = {"endings": "iu", "successes": "biu"}
"""Version 2 keeps ``endings``, version 1 ``successes``: whichever the file has."""
"""The numeric kinds each array may hold (``f`` float, ``i``/``u`` integer, ``b`` bool)."""


def _check_arrays(arrays: dict[str, Any], name: str) -> None:
    kinds_of = {**_KINDS, **{k: v for k, v in _ENDING_KINDS.items() if k in arrays}}
    for key, kinds in kinds_of.items():
        array = arrays[key]
        ndim = 2 if key == "q" else 1
        if array.dtype.kind not in kinds or array.ndim != ndim:
            raise RunFileError(
                f"run file {name} is damaged: {key!r} should be a {ndim}-D array of numbers, "
                f"not {array.ndim}-D {array.dtype}"
            )
    if not np.isfinite(arrays["q"]).all():
        raise RunFileError(f"run file {name} is damaged: its Q-table holds NaN or infinity")


def _result(meta: dict[str, Any], arrays: dict[str, Any], name: str) -> TrainResult:
    config = TDConfig(**meta["config"])
    world = _rebuild_world(meta.get("world"))
    mdp = world.mdp() if world is not None else _rebuild_mdp(meta.get("mdp"), arrays)
    q = arrays["q"].astype(np.float64)
    if mdp is not None and q.shape != (mdp.n_states, mdp.n_actions):
        raise RunFileError(
            f"run file {name} is damaged: its Q-table has shape {q.shape} but its world has "
            f"{mdp.n_states} states and {mdp.n_actions} actions"
        )
    ending_key = "endings" if "endings" in arrays else "successes"
    curves = {key: arrays[key] for key in (*_KINDS, ending_key) if key != "q"}
    if any(curve.shape != (config.episodes,) for curve in curves.values()):
        raise RunFileError(f"run file {name} is damaged: its curves are not one per episode")
    lengths = curves["lengths"].astype(np.int64)
    if ending_key == "endings":
        endings = curves["endings"].astype(np.int8)
        if endings.size and not ((endings >= 0) & (endings < len(ENDINGS))).all():
            raise RunFileError(f"run file {name} is damaged: an episode's ending is no ending")
    else:
        endings = _version_1_endings(curves["successes"].astype(np.bool_), lengths, mdp, config)
    trace = meta.get("trace", [])
    if not isinstance(trace, list) or not all(isinstance(step, dict) for step in trace):
        raise RunFileError(f"run file {name} is damaged: its trace is not a list of steps")
    return TrainResult(
        algo=meta["algo"],
        config=config,
        seed=int(meta["seed"]),
        backend=meta["backend"],
        seconds=float(meta["seconds"]),
        q=q,
        returns=curves["returns"].astype(np.float64),
        lengths=lengths,
        epsilons=curves["epsilons"].astype(np.float64),
        endings=endings,
        explored=curves["explored"].astype(np.int64),
        mdp=mdp,
        env_name=str(meta.get("env_name", "")),
        trace=trace,
        world=world,
        greedy=_greedy_curve(arrays, name),
        late_q=_late_q(arrays, q.shape, name),
    )


def _version_1_endings(
    successes: NDArray[np.bool_],
    lengths: NDArray[np.int64],
    mdp: TabularMDP | None,
    config: TDConfig,
) -> NDArray[np.int8]:
    """How the episodes of a version 1 file ended, which kept only its successes: the goal
    where it succeeded; the time limit where the episode ran to the step cap; otherwise the
    model's one other way to end (danger where it has several, or none is known)."""
    cap = step_cap(config.max_steps, mdp.max_steps if mdp is not None else None)
    present = mdp.endings_present() if mdp is not None else set()
    others = sorted(present - {Ending.GOAL, Ending.TIME_LIMIT})
    other = others[0] if len(others) == 1 else Ending.DANGER
    endings = np.where(lengths >= cap, Ending.TIME_LIMIT, other).astype(np.int8)
    endings[successes] = Ending.GOAL
    return endings


def _greedy_curve(arrays: dict[str, Any], name: str) -> GreedyCurve | None:
    if not all(key in arrays for key in GREEDY_ARRAYS):
        return None
    episodes = arrays["greedy_episodes"]
    curves = {key: arrays[key] for key in GREEDY_ARRAYS[1:]}
    if (
        episodes.ndim != 1
        or episodes.dtype.kind not in "iu"
        or any(c.shape != episodes.shape or c.dtype.kind != "f" for c in curves.values())
        or not all(np.isfinite(c).all() for c in curves.values())
    ):
        raise RunFileError(
            f"run file {name} is damaged: its greedy curve is not one number a point"
        )
    return GreedyCurve(
        episodes=episodes.astype(np.int64),
        returns=curves["greedy_returns"].astype(np.float64),
        chances={e.label: curves[f"greedy_{e.label}"].astype(np.float64) for e in ENDINGS},
    )


def _late_q(
    arrays: dict[str, Any], shape: tuple[int, ...], name: str
) -> NDArray[np.float64] | None:
    if "late_q" not in arrays:
        return None
    late = arrays["late_q"]
    if late.shape != shape or late.dtype.kind not in "fiu" or not np.isfinite(late).all():
        raise RunFileError(f"run file {name} is damaged: its late Q-table does not fit its Q-table")
    return np.asarray(late, dtype=np.float64)


def _check_meta(meta: Any, name: str) -> None:
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise RunFileError(f"{name} is not a rewardlab run file")
    if meta.get("version") not in READS:
        raise RunFileError(
            f"{name} is a version {meta.get('version')!r} run file; this rewardlab reads "
            f"versions {' and '.join(map(str, READS))}"
        )
    for key, kind in META_FIELDS.items():
        value = meta.get(key)
        if not isinstance(value, kind) and not (kind is float and isinstance(value, int)):
            raise RunFileError(
                f"run file {name} is damaged: {key!r} is missing or not a {kind.__name__}"
            )


def _rebuild_mdp(description: Any, arrays: dict[str, Any]) -> TabularMDP | None:
    if description is None:
        return None
    model = {key: arrays[f"mdp_{key}"] for key in MODEL_ARRAYS}
    shape = description.get("shape")
    return TabularMDP(
        next_state=model["next_state"].astype(np.int64),
        prob=model["prob"].astype(np.float64),
        reward=model["reward"].astype(np.float64),
        terminated=model["terminated"].astype(np.bool_),
        start=model["start"].astype(np.float64),
        terminal=model["terminal"].astype(np.bool_),
        shape=tuple(shape) if shape else None,
        action_names=tuple(description.get("action_names", ())),
        max_steps=description.get("max_steps"),
        name=str(description.get("name", "")),
    )


def q_table_csv(result: TrainResult) -> str:
    """The Q-table as CSV: one row per state, one column per action."""
    names = result.mdp.action_names if result.mdp is not None else range(result.q.shape[1])
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["state", *names])
    for state, row in enumerate(result.q):
        writer.writerow([state, *(repr(float(x)) for x in row)])
    return buffer.getvalue()


def curves_csv(result: TrainResult) -> str:
    """The per-episode curves as CSV."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["episode", "return", "length", "epsilon", "success", "ending", "explored"])
    rows = zip(
        result.returns,
        result.lengths,
        result.epsilons,
        result.endings,
        result.explored,
        strict=True,
    )
    for episode, (ret, length, eps, ending, explored) in enumerate(rows):
        how = Ending(int(ending))
        success = int(how is Ending.GOAL)
        writer.writerow(
            [episode, repr(float(ret)), int(length), repr(float(eps)), success, how.label,
             int(explored)]
        )
    return buffer.getvalue()


def export_run(result: TrainResult, folder: str | Path) -> list[Path]:
    """Write ``q.csv``, ``curves.csv`` and ``run.json`` into ``folder`` (each atomically)."""
    out = Path(folder)
    texts = {
        "q.csv": q_table_csv(result),
        "curves.csv": curves_csv(result),
        "run.json": json.dumps(result.to_dict(), indent=1, allow_nan=False),
    }
    return [write_text(out / name, text) for name, text in texts.items()]


def write_text(path: Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""

    def write(file: IO[bytes]) -> None:
        file.write(text.encode("utf-8"))

    return atomic_write(path, write)
