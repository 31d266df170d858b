"""`lab`: start the web lab and open it in the browser."""

from __future__ import annotations

from typing import Annotated

import typer

HostOption = Annotated[str, typer.Option("--host", help="Address to listen on.")]
PortOption = Annotated[int, typer.Option("--port", help="Port to listen on.", min=1, max=65535)]
NoBrowserFlag = Annotated[
    bool, typer.Option("--no-browser", help="Do not open the lab in a web browser.")
]


def lab(
    host: HostOption = "127.0.0.1", port: PortOption = 8000, no_browser: NoBrowserFlag = False
) -> None:
    """Start the web lab (the simulator, designer, trainer, examples and quiz) on HOST:PORT.

    Data (quiz attempts, saved designs) goes to a SQLite file in the lab's data directory;
    set REWARDLAB_DATABASE_URL to any SQLAlchemy URL to keep it elsewhere.
    """
    import threading
    import time
    import webbrowser

    import uvicorn

    from rewardlab.web import Settings, create_app
    from rewardlab.web.security import host_names

    # The lab answers only to its own address's names (no DNS rebinding from other sites).
    settings = Settings(allowed_hosts=host_names(host))
    server = uvicorn.Server(uvicorn.Config(create_app(settings), host=host, port=port))
    shown_host = f"[{host}]" if ":" in host else host
    url = f"http://{'127.0.0.1' if host in ('0.0.0.0', '::') else shown_host}:{port}/"
    typer.echo(f"rewardlab lab: {url}  (data: {settings.database_url}; Ctrl+C stops it)")

    def open_when_ready() -> None:
        # Opening before the socket listens would show the learner a connection error.
        while not server.started:
            if server.should_exit:
                return
            time.sleep(0.05)
        webbrowser.open(url)

    if not no_browser:
        threading.Thread(target=open_when_ready, daemon=True).start()
    server.run()
