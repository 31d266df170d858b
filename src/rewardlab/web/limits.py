"""The web lab's old names for the designed-grid sides, until ``web/worlds.py`` reads
:mod:`rewardlab.limits` itself (it is being switched in another branch; delete this module
when both are merged). Every other limit lives in :mod:`rewardlab.limits`."""

from __future__ import annotations

from rewardlab.limits import WEB_MAX_SIDE as MAX_SIDE
from rewardlab.limits import WEB_MIN_SIDE as MIN_SIDE

__all__ = ["MAX_SIDE", "MIN_SIDE"]
