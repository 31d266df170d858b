"""rewardlab inside Jupyter: live widgets (the ``notebook`` extra: anywidget, JupyterLab).

``Simulator(world)`` drives the robot with buttons and arrow keys; ``Trainer(world,
**settings)`` trains in the kernel and redraws as it learns. Both draw with the web page's
own JavaScript views (:mod:`rewardlab.notebook.bundle`). Worlds, plans and training results
need no widget to draw themselves: they have ``_repr_html_``.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from rewardlab.notebook.simulator import Simulator
    from rewardlab.notebook.trainer import Trainer

__all__ = ["Simulator", "Trainer"]

_HOMES = {"Simulator": "rewardlab.notebook.simulator", "Trainer": "rewardlab.notebook.trainer"}


def __getattr__(name: str) -> Any:
    if name in _HOMES:
        try:
            module = importlib.import_module(_HOMES[name])
        except ModuleNotFoundError as error:
            raise ModuleNotFoundError(
                f"rewardlab's widgets need {error.name}: pip install 'rewardlab[notebook]'"
            ) from error
        value = getattr(module, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'rewardlab.notebook' has no attribute {name!r}")
