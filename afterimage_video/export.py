"""The output end of the pipeline: rendered images -> timeline -> video, manifest and stills.

:func:`export` renders, lays the images out on a timeline and hands every
output to :func:`afterimage_video.atomic.write_all`, so a run writes all of
them or none. The format follows the output's suffix: ``.mp4``, ``.gif``, or
``.json`` for the manifest alone.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from .atomic import Writer, write_all
from .errors import InputError
from .gif import gif_plan, gif_writer
from .manifest import json_writer, manifest_path, sequence_manifest
from .mp4 import Mp4Options, mp4_writer
from .pipeline import Rendered, RenderSettings, render
from .sheets import sheet_writer
from .stills import RGB, still_writers
from .timeline import Timing, plan

FORMATS = {".mp4": "mp4", ".gif": "gif", ".json": "json"}


@dataclass(frozen=True)
class VideoRequest:
    """What to write and how to time it; `loop` is plays: None for the format's default."""

    output: Path | None = None
    stills: Path | None = None
    timing: Timing = field(default_factory=Timing)
    mp4: Mp4Options = field(default_factory=Mp4Options)
    loop: int | None = None
    extra: Mapping[str, Any] = field(default_factory=dict)  # more manifest keys
    sheet: Path | None = None  # a contact sheet of the images, as the paper's figures
    sheet_crop: tuple[int, int] | None = None  # the sheet's middle section around the crosshair


def output_format(output: Path) -> str:
    fmt = FORMATS.get(output.suffix.lower())
    if fmt is None:
        known = ", ".join(FORMATS)
        message = f"{output}: unknown output type {output.suffix!r}; use one of {known}"
        raise InputError(message)
    return fmt


def sequence_images(rendered: Rendered) -> dict[str, RGB]:
    """The images a timeline names: "bias", "trigger-1", ..."""
    images = {"bias": rendered.bias_image}
    for k, image in enumerate(rendered.trigger_images, 1):
        images[f"trigger-{k}"] = image
    return images


def _mp4_plays(loop: int | None) -> int:
    if loop == 0:
        message = "an MP4 cannot loop forever by itself: give --loop N to repeat it N times"
        raise InputError(message)
    return 1 if loop is None else loop


def export(settings: RenderSettings, request: VideoRequest) -> tuple[str, ...]:
    """Render and write everything asked for; returns notes for the user (rounding)."""
    if request.output is None and request.stills is None and request.sheet is None:
        message = "nothing to write: give -o OUT and/or --stills DIR (or --sheet SHEET.png)"
        raise InputError(message)
    fmt = None if request.output is None else output_format(request.output)
    timing = request.timing
    if fmt in ("mp4", "json"):
        timing = replace(timing, plays=_mp4_plays(request.loop))
    gif_loop = 0 if request.loop is None else request.loop
    rendered = render(settings)
    planned = plan(timing, len(rendered.trigger_images))
    notes = list(planned.notes)
    outputs: dict[Path, Writer] = {}
    if request.stills is not None:
        outputs.update(still_writers(request.stills, rendered.stills()))
    if request.sheet is not None:
        outputs[request.sheet] = sheet_writer(rendered, request.sheet_crop)
    if request.output is not None:
        images = sequence_images(rendered)
        extra: dict[str, Any] = {"order": timing.order, "format": fmt}
        if fmt == "gif":
            gif = gif_plan(planned.timeline, gif_loop)
            notes.extend(gif.notes)
            extra["loop"] = gif_loop
            outputs[request.output] = gif_writer(images, gif)
        else:
            extra["plays"] = timing.plays
        if fmt == "mp4":
            extra.update(profile=request.mp4.profile, crf=request.mp4.crf)
            outputs[request.output] = mp4_writer(images, planned.timeline, request.mp4)
        extra.update(request.extra)
        document = sequence_manifest(rendered, planned.timeline, extra)
        outputs[manifest_path(request.output)] = json_writer(document)
    write_all(outputs)
    return tuple(notes)
