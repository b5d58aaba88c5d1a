"""Reading a user's shape file with a size limit, so a huge file is refused before it is read."""

from __future__ import annotations

from pathlib import Path

from .errors import ShapeError


def read_limited(path: Path, limit: int, what: str) -> bytes:
    """The file's bytes; an error naming the file if it is missing, unreadable or over `limit`."""
    try:
        with path.open("rb") as handle:
            data = handle.read(limit + 1)
    except FileNotFoundError:
        message = f"{path}: {what} file not found"
        raise ShapeError(message) from None
    except IsADirectoryError:
        message = f"{path}: is a folder; give the {what} file itself"
        raise ShapeError(message) from None
    except OSError as error:
        message = f"{path}: cannot read the {what} file: {error.strerror}"
        raise ShapeError(message) from None
    if len(data) > limit:
        message = f"{path}: larger than {limit:,} bytes, the limit for {what} files"
        raise ShapeError(message)
    return data
