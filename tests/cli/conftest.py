"""Helpers for driving the ``rewardlab`` command: in-process, and in a pseudo-terminal."""

from __future__ import annotations

import contextlib
import os
import re
import sys
import time
from collections.abc import Callable, Iterator

import pexpect
import pytest

from rewardlab.cli import main

ANSI = re.compile(r"\x1b\[[0-9;?]*[ -/]*[@-~]|\x1b[()][0-9A-Za-z]|\x1b[=>78]|\r")
"""Escape sequences rich sends (colours, cursor moves, hiding the cursor) and carriage returns."""

Run = Callable[..., tuple[int, str, str]]


@pytest.fixture
def run(capsys: pytest.CaptureFixture[str]) -> Run:
    """Run ``rewardlab ARGS`` in this process; return (exit code, stdout, stderr)."""

    def invoke(*args: str) -> tuple[int, str, str]:
        code = 0
        try:
            main(list(args))
        except SystemExit as stop:
            code = int(stop.code or 0)
        out, err = capsys.readouterr()
        return code, out, err

    return invoke


class Terminal:
    """``rewardlab`` in a pseudo-terminal, with what it has drawn as plain text."""

    def __init__(self, *args: str) -> None:
        env = {**os.environ, "TERM": "xterm-256color", "COLUMNS": "110", "LINES": "50"}
        self.child = pexpect.spawn(
            sys.executable,
            ["-c", "from rewardlab.cli import main; main()", *args],
            env=env,
            encoding="utf-8",
            dimensions=(50, 110),
            timeout=20,
        )
        self.raw = ""
        self.text = ""
        """What was drawn, escape sequences removed (over all of it: one may span two reads)."""

    def _read(self) -> None:
        with contextlib.suppress(pexpect.TIMEOUT):
            self.raw += self.child.read_nonblocking(65536, timeout=0.1)
            self._strip()

    def wait_for(self, needle: str, *, after: int = 0, timeout: float = 20.0) -> int:
        """Wait until ``needle`` is on screen past offset ``after``; return where it ends."""
        deadline = time.monotonic() + timeout
        while needle not in self.text[after:]:
            if time.monotonic() > deadline or (not self.child.isalive() and not self._pending()):
                raise AssertionError(f"{needle!r} never appeared; the screen showed:\n{self.text}")
            self._read()
        return self.text.index(needle, after) + len(needle)

    def _strip(self) -> None:
        # Hold back an escape sequence cut off by the read, so offsets into text never shift.
        cut = self.raw.rfind("\x1b")
        if cut < 0 or ANSI.match(self.raw, cut):
            cut = len(self.raw)
        self.text = ANSI.sub("", self.raw[:cut])

    def _pending(self) -> bool:
        before = len(self.text)
        self._read()
        return len(self.text) > before

    def send(self, keys: str) -> None:
        self.child.send(keys)

    def finish(self) -> int:
        """Wait for the program to end; return its exit status."""
        self.child.expect(pexpect.EOF)
        self.raw += self.child.before or ""
        self._strip()
        self.child.close()
        return int(self.child.exitstatus if self.child.exitstatus is not None else -1)


@pytest.fixture
def terminal() -> Iterator[Callable[..., Terminal]]:
    started: list[Terminal] = []

    def spawn(*args: str) -> Terminal:
        started.append(Terminal(*args))
        return started[-1]

    yield spawn
    for term in started:
        if term.child.isalive():
            term.child.terminate(force=True)
