"""The calibration page: one self-contained HTML file that runs the paper's tuning procedure.

The page (calibrate.html, calibrate.js, calibrate-page.js on the player's
engine.js) measures the display, then tunes each parameter of one rule set's
construction (rules/tuning.py) trial by trial. Its trials need images for
values not known in advance, so the page is given, per parameter, the image
maps the package's own image code makes: which pixels belong to the tuned
pair's cells, how many such pixels each blur window holds, and where the
crosshair is. A trial image is then two greys blended by those counts, which
is exactly the still the package renders for that value (calibrate.js).
"""

from __future__ import annotations

import base64
import zlib
from collections.abc import Sequence
from dataclasses import dataclass, replace
from fractions import Fraction
from typing import Any

import numpy as np

from afterimage_video.errors import InputError
from afterimage_video.grid import Geometry
from afterimage_video.rendering.encode import encode_sequence
from afterimage_video.rendering.images import cells_to_pixels, draw_crosshair, window_sums
from afterimage_video.rendering.viewing import DisplayGeometry, Viewing
from afterimage_video.rules.ruleset import Pair, describe_pair
from afterimage_video.rules.tuning import Construction, Linear, Parameter
from afterimage_video.web.page import page_html

# The adaptive procedure's settings (calibrate.js): the first step away from the
# prediction, the bracket width at which it stops, and the paper-sized trial budget.
STEP = 0.04
TOLERANCE = 0.03
MAX_TRIALS = 8
SURROUND = "#808080"  # the rest between trials: the mean of a black-and-white bias


@dataclass(frozen=True)
class CalibrationTiming:
    """Seconds a trial shows its bias and trigger (the paper's 20 s and 5 s), and rests."""

    bias_seconds: Fraction = Fraction(20)
    trigger_seconds: Fraction = Fraction(5)
    rest_seconds: Fraction = Fraction(10)


@dataclass(frozen=True)
class CalibrationRequest:
    construction: Construction
    geometry: DisplayGeometry
    viewing: Viewing
    timing: CalibrationTiming = CalibrationTiming()
    seed: int = 0
    starts: Sequence[float] | None = None  # the model's predictions; the paper's values if None
    # calibrate --channels: every parameter tuned once per primary, the others held at
    # CHANNEL_OTHERS (docs/colour.md); None: the greys, as the paper tuned them.
    channels: tuple[str, ...] | None = None


CHANNEL_OTHERS = 128  # the grey the primaries not tuned hold in a trial: 0.5, in bias and trigger


def packed(values: np.ndarray[Any, Any], dtype: str) -> str:
    """Little-endian values, zlib-compressed, base64: what the page's DecompressionStream reads."""
    raw = np.ascontiguousarray(values, dtype=dtype).tobytes()
    return base64.b64encode(zlib.compress(raw, 6)).decode("ascii")


def tuned_cells(request: CalibrationRequest, parameter: Parameter, starts: Sequence[float]) -> Any:
    """Which cells of an all-one-level pattern the rule set gives the tuned pair (seeded)."""
    construction = request.construction
    rules = construction.rule_set(f"{construction.name}-calibration", starts)
    geometry = _grid(request.geometry)
    target = np.full(geometry.shape, construction.level(parameter), dtype=np.int64)
    encoded = encode_sequence((target,), rules, request.seed)
    tuned: Pair = rules.pairs[parameter.tuned]
    return (encoded.bias == tuned.bias) & (encoded.triggers[0] == tuned.trigger)


def _grid(geometry: DisplayGeometry) -> Geometry:
    width, height = geometry.size
    return Geometry(width, height, geometry.square)


def parameter_document(
    request: CalibrationRequest, index: int, starts: Sequence[float]
) -> dict[str, Any]:
    construction = request.construction
    parameter = construction.parameters[index]
    cells = tuned_cells(request, parameter, starts)
    mask = cells_to_pixels(cells.astype(np.uint8), _grid(request.geometry))
    rules = construction.rule_set("shown", starts)
    tuned, other = rules.pairs[parameter.tuned], rules.pairs[parameter.other]
    level = construction.level(parameter)
    what = (
        f"Rule set {construction.name}, level a{level}: squares of pair"
        f" {describe_pair(tuned)} (the one tuned) and of pair {describe_pair(other)} lie mixed at"
        f" random; both should look one grey in the afterimage. Judge {parameter.which}."
    )
    return {
        "name": parameter.name,
        "what": what,
        "which": parameter.which,
        "level": level,
        "tuned": parameter.tuned,
        "other": parameter.other,
        "start": starts[index],
        "paper": parameter.paper,
        "low": parameter.low,
        "high": parameter.high,
        "maps": {
            "bias": packed(mask, "<u2"),
            "trigger": packed(window_sums(mask, request.geometry.blur), "<u2"),
        },
    }


def crosshair_codes(geometry: DisplayGeometry) -> np.ndarray[Any, Any]:
    """0 for image, 1 for the crosshair's edge, 2 for its hairlines: drawn by the package."""
    width, height = geometry.size
    coded = replace(geometry.crosshair, edge_colour=(1, 1, 1), hairline_colour=(2, 2, 2))
    return draw_crosshair(np.zeros((height, width, 3), dtype=np.uint8), coded)[:, :, 0]


def _linear(linear: Linear) -> dict[str, Any]:
    return {"base": linear.base, "slope": linear.slope, "of": linear.of}


def calibration_data(request: CalibrationRequest) -> dict[str, Any]:
    """Everything the page needs, as JSON."""
    construction = request.construction
    starts = tuple(request.starts or construction.paper_values)
    if len(starts) != len(construction.parameters):
        message = f"{len(starts)} start values for {len(construction.parameters)} parameters"
        raise InputError(message)
    geometry, timing = request.geometry, request.timing
    paper = construction.rule_set(construction.name, construction.paper_values)
    crosshair = geometry.crosshair
    parameters = [
        parameter_document(request, index, starts) for index in range(len(construction.parameters))
    ]
    title = f"Calibrate this display: {construction.name}"
    colour: dict[str, Any] = {}
    if request.channels is not None:
        parameters = [
            _in_channel(document, channel, name)
            for channel, name in enumerate(request.channels)
            for document in parameters
        ]
        title += " in " + ", ".join(request.channels[:-1]) + " and " + request.channels[-1]
        colour = {"channels": {"names": list(request.channels), "others": CHANNEL_OTHERS}}
    return {
        **colour,
        "title": title,
        "rules": {
            "tunes": construction.name,
            "pairs": paper.as_triples(),
            "form": [[_linear(b), _linear(t), rank] for b, t, rank in construction.form],
        },
        "parameters": parameters,
        "crosshair": {
            "edge": list(crosshair.edge_colour),
            "hairline": list(crosshair.hairline_colour),
            "codes": packed(crosshair_codes(geometry), "u1"),
        },
        "size": list(geometry.size),
        "square": geometry.square,
        "blur": geometry.blur,
        "surround": SURROUND,
        "seed": request.seed,
        "timing": {
            "bias_seconds": float(timing.bias_seconds),
            "trigger_seconds": float(timing.trigger_seconds),
            "rest_seconds": float(timing.rest_seconds),
        },
        "viewing": {
            "dpi": float(request.viewing.dpi),
            "distance_cm": float(request.viewing.distance_cm),
        },
        "step": STEP,
        "tolerance": TOLERANCE,
        "max_trials": MAX_TRIALS,
    }


def _in_channel(document: dict[str, Any], channel: int, name: str) -> dict[str, Any]:
    """A parameter's trials in one primary alone (calibrate --channels)."""
    return {
        **document,
        "name": f"{document['name']} ({name})",
        "what": f"In {name} alone, the other primaries held at mid grey. {document['what']}",
        "channel": channel,
    }


def calibration_page(request: CalibrationRequest) -> str:
    """The self-contained calibration page."""
    return page_html("calibrate.html", calibration_data(request))
