"""The settings the studio opens with: a preset's keys, every one, its files copied in.

`studio PRESET` opens a preset file (or a packaged preset by name); the page can open a
preset's TOML too, whose files it names must then be ones the studio stored (a preset
it exported names them so). The settings are checked by the preset reader before the
page gets them, so that a preset the studio cannot render is refused with its message.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from afterimage_video.api.document import DEFAULT_TITLE
from afterimage_video.errors import InputError
from afterimage_video.studio.workspace import Workspace, adopted

STARTING = {"title": DEFAULT_TITLE, "targets": [{"text": "hello"}], "rules": "f6", "seed": 1}


def checked(settings: Mapping[str, Any], space: Workspace) -> dict[str, Any]:
    """The settings, read as the studio reads them (unknown keys, bad values refused)."""
    from afterimage_video.studio.live import Live

    return Live(space).sequence(settings).settings


def settings_of_file(name: str, space: Workspace, allow_outside: bool = False) -> dict[str, Any]:
    """A preset file (or a packaged preset's name) as the studio's settings."""
    from afterimage_video.sequences.catalogue import find_preset, read_document
    from afterimage_video.sequences.presets import load_preset

    path = find_preset(name)
    load_preset(path, allow_outside)  # every check render makes, naming the file
    document = read_document(path)
    return checked(adopted(document, path.parent, space), space)


def settings_of_text(text: str, space: Workspace) -> dict[str, Any]:
    """A preset's TOML sent by the page (its files named as the studio stored them)."""
    import tomllib

    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        message = f"the preset is not a valid TOML file: {error}"
        raise InputError(message) from None
    except RecursionError:
        raise InputError("the preset nests arrays or tables too deep") from None
    return checked(document, space)
