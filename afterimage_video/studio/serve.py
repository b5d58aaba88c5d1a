"""Serving the studio: uvicorn on one address, the line that says where, the browser opened,
and a quiet end on Ctrl-C once every export under way is written."""

from __future__ import annotations

import logging
import socket
import webbrowser
from collections.abc import Callable
from dataclasses import dataclass

from afterimage_video.studio.guard import Guard, new_token
from afterimage_video.studio.server import StudioConfig, studio_app

LOOPBACK = "127.0.0.1"


@dataclass(frozen=True)
class Address:
    host: str
    port: int
    token: str

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"http://{host}:{self.port}/?token={self.token}"


def bound_socket(host: str, port: int) -> socket.socket:
    """A listening socket on host:port (port 0: a free one, chosen by the system)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind((host, port))
    sock.listen(64)
    return sock


def serve(
    config: StudioConfig,
    sock: socket.socket,
    tell: Callable[[str], None],
    open_browser: bool,
) -> None:
    """Serve until Ctrl-C (which reaches the caller as KeyboardInterrupt, after the server
    has stopped and the exports under way are written)."""
    import uvicorn

    for name in ("uvicorn", "uvicorn.error", "uvicorn.access"):
        logging.getLogger(name).setLevel(logging.WARNING)
    app = studio_app(config)
    server = uvicorn.Server(
        uvicorn.Config(
            app,
            log_config=None,
            access_log=False,
            log_level="warning",
            timeout_graceful_shutdown=1,
            lifespan="off",
        )
    )
    host, port = sock.getsockname()[:2]
    address = Address(host, port, config.guard.token)
    tell(f"studio at {address.url}")
    if open_browser:
        webbrowser.open(address.url)
    try:
        server.run(sockets=[sock])
    finally:
        app.state.studio.exports.wait()


def guard_for(host: str, port: int) -> Guard:
    return Guard.serving(host, port, new_token())
