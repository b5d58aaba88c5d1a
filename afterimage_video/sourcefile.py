"""Reading a user's files: shapes with a size limit, so a huge file is refused before it is
read; TOML documents (presets, rule sets) with errors naming the file."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from .errors import AfterimageError, ShapeError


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


def read_toml(path: Path, what: str, error: type[AfterimageError]) -> dict[str, Any]:
    """A TOML document; `error` raised with a message naming the file if it cannot be read."""
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        message = f"{path}: cannot read {what}: no such file"
    except IsADirectoryError:
        message = f"{path}: cannot read {what}: is a folder"
    except OSError as problem:
        message = f"{path}: cannot read {what}: {problem.strerror}"
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as problem:
        message = f"{path}: not a valid TOML file: {problem}"
    raise error(message)
