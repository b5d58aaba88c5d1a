"""The predicted afterimage of a render: the percept at a trigger's onset, and as it fades.

The model sees what the display shows: the bias image and each blurred trigger
image, as intensities (their 8-bit greys / 255), without the crosshair, which
is the same in both and only drawn back on top. The gain k is the rule set's
own, fitted at the paper's timing (the timing its pairs were tuned at); the
percept is then taken at the render's own timing: after its bias seconds, at
trigger K's onset, the triggers before it having shown for their seconds.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from afterimage_video.arrays import RGB, Intensities
from afterimage_video.perception.fit import fit_rule_set
from afterimage_video.perception.model import ModelParams, adapted, gain, onset
from afterimage_video.rendering.images import (
    Crosshair,
    blurred_cells,
    cells_to_pixels,
    grey_but_the_crosshair,
    paint_crosshair,
    to_greys,
)
from afterimage_video.rendering.pipeline import Rendered
from afterimage_video.rendering.viewing import Viewing
from afterimage_video.rules.ruleset import RuleSet


@dataclass(frozen=True)
class Shown:
    """The images as displayed, intensities in [0, 1], no crosshair: what the eye adapts to."""

    bias: Intensities
    triggers: tuple[Intensities, ...]


def shown_bias(rendered: Rendered) -> Intensities:
    """The bias image as displayed, without the crosshair: the intensities the eye adapts to."""
    bias: Intensities = cells_to_pixels(to_greys(rendered.bias), rendered.settings.geometry) / 255
    return bias


def shown_images(rendered: Rendered) -> Shown:
    settings = rendered.settings
    geometry = settings.geometry
    bias = shown_bias(rendered)
    # blurred_cells: box_blur's integers from the cells, as the trigger images are drawn
    # (at 4K twenty times faster than blurring the upscaled image).
    triggers = tuple(
        blurred_cells(to_greys(t), geometry, settings.blur) / 255 for t in rendered.triggers
    )
    return Shown(bias, triggers)


def rule_set_params(rules: RuleSet, params: ModelParams | None = None) -> ModelParams:
    """The model's parameters with k fitted to the rule set's pairs (at the paper's timing)."""
    return fit_rule_set(rules, params or ModelParams()).params


@dataclass(frozen=True)
class Seconds:
    """The sequence's durations: the bias, then each trigger in turn."""

    bias: float
    triggers: tuple[float, ...]

    def trigger_start(self, index: int) -> float:
        """Seconds from the bias's end to the onset of trigger `index` (from 0)."""
        return float(sum(self.triggers[:index]))


class Fading:
    """The percept of one trigger as time goes by: t + k w(s) (t - b~), b~ computed once."""

    def __init__(
        self,
        shown: Shown,
        index: int,
        params: ModelParams,
        seconds: Seconds,
        viewing: Viewing | None = None,
    ) -> None:
        self.trigger = shown.triggers[index]
        self.difference = self.trigger - adapted(shown.bias, params, viewing)
        self.params, self.seconds, self.start = params, seconds, seconds.trigger_start(index)

    def at(self, after: float) -> Intensities:
        """The percept `after` seconds past this trigger's onset."""
        weight = gain(self.params, onset(self.seconds.bias, self.start + after))
        seen: Intensities = self.trigger + weight * self.difference
        return seen


BAND_PIXELS = 1 << 20  # from a million pixels on, a percept is computed in two bands at once
BAND_ROWS = 64  # rows a band works on at a time: its temporaries stay in the cache


def row_bands(height: int, width: int) -> tuple[tuple[slice, ...], ...]:
    """The image's rows in runs of BAND_ROWS, dealt to two threads from BAND_PIXELS on (numpy
    lets go of Python's lock in its loops, so on two cores the threads run at once): each
    pixel's arithmetic is its own, so the result is the same however the rows are cut."""
    runs = tuple(slice(top, min(top + BAND_ROWS, height)) for top in range(0, height, BAND_ROWS))
    if height * width < BAND_PIXELS:
        return (runs,)
    half = (len(runs) + 1) // 2
    return runs[:half], runs[half:]


def in_bands(work: Callable[[slice], None], bands: tuple[tuple[slice, ...], ...]) -> None:
    """`work` on every run of rows, each thread's runs in turn."""

    def each(runs: tuple[slice, ...]) -> None:
        for rows in runs:
            work(rows)

    if len(bands) == 1:
        each(bands[0])
        return
    with ThreadPoolExecutor(len(bands), thread_name_prefix="percept-band") as pool:
        for done in [pool.submit(each, runs) for runs in bands]:
            done.result()


class Afterimage:
    """An image seen after the bias, t + k w (t - b~) for a weight k w, as an image: greys
    round(f x 255), clipped to what a display shows (a percept lighter than white is white),
    the crosshair drawn on top. The same on a trigger, a rest or a card (colour channel by
    channel); t is the image as displayed, whose crosshair is drawn back over the percept."""

    def __init__(self, image: RGB, adapted_bias: Intensities, crosshair: Crosshair) -> None:
        red = image[..., 0]
        # The crosshair (green) is drawn back on top: a grey render's images are worked in
        # one channel, a third of the arithmetic, to the same pixels.
        self.grey = grey_but_the_crosshair(image, crosshair)
        self.image, self.crosshair = image, crosshair
        source = red if self.grey else image
        bias = adapted_bias if self.grey else adapted_bias[..., np.newaxis]
        # In grey levels, rounding's half added beforehand: one multiply-add a frame, in
        # single precision (to a 30,000th of a grey level), half the memory to go through.
        self.difference = np.empty(source.shape, np.float32)
        self.rounded = np.empty(source.shape, np.float32)
        self.bands = row_bands(*image.shape[:2])
        largest: list[float] = []

        def prepare(rows: slice) -> None:
            shown = source[rows].astype(np.float64)
            difference = shown - bias[rows] * 255
            largest.append(float(np.abs(difference).max()))
            self.difference[rows] = difference
            self.rounded[rows] = shown + 0.5

        in_bands(prepare, self.bands)
        self.largest = max(largest)

    def at(self, weight: float) -> RGB:
        if weight * self.largest < 0.49:  # under half a grey level: the image itself
            return self.image
        percept = np.empty(self.image.shape, np.uint8)
        factor = np.float32(weight)

        def draw(rows: slice) -> None:
            levels = np.multiply(self.difference[rows], factor)
            levels += self.rounded[rows]
            np.floor(levels, out=levels)
            np.clip(levels, 0, 255, out=levels)
            percept[rows] = levels[..., np.newaxis] if self.grey else levels

        in_bands(draw, self.bands)
        return paint_crosshair(percept, self.crosshair)


def onset_percept(trigger: Intensities, adapted_bias: Intensities, weight: float) -> Intensities:
    """t + k w (t - b~), as Fading.at takes it at the onset, in bands of rows like Afterimage."""
    seen = np.empty_like(trigger)

    def compute(rows: slice) -> None:
        shown = trigger[rows]
        seen[rows] = shown + weight * (shown - adapted_bias[rows])

    in_bands(compute, row_bands(*trigger.shape[:2]))
    return seen


@dataclass(frozen=True)
class Percepts:
    """A render as the eye meets it, computed once for the previews and the audit (the studio
    shows both on every change): the images shown, each trigger's percept at its onset
    (intensities, which the audit scores) and the previews (images, as previews() draws
    them), the adapted bias computed once for all."""

    shown: Shown
    onsets: tuple[Intensities, ...]
    previews: tuple[RGB, ...]


def percepts(
    rendered: Rendered,
    seconds: Seconds,
    params: ModelParams | None = None,
    viewing: Viewing | None = None,
) -> Percepts:
    model = rule_set_params(rendered.settings.rules, params)
    shown = shown_images(rendered)
    adapted_bias = adapted(shown.bias, model, viewing)
    crosshair = rendered.settings.crosshair
    onsets, images = [], []
    for index, image in enumerate(rendered.trigger_images):
        weight = gain(model, onset(seconds.bias, seconds.trigger_start(index)))
        onsets.append(onset_percept(shown.triggers[index], adapted_bias, weight))
        images.append(Afterimage(image, adapted_bias, crosshair).at(weight))
    return Percepts(shown, tuple(onsets), tuple(images))


def previews(
    rendered: Rendered,
    seconds: Seconds,
    params: ModelParams | None = None,
    viewing: Viewing | None = None,
) -> tuple[RGB, ...]:
    """The predicted afterimage at each trigger's onset, one image per trigger."""
    model = rule_set_params(rendered.settings.rules, params)
    adapted_bias = adapted(shown_bias(rendered), model, viewing)
    crosshair = rendered.settings.crosshair
    return tuple(
        Afterimage(image, adapted_bias, crosshair).at(
            gain(model, onset(seconds.bias, seconds.trigger_start(index)))
        )
        for index, image in enumerate(rendered.trigger_images)
    )


@dataclass(frozen=True)
class OnScreen:
    """One image held on screen for `frames` frames, as displayed (8-bit RGB, the crosshair
    drawn); `adapts`: the bias, the image the eye adapts to."""

    image: RGB
    frames: int
    adapts: bool = False


def seen_frames(
    rendered: Rendered,
    screens: Sequence[OnScreen],
    fps: float,
    params: ModelParams | None = None,
    viewing: Viewing | None = None,
) -> Iterator[RGB]:
    """What the viewer is predicted to see, frame by frame, over `screens` in order: each
    image as shown until a bias has been seen, and the bias itself; after a bias, every
    image (trigger, rest or card) with that bias's afterimage on it, fading with the
    seconds since the bias ended, as :func:`previews` takes it at each trigger's onset."""
    model = rule_set_params(rendered.settings.rules, params)
    adapted_bias = adapted(shown_bias(rendered), model, viewing)
    crosshair = rendered.settings.crosshair

    def after_bias(image: RGB, bias_seconds: float, frames: range) -> Iterator[RGB]:
        seen = Afterimage(image, adapted_bias, crosshair)
        for frame in frames:
            yield seen.at(gain(model, onset(bias_seconds, frame / fps)))

    return screens_seen(screens, fps, after_bias)


AfterBias = Callable[[RGB, float, range], Iterator[RGB]]


def screens_seen(screens: Sequence[OnScreen], fps: float, after_bias: AfterBias) -> Iterator[RGB]:
    """The frames of `screens` in order, as seen: each image as shown until a bias has been
    seen, and the bias itself; after a bias, `after_bias(image, bias seconds, frames)`, the
    frames counted from the bias's end (grey and colour alike)."""
    bias_seconds: float | None = None
    since = 0  # frames since the bias ended
    for screen in screens:
        if screen.adapts or bias_seconds is None:
            yield from (screen.image for _ in range(screen.frames))
            if screen.adapts:
                bias_seconds, since = screen.frames / fps, 0
            continue
        yield from after_bias(screen.image, bias_seconds, range(since, since + screen.frames))
        since += screen.frames
