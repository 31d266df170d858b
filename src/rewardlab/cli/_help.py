"""The one change rewardlab makes to Typer's help: a flag shows no type.

Typer 0.29's rich help prints a type column for every option, flags included
(``--json <bool>``, ``--help <bool>``), although a flag takes no value. The column shows an
option's ``metavar`` when it has one, so :class:`LabCommand` and :class:`LabGroup` give
every flag (and every counting option) an empty metavar: once for the options a command
declares, and once for the ``--help`` option click creates on demand. Options that take a
value keep their type (``--seeds <int>``). ``rewardlab.cli`` builds the app and every
command with these classes; a test checks each command's help.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from typer.core import TyperCommand, TyperGroup, TyperOption


def _no_metavar_for_flags(params: Iterable[object]) -> None:
    for param in params:
        if not isinstance(param, TyperOption):
            continue
        if (param.is_flag or param.count) and param.metavar is None:
            param.metavar = ""


class _FlagsShowNoType:
    """Mixed into a click command: its flags and its ``--help`` get an empty metavar."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        _no_metavar_for_flags(getattr(self, "params", ()))

    def get_help_option(self, ctx: Any) -> Any:  # ctx: click's Context
        option = super().get_help_option(ctx)  # type: ignore[misc]
        _no_metavar_for_flags([option])
        return option


class LabCommand(_FlagsShowNoType, TyperCommand):
    """A Typer command whose help shows no type after a flag."""


class LabGroup(_FlagsShowNoType, TyperGroup):
    """The ``rewardlab`` group, whose own ``--help`` shows no type either."""
