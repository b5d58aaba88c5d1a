"""Which encoders the bundled ffmpeg has: its builds differ by platform.

A render that needs an encoder this ffmpeg lacks is refused before any work,
naming the encoder, rather than failing after the images are drawn.
"""

from __future__ import annotations

import functools
import importlib.util
import os
import subprocess
from fractions import Fraction
from pathlib import Path

from afterimage_video.errors import OutputError
from afterimage_video.output.timing.framerate import fps_text


def ffmpeg_exe() -> str:
    """The ffmpeg to run: the one IMAGEIO_FFMPEG_EXE names, else the one imageio-ffmpeg ships.

    imageio-ffmpeg's own lookup runs that binary once (``-version``) to see that it
    works: a process of its own on every render. The shipped binary is taken from
    imageio-ffmpeg's folder without running it (or importing imageio-ffmpeg, which
    brings in logging); a broken one fails the first real run with an error naming
    it. Where the folder holds no single binary, imageio-ffmpeg looks (conda's,
    the system's).
    """
    named = os.environ.get("IMAGEIO_FFMPEG_EXE")
    if named:
        return named
    shipped = _shipped_ffmpeg()
    if shipped is not None:
        return str(shipped)
    import imageio_ffmpeg

    return str(imageio_ffmpeg.get_ffmpeg_exe())


def quiet_ffmpeg() -> list[str]:
    """The start of every ffmpeg run here: the binary, no banner, its errors alone."""
    return [ffmpeg_exe(), "-hide_banner", "-loglevel", "error"]


def raw_frames(pix_fmt: str, width: int, height: int, fps: Fraction) -> list[str]:
    """The options that describe the next input as raw frames of `pix_fmt`, `fps` a second."""
    return ["-f", "rawvideo", "-pix_fmt", pix_fmt, "-s", f"{width}x{height}", "-r", fps_text(fps)]


@functools.cache
def _shipped_ffmpeg() -> Path | None:
    spec = importlib.util.find_spec("imageio_ffmpeg")
    folders = spec.submodule_search_locations if spec is not None else None
    if not folders:
        return None
    binaries = [
        path
        for folder in folders
        for path in (Path(folder) / "binaries").glob("ffmpeg*")
        if path.is_file() and os.access(path, os.X_OK)
    ]
    return binaries[0] if len(binaries) == 1 else None


@functools.cache
def available_encoders(executable: str) -> frozenset[str]:
    """The encoder names `ffmpeg -encoders` lists (asked once per run and executable)."""
    try:
        result = subprocess.run(
            [executable, "-hide_banner", "-encoders"], capture_output=True, check=False
        )
    except OSError as error:
        message = f"cannot run ffmpeg ({executable}): {error.strerror}"
        raise OutputError(message) from None
    if result.returncode != 0:
        from afterimage_video.output.ffmpeg.piping import ffmpeg_failure

        command = [executable, "-hide_banner", "-encoders"]
        raise ffmpeg_failure(command, result.returncode, result.stderr, "listing its encoders")
    names = set()
    for line in result.stdout.decode(errors="replace").splitlines():
        fields = line.split()
        # An encoder's line: six capability letters, then its name.
        if len(fields) >= 2 and len(fields[0]) == 6 and fields[0][0] in "VAS":
            names.add(fields[1])
    return frozenset(names)


def require_encoder(encoder: str, what: str) -> None:
    """Refuse `what` (e.g. 'the prores profile') if this ffmpeg has no `encoder`."""
    executable = ffmpeg_exe()
    if encoder not in available_encoders(executable):
        message = (
            f"{what} needs ffmpeg's {encoder} encoder, which the ffmpeg in use"
            f" ({executable}) does not have; use another profile or an ffmpeg build with"
            f" {encoder} (IMAGEIO_FFMPEG_EXE names one)"
        )
        raise OutputError(message)
