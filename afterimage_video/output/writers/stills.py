"""PNG stills, 8-bit RGB, as writers for :func:`afterimage_video.output.export.atomic.write_all`."""

from __future__ import annotations

import contextlib
import io
import re
from collections.abc import Callable, Collection, Mapping
from pathlib import Path

from PIL import Image

from afterimage_video.arrays import RGB


def png_bytes(image: RGB) -> bytes:
    """The PNG of an image. Pillow writes no timestamps into PNGs, so the same pixels give
    the same bytes, and no gamma or colour profile, so a browser takes them as sRGB."""
    buffer = io.BytesIO()
    Image.fromarray(image, mode="RGB").save(buffer, format="PNG")
    return buffer.getvalue()


def png_writer(image: RGB) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        path.write_bytes(png_bytes(image))

    return write


def still_writers(directory: Path, stills: Mapping[str, RGB]) -> dict[Path, Callable[[Path], None]]:
    return {directory / name: png_writer(image) for name, image in stills.items()}


# The names `still_writers` gives a sequence's numbered stills; bias.png is always written.
NUMBERED_STILL = re.compile(r"(?:trigger|target)-[1-9][0-9]*\.png")


def remove_stale_stills(directory: Path, written: Collection[Path]) -> str | None:
    """Remove the numbered stills an earlier render left in `directory` that this one did not
    write (its trigger-3.png after a render of two triggers), so that the folder shows one
    render; only those names, nothing else. A note naming them, or None."""
    try:
        names = sorted(path.name for path in directory.iterdir())
    except OSError:
        return None
    ours = {path.name for path in written if path.parent == directory}
    removed = []
    for name in names:
        if NUMBERED_STILL.fullmatch(name) and name not in ours:
            with contextlib.suppress(FileNotFoundError):
                (directory / name).unlink()
                removed.append(name)
    if not removed:
        return None
    return f"{directory}: removed {', '.join(removed)}, left by an earlier render"
