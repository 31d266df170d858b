"""`play`: drive the robot yourself from the terminal (the chapter's simulator, 8.9).

Keys are read one at a time in cbreak mode (no Enter needed, no mouse): the arrow keys or
w/a/s/d move, ``r`` starts a new episode, ``q`` quits. Each step goes through the world's
Gymnasium adapter, so the rewards and the messages ("hit the wall: -5") are the world's
own; this module only keeps score and draws. When stdin is not a terminal the same keys
are read from it as plain text, so ``printf 'ddq' | rewardlab play`` works in a script.
"""

from __future__ import annotations

import contextlib
import os
import select
import sys
from collections.abc import Iterator
from typing import Annotated, Any

import typer

from rewardlab.cli._common import JsonFlag, MapOption, SeedOption, print_json

MOVE_KEYS = {
    "\x1b[A": "up",
    "\x1bOA": "up",
    "w": "up",
    "\x1b[C": "right",
    "\x1bOC": "right",
    "d": "right",
    "\x1b[B": "down",
    "\x1bOB": "down",
    "s": "down",
    "\x1b[D": "left",
    "\x1bOD": "left",
    "a": "left",
}
"""Arrow keys send ``ESC [ A``…, or ``ESC O A``… in a terminal's application mode."""
COMMAND_KEYS = {"r": "reset", "q": "quit", "\x04": "quit"}
"""``\\x04`` is Ctrl-D, which cbreak mode delivers as a character (Ctrl-C stays a signal)."""
BARS_SHOWN = 12
"""How many of the latest steps the reward graph shows, so the screen never scrolls."""


def parse_keys(buffer: str) -> tuple[list[str], str]:
    """Split typed text into key names; return them and an unfinished escape sequence.

    Unknown keys are skipped. An escape sequence cut off at the end of ``buffer`` is
    returned as the remainder, to be completed by the next read.
    """
    keys: list[str] = []
    i = 0
    while i < len(buffer):
        char = buffer[i]
        if char == "\x1b":
            sequence = buffer[i : i + 3]
            if len(sequence) < 3 and sequence in ("\x1b", "\x1b[", "\x1bO"):
                return keys, sequence
            if sequence in MOVE_KEYS:
                keys.append(MOVE_KEYS[sequence])
                i += 3
                continue
            i += 1
            continue
        lowered = char.lower()
        if lowered in MOVE_KEYS:
            keys.append(MOVE_KEYS[lowered])
        elif lowered in COMMAND_KEYS:
            keys.append(COMMAND_KEYS[lowered])
        i += 1
    return keys, ""


class PlaySession:
    """The game between key presses (:class:`~rewardlab.envs.drive.Drive`), drawn with rich."""

    def __init__(self, world: Any, *, seed: int) -> None:
        from rewardlab.envs.drive import Drive

        self.world = world
        self.drive = Drive(
            world,
            seed=seed,
            again="Press r to play again.",
            over="The episode is over: press r to play again, q to quit.",
        )

    @property
    def episode(self) -> Any:
        return self.drive.episode

    @property
    def message(self) -> str:
        return self.drive.message

    def press(self, key: str) -> None:
        """Apply one key name (``up``/``right``/``down``/``left``/``reset``)."""
        if key == "reset":
            self.drive.reset()
        else:
            self.drive.move(key)

    def to_dict(self) -> dict[str, Any]:
        return self.drive.to_dict()

    def screen(self) -> Any:
        """The whole picture as one rich renderable."""
        from rich.console import Group
        from rich.panel import Panel
        from rich.text import Text

        from rewardlab.envs.render import LEGEND

        episode = self.episode
        status = Text()
        status.append(f"Current Reward: {self.drive.current_reward:g}    ")
        status.append(f"Total Reward: {episode.total:g}    ")
        status.append(f"Steps: {len(episode.moves)}")
        parts: list[Any] = [
            Text(self.world.render(self.drive.state).rstrip("\n")),
            Text(LEGEND, style="dim"),
            status,
            Text(f"Message: {self.message}"),
            Panel(self._bars(), title="Reward graph (one bar per action)", expand=False),
            Text("arrows or w/a/s/d move · r reset · q quit", style="dim"),
        ]
        return Panel(Group(*parts), title=f"rewardlab play — {self.world.name}", expand=False)

    def _bars(self) -> Any:
        from rich.table import Table

        table = Table.grid(padding=(0, 1))
        for justify in ("right", "left", "right", "left"):
            table.add_column(justify=justify)
        episode = self.episode
        if not episode.rewards:
            table.add_row("", "no moves yet", "", "")
            return table
        # One scale for the whole world, so a -1 bar stays short next to the goal's +10.
        scale = float(abs(self.drive.env.mdp.reward).max()) or 1.0
        first = max(0, len(episode.rewards) - BARS_SHOWN)
        for number in range(first, len(episode.rewards)):
            reward = episode.rewards[number]
            width = max(1, round(20 * abs(reward) / scale))
            colour = "green" if reward > 0 else "red" if reward < 0 else "white"
            table.add_row(
                str(number + 1),
                episode.moves[number],
                f"{reward:+g}",
                f"[{colour}]{'█' * width}[/]",
            )
        return table


@contextlib.contextmanager
def _keys_from(stream: Any) -> Iterator[Iterator[str]]:
    """Key names typed on ``stream``: raw single keys on a terminal, plain text otherwise."""
    fd = stream.fileno()
    if not os.isatty(fd):
        yield _key_stream(fd)
        return
    import termios
    import tty

    saved = termios.tcgetattr(fd)
    try:
        # cbreak, not raw: output keeps its newline handling, so rich draws normally.
        tty.setcbreak(fd)
        yield _key_stream(fd)
    finally:
        termios.tcsetattr(fd, termios.TCSADRAIN, saved)


def _key_stream(fd: int) -> Iterator[str]:
    pending = ""
    while True:
        chunk = os.read(fd, 64)
        if not chunk:
            return
        keys, pending = parse_keys(pending + chunk.decode("utf-8", errors="ignore"))
        if pending and not select.select([fd], [], [], 0.05)[0]:
            # A lone Escape with nothing after it is the Esc key, not the start of an arrow.
            pending = ""
        yield from keys


def play(
    map_name: MapOption = "chapter",
    slip: Annotated[
        float | None, typer.Option("--slip", help="Chance a move goes sideways, in [0, 1).")
    ] = None,
    seed: SeedOption = 0,
    as_json: JsonFlag = False,
) -> None:
    """Drive the robot with the arrow keys (or w/a/s/d): r resets, q quits."""
    from rich.console import Console
    from rich.live import Live

    from rewardlab.envs.maps import load_map

    world = load_map(map_name).with_rules(slip=slip)
    session = PlaySession(world, seed=seed)
    # With --json the game is drawn on stderr so stdout holds only the JSON summary.
    screen = Console(file=sys.stderr if as_json else sys.stdout, highlight=False)
    with (
        _keys_from(sys.stdin) as keys,
        Live(session.screen(), console=screen, auto_refresh=False, transient=False) as live,
    ):
        for key in keys:
            if key == "quit":
                break
            session.press(key)
            live.update(session.screen(), refresh=True)
    if as_json:
        print_json(session.to_dict())
