"""Register rewardlab's Gymnasium ids without importing Gymnasium.

``import rewardlab`` promises that ``gymnasium.make("rewardlab/GridWorld-v0")`` then
works. Importing Gymnasium (and NumPy with it) to register the ids would cost about a
tenth of a second in every process, ``rewardlab --help`` included, and Gymnasium 1.4 has
no plugin entry points to register through instead (its registry is a plain dict that
only ``gymnasium.register`` calls fill; see ``gymnasium/envs/registration.py``).

So :func:`install` registers the ids at once if Gymnasium is already imported and
otherwise the moment it is: it puts a finder first on :data:`sys.meta_path` that, when
the top-level ``gymnasium`` package is imported, wraps that package's loader so
:func:`register_envs` runs right after the package's own code. The finder then takes
itself off ``sys.meta_path`` and puts the real loader back on the module, so nothing of
it is left once Gymnasium is loaded. This module imports only the standard library.
"""

from __future__ import annotations

import importlib.util
import sys
import warnings
from collections.abc import Sequence
from types import ModuleType
from typing import TYPE_CHECKING, Any, cast

if TYPE_CHECKING:
    from importlib.abc import Loader
    from importlib.machinery import ModuleSpec

ENV_IDS = (
    ("rewardlab/GridWorld-v0", "rewardlab.envs.gym_adapter:GridWorldEnv"),
    ("rewardlab/LineWorld-v0", "rewardlab.envs.gym_adapter:LineWorldEnv"),
)
"""Each Gymnasium id and its entry point (loaded only when the env is made)."""


def register_envs() -> None:
    """Register rewardlab's ids with Gymnasium (imports it; safe to call more than once)."""
    import gymnasium as gym

    for env_id, entry in ENV_IDS:
        if env_id not in gym.registry:
            # The worlds truncate at their own max_steps, so no TimeLimit wrapper is added.
            gym.register(id=env_id, entry_point=entry)


def install() -> None:
    """Register now if Gymnasium is imported, else as soon as it is (see the module doc)."""
    if "gymnasium" in sys.modules:
        register_envs()
    elif not any(isinstance(finder, _RegisterOnImport) for finder in sys.meta_path):
        sys.meta_path.insert(0, _RegisterOnImport())


def _uninstall() -> None:
    sys.meta_path[:] = [f for f in sys.meta_path if not isinstance(f, _RegisterOnImport)]


class _RegisterOnImport:
    """Finds nothing itself: hands out the real spec of ``gymnasium`` with a wrapped loader.

    A meta path finder by protocol (``find_spec``), not by subclassing
    ``importlib.abc.MetaPathFinder``: importing ``importlib.abc`` alone costs ~8 ms.
    """

    def __init__(self) -> None:
        self._searching = False

    def find_spec(
        self,
        fullname: str,
        path: Sequence[str] | None,
        target: ModuleType | None = None,
    ) -> ModuleSpec | None:
        if fullname != "gymnasium" or self._searching:
            return None
        self._searching = True  # the search below comes back through this finder
        try:
            spec = importlib.util.find_spec(fullname)
        finally:
            self._searching = False
        if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
            return spec
        spec.loader = cast("Loader", _RegisteringLoader(spec.loader))
        return spec


class _RegisteringLoader:
    """Gymnasium's own loader, then :func:`register_envs`."""

    def __init__(self, loader: Any) -> None:
        self._loader = loader

    def create_module(self, spec: ModuleSpec) -> ModuleType | None:
        created: ModuleType | None = self._loader.create_module(spec)
        return created

    def exec_module(self, module: ModuleType) -> None:
        try:
            self._loader.exec_module(module)
        finally:
            module.__loader__ = self._loader
            if module.__spec__ is not None:
                module.__spec__.loader = self._loader
        _uninstall()
        try:
            register_envs()
        except Exception as error:  # never break someone's `import gymnasium` over it
            warnings.warn(
                f"rewardlab could not register its Gymnasium ids: {error!r}",
                RuntimeWarning,
                stacklevel=2,
            )

    def __getattr__(self, name: str) -> Any:
        # Anything else asked of the loader while Gymnasium loads (resources, source).
        return getattr(self._loader, name)
