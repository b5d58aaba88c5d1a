"""Animated GIF through Pillow: one frame per segment, exact colours, durations in 10 ms steps.

Each frame is handed to Pillow already in palette mode, with a palette made of
exactly the colours the image holds (its greys, the crosshair's black and
green), so nothing is quantised or dithered and decoded pixels equal the
stills. GIF stores frame delays in 10 ms steps; a segment whose duration is not
a whole number of them is rounded to the nearest step and a note says so.
Two segments in a row that show the very same picture (two targets that
happen to give one trigger image) become one frame of their summed duration,
as Pillow stores them; the manifest still lists both segments.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

from .errors import InputError, OutputError
from .timeline import Timeline

RGB = np.ndarray[Any, np.dtype[np.uint8]]

MAX_COLOURS = 256
MAX_CENTISECONDS = 0xFFFF  # a 16-bit field


@dataclass(frozen=True)
class GifFrame:
    image: str
    centiseconds: int


@dataclass(frozen=True)
class GifPlan:
    frames: tuple[GifFrame, ...]
    loop: int  # plays: 0 forever, N the whole sequence N times
    notes: tuple[str, ...]


def check_loop(loop: int) -> None:
    if isinstance(loop, bool) or not isinstance(loop, int) or loop < 0:
        message = f"loop {loop!r} must be 0 (forever) or the number of times to play"
        raise InputError(message)


def gif_plan(timeline: Timeline, loop: int = 0) -> GifPlan:
    """Frame delays in centiseconds, rounded half up, with a note for each rounding."""
    check_loop(loop)
    frames = []
    notes = []
    for segment in timeline.segments:
        exact = Fraction(segment.frame_count * 100, timeline.fps)
        centiseconds = int(exact + Fraction(1, 2))
        if centiseconds > MAX_CENTISECONDS:
            message = (
                f"{segment.image}: {float(exact) / 100:g} s is longer than a GIF frame can"
                f" last ({MAX_CENTISECONDS / 100:g} s); use MP4 or a shorter duration"
            )
            raise InputError(message)
        centiseconds = max(1, centiseconds)
        if exact != centiseconds:
            notes.append(
                f"{segment.image}: {float(exact) * 10:g} ms shown for {centiseconds * 10} ms;"
                " GIF stores durations in 10 ms steps"
            )
        frames.append(GifFrame(segment.image, centiseconds))
    return GifPlan(tuple(frames), loop, tuple(notes))


def palette_image(image: RGB) -> Image.Image:
    """A palette-mode image whose palette is exactly the image's colours."""
    packed = (
        (image[..., 0].astype(np.uint32) << 16)
        | (image[..., 1].astype(np.uint32) << 8)
        | image[..., 2].astype(np.uint32)
    )
    colours, indices = np.unique(packed, return_inverse=True)
    if len(colours) > MAX_COLOURS:
        message = (
            f"the image holds {len(colours)} colours, more than a GIF frame's {MAX_COLOURS};"
            " write MP4 instead, or use fewer blur levels"
        )
        raise OutputError(message)
    palette = np.stack([(colours >> 16) & 255, (colours >> 8) & 255, colours & 255], axis=1)
    size = (image.shape[1], image.shape[0])
    result = Image.frombytes("P", size, indices.astype(np.uint8).tobytes())
    result.putpalette(palette.astype(np.uint8).tobytes())
    return result


def write_gif(path: Path, images: Mapping[str, RGB], plan: GifPlan) -> None:
    frames = {name: palette_image(images[name]) for name in {f.image for f in plan.frames}}
    pictures = [frames[frame.image] for frame in plan.frames]
    options: dict[str, Any] = {
        "format": "GIF",
        "save_all": True,
        "append_images": pictures[1:],
        "duration": [frame.centiseconds * 10 for frame in plan.frames],
        "optimize": False,
        "disposal": 1,
    }
    # GIF's loop count is repeats after the first play; no count means play once.
    if plan.loop == 0:
        options["loop"] = 0
    elif plan.loop > 1:
        options["loop"] = plan.loop - 1
    pictures[0].save(path, **options)


def gif_writer(images: Mapping[str, RGB], plan: GifPlan) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        write_gif(path, images, plan)

    return write
