"""Every error rewardlab raises on purpose.

One tree, so callers can catch all of the lab's own complaints at once::

    RewardLabError
    ├── LayoutError        a map's text is malformed or breaks a rule
    ├── MapNotFoundError   neither a built-in map nor a readable file
    ├── ConfigError        a hyper-parameter or setting is out of range
    ├── ConvergenceError   a planner ran out of iterations
    ├── RunFileError       a saved run is missing, damaged or not ours
    ├── NameTakenError     a student's name is already someone else's in the class
    └── StoreSchemaError   the lab's database was made by another version

The CLI turns any of these into one line on stderr and exit code 2; the web API turns
them into a 4xx naming the field. Messages say what was wrong, the offending value and
how to fix it.
"""

from __future__ import annotations


class RewardLabError(Exception):
    """Base class of every error the lab raises on purpose."""

    field: str | None = None
    """The input field the error is about, when there is one (used by the web API)."""

    def __init__(self, message: str, *, field: str | None = None) -> None:
        super().__init__(message)
        if field is not None:
            self.field = field


class LayoutError(RewardLabError, ValueError):
    """A map's text is malformed or breaks one of the grid-world rules."""

    field = "rows"


class MapNotFoundError(RewardLabError, LookupError):
    """A map name is neither built in nor a path to a readable file."""

    field = "map"


class ConfigError(RewardLabError, ValueError):
    """A hyper-parameter or environment setting is outside its allowed range."""


class ConvergenceError(RewardLabError, RuntimeError):
    """An iterative planner did not converge within its iteration budget."""


class RunFileError(RewardLabError, OSError):
    """A saved run is missing, damaged, or not a rewardlab run file."""

    field = "path"


class NameTakenError(RewardLabError, ValueError):
    """A name that must be unique (a student's, in a class) is already someone's."""


class StoreSchemaError(RewardLabError, RuntimeError):
    """The database holds the lab's tables in a shape this version does not write."""
