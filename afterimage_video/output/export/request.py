"""What a caller asks of the output stage: one video, its timing, its files beside it.

A module of its own, so that the writers and the delivery formats can be told a
request without importing :mod:`afterimage_video.output.export.export`, which
imports them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

from afterimage_video.output.export.clash import Input
from afterimage_video.output.export.mp4_options import Mp4Options
from afterimage_video.output.pictures.exhibition import Exhibition
from afterimage_video.output.timing.timeline import Timing
from afterimage_video.rendering.viewing import Viewing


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
    preview: Path | None = None  # a folder for preview-K.png, the predicted afterimages
    preview_video: Path | None = None  # an MP4 of the predicted afterimage fading
    viewing: Viewing | None = None  # the display, for the model's jitter in pixels
    profile: str | None = None  # the codec within the container; None for its default
    timecode: str | None = None  # a start timecode, HH:MM:SS:FF (or ;FF, drop-frame)
    exhibition: Exhibition = field(default_factory=Exhibition)  # rests and cards
    progress: Callable[[str], None] | None = None  # told each stage (a terminal's line)
    # The files the caller read for this run (a preset, a rule-set or display file); the
    # targets' own files the request finds itself. No output may replace one.
    inputs: tuple[Input, ...] = ()
    xr_distance: Fraction | None = None  # a glTF scene's quads, metres away; None: 1 m
