"""Sweeps as video: a rule set's tuned pairs over a range of values, for calibrating without
a browser.

For each parameter of the rule set's construction (rules/tuning.py) a clip per
value: a card naming the parameter and its value (with the crosshair, so the
eye is on it when the bias starts), then the rule set applied to an
all-one-level pattern with that value, bias then trigger, as one trial of the
calibration page shows it. Watching them in order, the viewer notes the value
at which the tuned pair's squares looked even with the others, as Section
2.4.1 describes ("three ranges will then be distinguishable for t").
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from afterimage_video.arrays import RGB
from afterimage_video.grid import Geometry
from afterimage_video.output.export.atomic import Writer
from afterimage_video.output.export.export import cell_centre_mask, crosshair_mask
from afterimage_video.output.export.mp4_options import Mp4Options
from afterimage_video.output.timing.framerate import fps_number
from afterimage_video.output.timing.shown import BIAS, CARD, trigger_name
from afterimage_video.output.timing.timeline import DEFAULT_FPS, Timeline, cut_segments
from afterimage_video.output.writers.manifest import json_writer
from afterimage_video.output.writers.mp4 import encode_video, mp4_writer
from afterimage_video.rendering.encode import encode_sequence
from afterimage_video.rendering.images import bias_image, draw_crosshair, trigger_image
from afterimage_video.rendering.viewing import DisplayGeometry
from afterimage_video.rules.ruleset import Pair, describe_pair
from afterimage_video.rules.tuning import Construction, Parameter
from afterimage_video.shapes.text.text import grid_font_path

SURROUND = 128  # the card's grey: the mean of a black-and-white bias


@dataclass(frozen=True)
class SweepRequest:
    construction: Construction
    geometry: DisplayGeometry
    starts: Sequence[float]  # the model's predictions: the middle of each sweep
    step: float = 0.04
    count: int = 7  # values per parameter
    card_seconds: Fraction = Fraction(4)
    bias_seconds: Fraction = Fraction(20)
    trigger_seconds: Fraction = Fraction(5)
    fps: Fraction = DEFAULT_FPS
    seed: int = 0
    mp4: Mp4Options = field(default_factory=Mp4Options)


def sweep_values(parameter: Parameter, start: float, step: float, count: int) -> tuple[float, ...]:
    """`count` values `step` apart centred on `start`, within the parameter's range."""
    half = (count - 1) / 2
    values = {
        round(min(max(start + (k - half) * step, parameter.low), parameter.high), 3)
        for k in range(count)
    }
    return tuple(sorted(values))


def trial_images(request: SweepRequest, index: int, values: Sequence[float]) -> tuple[RGB, RGB]:
    """Bias and trigger of one trial: the rule set with `values` on an all-one-level pattern."""
    built = request.construction
    rules = built.rule_set(f"{built.name}-sweep", values)
    width, height = request.geometry.size
    grid = Geometry(width, height, request.geometry.square)
    level = built.level(built.parameters[index])
    target = np.full(grid.shape, level, dtype=np.int64)
    # The same seed picks the same cells for every value: only the greys change.
    encoded = encode_sequence((target,), rules, request.seed)
    crosshair = request.geometry.crosshair
    return (
        bias_image(encoded.bias, grid, crosshair),
        trigger_image(encoded.triggers[0], grid, request.geometry.blur, crosshair),
    )


def card_lines(
    built: Construction, parameter: Parameter, value: float, pairs: Sequence[Pair], place: str
) -> list[str]:
    """The card's words, in what the grid font draws (letters, digits and , . : - ' ! ?)."""
    symbol = parameter.name.split()[0]
    tuned, other = pairs[parameter.tuned], pairs[parameter.other]
    shade = parameter.which.split(" were ")[1].split()[0]  # black, white or grey
    return [
        f"{built.name}, tuning {symbol}",
        f"{symbol}: {value:.3f}",
        f"bias {tuned.bias:g}, trigger {tuned.trigger:g} - level a{tuned.rank}",
        f"against bias {other.bias:g}, trigger {other.trigger:g}",
        f"{place}: judge the squares {shade} in the bias",
    ]


def card_image(size: tuple[int, int], lines: Sequence[str], request: SweepRequest) -> RGB:
    """The card before a clip: its lines in black in the grid font, the first two above the
    crosshair, the rest below, the font as large as the widest line allows."""
    width, height = size
    card = Image.new("RGB", size, (SURROUND,) * 3)
    draw = ImageDraw.Draw(card)
    points = max(8, height // 14)
    font = ImageFont.truetype(str(grid_font_path()), points)
    while points > 8 and max(draw.textlength(line, font=font) for line in lines) > 0.94 * width:
        points -= 1
        font = ImageFont.truetype(str(grid_font_path()), points)
    line_height = round(points * 1.5)
    above = lines[:2]
    for row, line in enumerate(above):
        y = height // 2 - line_height * (len(above) - row) - line_height // 2
        draw.text((width // 2, y), line, fill=(0, 0, 0), font=font, anchor="mm")
    for row, line in enumerate(lines[2:]):
        y = height // 2 + line_height * (row + 1) + line_height // 2
        draw.text((width // 2, y), line, fill=(0, 0, 0), font=font, anchor="mm")
    return draw_crosshair(np.asarray(card, dtype=np.uint8), request.geometry.crosshair)


def clip_timeline(request: SweepRequest) -> Timeline:
    """Card, bias, trigger, cut as every timeline is (timeline.cut_segments)."""
    names = (CARD, BIAS, trigger_name(1))
    seconds = (request.card_seconds, request.bias_seconds, request.trigger_seconds)
    return Timeline(request.fps, cut_segments(list(zip(names, seconds, strict=True)), request.fps))


def clip_name(built: Construction, index: int, value: float) -> str:
    return f"{built.name}-{index + 1}-{value:.3f}.mp4"


def sweep_outputs(request: SweepRequest, folder: Path) -> dict[Path, Writer]:
    """Every clip of the sweep and its index (sweep.json), coded and ready to write."""
    built = request.construction
    geometry = request.geometry
    width, height = geometry.size
    grid = Geometry(width, height, geometry.square)
    probes = cell_centre_mask(grid) & ~crosshair_mask(grid, geometry.crosshair)
    timeline = clip_timeline(request)
    outputs: dict[Path, Writer] = {}
    clips = []
    for index, parameter in enumerate(built.parameters):
        values = sweep_values(parameter, request.starts[index], request.step, request.count)
        for number, value in enumerate(values, 1):
            chosen = list(request.starts)
            chosen[index] = value
            pairs = built.pairs(chosen)
            tuned, other = pairs[parameter.tuned], pairs[parameter.other]
            lines = card_lines(built, parameter, value, pairs, f"{number} of {len(values)}")
            bias, trigger = trial_images(request, index, chosen)
            images = {CARD: card_image((width, height), lines, request), BIAS: bias}
            images[trigger_name(1)] = trigger
            video = encode_video(images, timeline, request.mp4, probes)
            name = clip_name(built, index, value)
            outputs[folder / name] = mp4_writer(video)
            clips.append(
                {
                    "file": name,
                    "parameter": parameter.name,
                    "value": value,
                    "pairs": [[p.bias, p.trigger, p.rank] for p in pairs],
                    "tuned_pair": describe_pair(tuned),
                    "other_pair": describe_pair(other),
                }
            )
    index_document = {
        "rules": built.name,
        "fps": fps_number(request.fps),
        "seconds": {
            "card": float(request.card_seconds),
            "bias": float(request.bias_seconds),
            "trigger": float(request.trigger_seconds),
        },
        "segments": [
            {"image": s.image, "first_frame": s.first_frame, "frame_count": s.frame_count}
            for s in timeline.segments
        ],
        "clips": clips,
    }
    outputs[folder / "sweep.json"] = json_writer(index_document)
    return outputs
