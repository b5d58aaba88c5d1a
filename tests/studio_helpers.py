"""A studio started as a user starts it (`afterimage-video studio`, a free port on 127.0.0.1),
asked as its page asks, and stopped as a user stops it (Ctrl-C)."""

from __future__ import annotations

import http.client
import os
import re
import signal
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

LINE = re.compile(r"afterimage-video: studio at (http://127\.0\.0\.1:(\d+)/\?token=([\w-]+))")

START_SECONDS = 60


@dataclass
class Studio:
    """A running studio: its address, token, folder and process."""

    url: str
    port: int
    token: str
    out: Path
    process: subprocess.Popen[str]

    def request(
        self,
        method: str,
        path: str,
        body: bytes | None = None,
        headers: dict[str, str] | None = None,
    ) -> tuple[int, bytes]:
        """One request to the studio (127.0.0.1 only), with exactly these headers."""
        connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=60)
        try:
            connection.putrequest(method, path, skip_host=True, skip_accept_encoding=True)
            for name, value in (headers or {}).items():
                connection.putheader(name, value)
            connection.putheader("Content-Length", str(len(body or b"")))
            connection.endheaders(body)
            response = connection.getresponse()
            return response.status, response.read()
        finally:
            connection.close()

    def own_headers(self) -> dict[str, str]:
        """What the studio's own page sends: its Host, Origin and token cookie."""
        return {
            "Host": f"127.0.0.1:{self.port}",
            "Origin": f"http://127.0.0.1:{self.port}",
            "Cookie": f"afterimage-studio-token={self.token}",
            "Content-Type": "application/json",
        }


def start_studio(out: Path, *arguments: str) -> Studio:
    command = [
        sys.executable,
        "-m",
        "afterimage_video",
        "studio",
        "--no-browser",
        "--out",
        str(out),
    ]
    process = subprocess.Popen(
        [*command, *arguments],
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        text=True,
        env={**os.environ, "BROWSER": "true"},
    )
    assert process.stderr is not None
    line = process.stderr.readline()  # the one line it prints, once it listens
    found = LINE.fullmatch(line.strip())
    if found is None:
        process.kill()
        pytest.fail(f"the studio printed {line!r}, not its address; then {process.stderr.read()}")
    return Studio(found.group(1), int(found.group(2)), found.group(3), out, process)


def stop_studio(studio: Studio) -> tuple[int, str]:
    """Ctrl-C, as a user stops it: its status and what it printed after its address."""
    studio.process.send_signal(signal.SIGINT)
    _, rest = studio.process.communicate(timeout=START_SECONDS)
    return studio.process.returncode, rest


READY = "window.afterimageStudio && ['ready', 'error'].includes(afterimageStudio.state)"
