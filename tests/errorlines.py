"""The one error line a failed command prints."""

from __future__ import annotations

ERROR_PREFIX = "afterimage-video: error: "


def the_error_line(stderr: str) -> str:
    """The only line of `stderr` that is an error line; fails if there are none or several."""
    (line,) = [line for line in stderr.splitlines() if line.startswith(ERROR_PREFIX)]
    return line
