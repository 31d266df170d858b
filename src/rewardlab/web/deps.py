"""Dependencies the routers share."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Any

from fastapi import Depends, Query, Request

from rewardlab.limits import MAX_PAGE_SIZE, MAX_RECORD_ID, PAGE_SIZE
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


@dataclass(frozen=True)
class Page:
    """Which slice of a list a request asks for."""

    limit: int
    offset: int

    def around(self, count: int, total: int) -> dict[str, Any]:
        """The paging fields of a list answer: where this page is and where the next starts."""
        following = self.offset + count
        return {
            "total": total,
            "limit": self.limit,
            "offset": self.offset,
            "next_offset": following if following < total else None,
        }


def _page(
    limit: Annotated[
        int, Query(ge=1, le=MAX_PAGE_SIZE, description="Records on this page.")
    ] = PAGE_SIZE,
    offset: Annotated[int, Query(ge=0, le=MAX_RECORD_ID, description="Records to skip first.")] = 0,
) -> Page:
    return Page(limit, offset)


PageDep = Annotated[Page, Depends(_page)]
"""``?limit=&offset=`` of a list, bounded by :data:`~rewardlab.limits.MAX_PAGE_SIZE`."""
