"""`classroom`: one lab server for a whole class, with a teacher's view."""

from __future__ import annotations

from typing import Annotated

import typer

HostOption = Annotated[
    str,
    typer.Option(
        "--host",
        help="Address to listen on: 0.0.0.0 to let the class's computers reach it "
        "(by default only this computer can).",
    ),
]
PortOption = Annotated[int, typer.Option("--port", help="Port to listen on.", min=1, max=65535)]
WorkersOption = Annotated[
    int,
    typer.Option(
        "--workers",
        help="Server processes sharing one store (one per CPU core is plenty).",
        min=1,
        max=64,
    ),
]
NameOption = Annotated[
    list[str] | None,
    typer.Option(
        "--name",
        help="Another host name students use to reach this computer (repeatable), "
        "e.g. lab.school.example.",
    ),
]
MapOption = Annotated[
    str, typer.Option("--map", help="The built-in map of the mini project (Robot Path Learner).")
]


def lan_addresses() -> list[str]:
    """This computer's IPv4 addresses other than loopback, from its own name (no traffic)."""
    import socket

    try:
        found = socket.getaddrinfo(socket.gethostname(), None, socket.AF_INET)
    except OSError:
        return []
    addresses = {str(entry[4][0]) for entry in found}
    return sorted(a for a in addresses if not a.startswith("127."))


def classroom(
    host: HostOption = "127.0.0.1",
    port: PortOption = 8000,
    workers: WorkersOption = 1,
    name: NameOption = None,
    map_name: MapOption = "classroom",
) -> None:
    """Serve the lab to a whole class: students join with a name; the teacher watches.

    Prints the students' address and a teacher's address with a fresh random token (or
    $REWARDLAB_TEACHER_TOKEN). Quiz attempts, designs and robots go to the lab's SQLite file
    (WAL mode) or to $REWARDLAB_DATABASE_URL (PostgreSQL for many workers).
    """
    import os
    import secrets
    import socket

    import uvicorn

    from rewardlab.envs.maps import map_names
    from rewardlab.errors import ConfigError
    from rewardlab.store import Store, default_database_url
    from rewardlab.web import classroom as room
    from rewardlab.web.security import host_names

    if map_name not in map_names():
        raise ConfigError(
            f"no built-in map named {map_name!r}; choose one of {', '.join(map_names())}",
            field="map",
        )
    token = os.environ.get(room.TOKEN_VARIABLE) or secrets.token_urlsafe(18)
    everywhere = host in ("0.0.0.0", "::")
    lan = lan_addresses() if everywhere else []
    extra = [*lan, *(name or [])]
    if everywhere:
        extra.append(socket.gethostname())
    database = default_database_url()
    # Every worker reads these: one secret signs all cookies, one list of host names.
    os.environ.update(
        {
            room.CLASSROOM_VARIABLE: "1",
            room.TOKEN_VARIABLE: token,
            room.SECRET_VARIABLE: room.session_secret(),
            room.HOSTS_VARIABLE: ",".join(host_names(host, extra)),
            room.MAP_VARIABLE: map_name,
            # The cores shared out: N workers each with every core's threads would be N×.
            room.TRAIN_WORKERS_VARIABLE: str(max(1, (os.cpu_count() or 1) // workers)),
        }
    )
    Store(database).close()  # create or upgrade the database once, before any worker starts
    shown = name[0] if name else lan[0] if lan else "127.0.0.1" if everywhere else host
    shown = f"[{shown}]" if ":" in shown else shown
    base = f"http://{shown}:{port}"
    typer.echo(f"rewardlab classroom: {workers} worker(s) on {host}:{port}; data: {database}")
    typer.echo(f"  Students open:  {base}/")
    typer.echo(f"  Teacher opens:  {base}/teacher#token={token}   (keep this one private)")
    if not everywhere and host.startswith("127."):
        typer.echo("  Only this computer can reach it; add --host 0.0.0.0 for the class's.")
    typer.echo("  Ctrl+C stops it.")
    uvicorn.run(
        "rewardlab.web.app:app_from_environment",
        factory=True,
        host=host,
        port=port,
        workers=workers,
        log_level="warning",
    )
