"""The app factory: ``create_app(settings)`` wires routers, limits, errors and the page."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from importlib.resources import files

import swagger_ui_bundle
from fastapi import FastAPI
from fastapi.responses import HTMLResponse
from fastapi.staticfiles import StaticFiles

from rewardlab import __version__
from rewardlab.store import Store
from rewardlab.web import errors
from rewardlab.web.bodysize import BodySizeLimit
from rewardlab.web.routers import designs, examples, maps, meta, quiz, train
from rewardlab.web.settings import Settings


def create_app(settings: Settings | None = None) -> FastAPI:
    """A new web-lab app with its own store.

    Args:
        settings: database URL and limits; by default read from the environment.
    """
    settings = settings or Settings()
    store = Store(settings.database_url)

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        yield
        store.close()

    app = FastAPI(
        title="rewardlab",
        version=__version__,
        summary="A hands-on reinforcement-learning lab: the robot, its rewards and Q-learning.",
        # Any request may be too large or use the wrong method; each operation declares the
        # refusals of its own parameters and body (400, 404, 422) where it is defined.
        responses=errors.refusals(405, 413),
        lifespan=lifespan,
        # FastAPI's own /docs and /redoc load their scripts from a CDN, blank in a classroom
        # with no internet: /docs is served from an installed package below, and ReDoc,
        # which no package here ships, is left out.
        docs_url=None,
        redoc_url=None,
    )
    app.state.store = store
    app.state.settings = settings
    errors.install(app)
    for module in (meta, maps, train, quiz, designs, examples):
        app.include_router(module.router)
    # The page ships inside the package, so it is found wherever the lab is installed. It is
    # mounted under /static rather than at /, where it would answer every wrong-method
    # request to the API as a missing file.
    static = files("rewardlab.web") / "static"
    page = (static / "index.html").read_text(encoding="utf-8")
    docs = (static / "docs.html").read_text(encoding="utf-8")

    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    def index() -> str:
        return page

    @app.get("/docs", response_class=HTMLResponse, include_in_schema=False)
    def api_docs() -> str:
        """Swagger UI on this app's OpenAPI schema."""
        return docs

    app.mount(
        "/docs/assets",
        StaticFiles(directory=str(swagger_ui_bundle.swagger_ui_path)),
        name="docs-assets",
    )
    app.mount("/static", StaticFiles(packages=[("rewardlab.web", "static")]), name="static")
    app.add_middleware(BodySizeLimit, max_bytes=settings.max_body_bytes)
    return app
