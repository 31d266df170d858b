"""The app factory: ``create_app(settings)`` wires routers, limits, errors and the page."""

from __future__ import annotations

import asyncio
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from importlib.resources import files

from fastapi import FastAPI
from fastapi.responses import HTMLResponse

from rewardlab import __version__
from rewardlab.store import Store
from rewardlab.web import classroom, errors, security
from rewardlab.web.bodysize import BodySizeLimit
from rewardlab.web.pool import TrainingPool
from rewardlab.web.routers import designs, examples, maps, meta, quiz, train
from rewardlab.web.settings import Settings
from rewardlab.web.staticcache import CachedStaticFiles


def create_app(settings: Settings | None = None) -> FastAPI:
    """A new web-lab app with its own store.

    Args:
        settings: database URL and limits; by default read from the environment.
    """
    settings = settings or Settings()
    store = Store(settings.database_url)
    pool = TrainingPool(
        settings.train_workers,
        settings.train_queue,
        settings.train_deadline,
        settings.train_rate_per_minute,
        settings.train_burst,
    )

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        # The kernel compiles (or loads from numba's cache) before the first request.
        await asyncio.to_thread(pool.warm_up)
        yield
        pool.close()
        store.close()

    app = FastAPI(
        title="rewardlab",
        version=__version__,
        summary="A hands-on reinforcement-learning lab: the robot, its rewards and Q-learning.",
        # Any request may be too large or use the wrong method; each operation declares the
        # refusals of its own parameters and body (400, 404, 422) where it is defined.
        responses=errors.refusals(400, 405, 413, 415),
        lifespan=lifespan,
    )
    app.state.store = store
    app.state.pool = pool
    app.state.settings = settings
    errors.install(app)
    for module in (meta, maps, train, quiz, designs, examples):
        app.include_router(module.router)
    classroom.install(app)  # students and the teacher's view (404 outside classroom mode)
    # The page ships inside the package, so it is found wherever the lab is installed. It is
    # mounted under /static rather than at /, where it would answer every wrong-method
    # request to the API as a missing file.
    page = (files("rewardlab.web") / "static" / "index.html").read_text(encoding="utf-8")

    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    async def index() -> str:
        return page

    static = CachedStaticFiles(packages=[("rewardlab.web", "static")])
    app.mount("/static", static, name="static")
    app.add_middleware(security.JsonBodies)  # inside the size limit: sees whole bodies
    app.add_middleware(BodySizeLimit, max_bytes=settings.max_body_bytes)
    security.install(app, settings.allowed_hosts)  # outermost: every answer gets the headers
    return app
