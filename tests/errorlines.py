"""The one error line a failed command prints."""

from __future__ import annotations

ERROR_PREFIX = "afterimage-video: error: "


def the_error_line(stderr: str) -> str:
    """The only line of `stderr` that is an error line, which must also be its last (the
    command-line contract); fails if there are none or several, or it is not last."""
    (line,) = [line for line in stderr.splitlines() if line.startswith(ERROR_PREFIX)]
    assert stderr.splitlines()[-1] == line, "the error line is not the last line"
    return line
