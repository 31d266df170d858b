"""Dependencies the routers share."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Request

from rewardlab.store import Store
from rewardlab.web.pool import TrainingPool


def _store(request: Request) -> Store:
    store: Store = request.app.state.store
    return store


StoreDep = Annotated[Store, Depends(_store)]


def _pool(request: Request) -> TrainingPool:
    pool: TrainingPool = request.app.state.pool
    return pool


PoolDep = Annotated[TrainingPool, Depends(_pool)]
"""The app's training pool (:mod:`rewardlab.web.pool`)."""
