"""Bad input on the command line: one ``error:`` line on stderr, exit code 2, no work done."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from .conftest import Run


def rewardlab(*args: str) -> subprocess.CompletedProcess[str]:
    """``rewardlab ARGS`` as a real process, so warnings printed to stderr show up too."""
    return subprocess.run(
        [sys.executable, "-c", "from rewardlab.cli import main; main()", *args],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )


@pytest.mark.parametrize("workers", ["-1", "0"])
def test_sweep_refuses_a_worker_count_below_one(run: Run, workers: str) -> None:
    code, out, err = run("sweep", "--workers", workers, "--episodes", "5")
    assert (code, out) == (2, "")
    assert err == (
        f"error: workers must be a whole number ≥ 1, got {workers}; "
        "leave it out to use one process per core\n"
    )


def test_too_many_seeds_says_how_many_were_given(run: Run) -> None:
    code, out, err = run("train", "--seeds", "0-100000")
    assert (code, out) == (2, "")
    assert err == (
        "error: at most 100000 seeds at once, got 100001 ('0-100000'); "
        "split them over several runs\n"
    )


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("x.xyz", "--plot {path} must end in .png or .svg (got '.xyz'); e.g. --plot curve.png"),
        (
            "curve",
            "--plot {path} must end in .png or .svg (got 'no suffix'); e.g. --plot curve.png",
        ),
        (
            "missing/curve.png",
            "--plot {path}: the folder {folder} does not exist; create it first "
            "or write the figure somewhere else",
        ),
    ],
)
def test_a_bad_plot_path_is_refused_before_training(
    run: Run, tmp_path: Path, name: str, message: str
) -> None:
    path = tmp_path / name
    code, out, err = run("train", "--seeds", "0-1", "--episodes", "5", "--plot", str(path))
    # Nothing on stdout: the run never started.
    assert (code, out) == (2, "")
    assert err == "error: " + message.format(path=path, folder=path.parent) + "\n"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("suffix", "magic"), [(".png", b"\x89PNG"), (".SVG", b"<?xml")])
def test_plot_writes_the_figure_and_no_temp_file(
    run: Run, tmp_path: Path, suffix: str, magic: bytes
) -> None:
    path = tmp_path / f"curve{suffix}"
    code, out, err = run(
        "train", "--seeds", "0-1", "--episodes", "10", "--plot", str(path), "--json"
    )
    assert (code, err) == (0, "")
    assert json.loads(out)["plot"] == str(path)
    assert [p.name for p in tmp_path.iterdir()] == [path.name]
    assert path.read_bytes().startswith(magic)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ("train", "--export"),
            "--export {file} is a file; give a folder for q.csv, curves.csv and run.json",
        ),
        (("plot", "--out"), "--out {file} is a file; give a folder for the figures"),
        (
            ("experiment", "no-exploration", "--out"),
            "--out {file} is a file; give a folder for the figures",
        ),
        (
            ("sweep", "--out"),
            "--out {file} is a file; give a folder for sweep.csv, sweep.json and sweep.png",
        ),
    ],
)
def test_an_output_folder_that_is_a_file_is_refused(
    run: Run, tmp_path: Path, args: tuple[str, ...], message: str
) -> None:
    file = tmp_path / "x.txt"
    file.write_text("keep me", encoding="utf-8")
    code, out, err = run(*args, str(file))
    assert (code, out) == (2, "")
    assert err == "error: " + message.format(file=file) + "\n"
    assert file.read_text(encoding="utf-8") == "keep me"


def test_an_output_folder_under_a_file_is_refused(run: Run, tmp_path: Path) -> None:
    file = tmp_path / "x.txt"
    file.write_text("", encoding="utf-8")
    code, _, err = run("plot", "--out", str(file / "figures"))
    assert code == 2
    assert err == (
        f"error: --out {file / 'figures'}: {file} is a file, so it cannot hold a folder; "
        "give a folder for the figures\n"
    )


def test_an_old_gymnasium_id_gives_one_line_naming_the_new_one() -> None:
    done = rewardlab("train", "--env", "Taxi-v3")
    assert (done.returncode, done.stdout) == (2, "")
    assert done.stderr == (
        "error: cannot make Gymnasium env 'Taxi-v3': Environment version v3 for `Taxi` is "
        "deprecated. Please use `Taxi-v4` instead.\n"
    )
