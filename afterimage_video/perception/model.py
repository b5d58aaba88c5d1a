"""The perceived intensity during a trigger: f = t + k (t - A), A the adaptation to the bias.

Section 2.3's naive model only orders afterimage intensities. This model puts
numbers on them, with as few parameters as the paper's observations ask for:

Where. The viewer fixates the crosshair, but never perfectly: drift, tremor and
microsaccades keep moving the retinal image by minutes of arc (Martinez-Conde,
Macknik & Hubel 2004, the paper's [22]), so each point of the retina adapts to
the bias around it, not to one sharp pixel. The adaptation is therefore a
Gaussian low-pass of the bias image whose standard deviation is
`jitter_degrees` of visual angle, in pixels through the viewing geometry
(:func:`pixels_per_degree`). The default, 0.1 degrees, is that of the paper's
own n = 13 box blur at 98 dpi from 60 cm (13 / sqrt(12) = 3.75 px = 0.093
degrees): the blur Section 2.2 found to hide exactly this unsteadiness.

When. Adaptation builds up while the bias shows, with time constant
`build_seconds`, and fades while the trigger shows, with time constant
`fade_seconds` (both exponential, as photoreceptor bleaching and recovery are
in Ritschel & Eisemann 2012, "A computational model of afterimages"). The
defaults follow the paper's own timing: 10 s, so that a 20 s bias leaves
adaptation short of its limit (Section 2.4.4: a 30 s bias gives the better
contrast); 2 s, so that a 1.5 s first trigger already uses up much of what a
second trigger could show (Section 2.4.4), as afterimages on a lit, structured
field fade within seconds (Klinger, Kell & Nikolic 2019).

The adaptation is written as how far it still departs from the light now seen,
s seconds after the bias ended:

    A(s) = t + w (b~ - t),   w = (1 - exp(-T_bias / build)) exp(-s / fade)

so that f = t + k w (t - b~). For a uniform field (b~ = b) this is Section
2.3's model for every k > 0 and every timing: b = t gives f = t, b > t gives
f < t, b < t gives f > t, and for one t a lighter b gives a strictly darker f
(Prop. 1). Only the bias adapts: triggers show for seconds after a bias of
20-30, and the paper's model, too, knows one bias and one trigger.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from afterimage_video.arrays import Intensities, Mask
from afterimage_video.errors import InputError
from afterimage_video.rendering.viewing import CM_PER_INCH, PAPER_DISTANCE_CM, PAPER_DPI, Viewing

# The pooled fit of k over the paper's rule sets at 20 s / 5 s (perception.fit.paper_gain;
# a test checks that the fit still gives it): the gain of a rule set that fixes none.
PAPER_K = 0.315

# The bounds of "in range": the properties hold for every value inside them.
K_RANGE = (1e-3, 20.0)
JITTER_RANGE = (0.0, 1.0)  # degrees; 0 is a perfectly steady eye
SECONDS_RANGE = (1e-2, 3600.0)


@dataclass(frozen=True)
class ModelParams:
    """The model's parameters (see the module's docstring for where each comes from)."""

    k: float = PAPER_K  # gain: how strongly the adaptation shows against the trigger
    jitter_degrees: float = 0.1  # standard deviation of the fixation jitter's low-pass
    build_seconds: float = 10.0  # time constant of adaptation building up during the bias
    fade_seconds: float = 2.0  # time constant of adaptation fading during the triggers

    def __post_init__(self) -> None:
        for name, value, (low, high) in (
            ("k", self.k, K_RANGE),
            ("jitter_degrees", self.jitter_degrees, JITTER_RANGE),
            ("build_seconds", self.build_seconds, SECONDS_RANGE),
            ("fade_seconds", self.fade_seconds, SECONDS_RANGE),
        ):
            if not (
                isinstance(value, int | float) and math.isfinite(value) and low <= value <= high
            ):
                message = (
                    f"model parameter {name} {value!r} must be a number in [{low:g}, {high:g}]"
                )
                raise InputError(message)


@dataclass(frozen=True)
class Timing:
    """When the percept is taken: after a bias of `bias_seconds`, averaged from `start` to
    `end` seconds after the bias ended (start == end: one instant, e.g. 0 for the onset).

    The default is the onset of the paper's single trigger after 20 s of bias: the
    instant its viewers were asked to concentrate on (Section 3.2, "the instant when this
    change would occur"), and so the impression by which the rule sets were judged.
    """

    bias_seconds: float = 20.0
    start: float = 0.0
    end: float = 0.0

    def __post_init__(self) -> None:
        values = (self.bias_seconds, self.start, self.end)
        if not all(isinstance(v, int | float) and math.isfinite(v) for v in values):
            message = f"timing {values!r}: every time must be a finite number of seconds"
            raise InputError(message)
        if self.bias_seconds <= 0 or not 0 <= self.start <= self.end:
            message = (
                f"timing: bias {self.bias_seconds:g} s must be more than 0, and the percept's"
                f" span {self.start:g}..{self.end:g} s after the bias must run forward from 0"
            )
            raise InputError(message)


PAPER_TIMING = Timing()


def onset(bias_seconds: float = 20.0, after: float = 0.0) -> Timing:
    """The instant `after` seconds past the bias's end (0: the first trigger's onset)."""
    return Timing(bias_seconds, after, after)


def adaptation_weight(params: ModelParams, timing: Timing) -> float:
    """w: how much of the bias's adaptation is left to show, built up and then faded."""
    built = 1 - math.exp(-timing.bias_seconds / params.build_seconds)
    tau = params.fade_seconds
    span = timing.end - timing.start
    if span / tau == 0:  # an instant, or a span too short to tell from one (it underflows)
        left = math.exp(-timing.start / tau)
    else:  # the mean of exp(-s / tau) over the span (expm1: exact for a short span too)
        left = math.exp(-timing.start / tau) * -math.expm1(-span / tau) * tau / span
    return built * left


def gain(params: ModelParams, timing: Timing) -> float:
    """k w, the factor of (t - b) in a uniform field's percept."""
    return params.k * adaptation_weight(params, timing)


def pair_percept(bias: float, trigger: float, params: ModelParams, timing: Timing) -> float:
    """The percept of a uniform field: bias `bias`, then trigger `trigger`."""
    return trigger + gain(params, timing) * (trigger - bias)


def pixels_per_degree(viewing: Viewing | None = None) -> float:
    """Pixels per degree of visual angle at the line of sight (None: the paper's 98 dpi, 60 cm)."""
    dpi = float(viewing.dpi) if viewing is not None else float(PAPER_DPI)
    distance = float(viewing.distance_cm) if viewing is not None else float(PAPER_DISTANCE_CM)
    one_degree_cm = 2 * distance * math.tan(math.radians(0.5))
    return one_degree_cm / float(CM_PER_INCH) * dpi


def gaussian_kernel(sigma: float) -> Intensities:
    """Weights of a sampled Gaussian to 3 sigma, summing to 1 ([1.0] below a 1000th of a px)."""
    if sigma < 1e-3:  # its neighbours' weights would be below 1e-200: none at all
        return np.ones(1)
    radius = math.ceil(3 * sigma)
    if radius == 0:
        return np.ones(1)
    offsets = np.arange(-radius, radius + 1, dtype=np.float64)
    weights: Intensities = np.exp(-(offsets**2) / (2 * sigma**2))
    weights /= weights.sum()
    return weights


# From this many pixels on, the blur runs in scipy's compiled correlation: at 4K it is
# seven times faster than the loop below, which pays for loading scipy (a few tenths of a
# second) only on large images. The two agree to a few units in the last place (scipy pairs
# the symmetric kernel's taps), far below the 1/510 that would move a grey.
COMPILED_FROM_PIXELS = 1_500_000


def low_pass(image: Intensities, sigma: float) -> Intensities:
    """A separable Gaussian blur; pixels outside take the nearest edge pixel's value, as in the
    paper's trigger blur (so a uniform image stays exactly uniform).

    An image drawn from cells (the bias) is made of runs of equal rows and of equal columns:
    along such an axis the blur is taken from the runs' values (_spread_runs), a few products
    a pixel where the taps are dozens, after the other axis's blur of one line a run.
    """
    kernel = gaussian_kernel(sigma)
    out = np.asarray(image, dtype=np.float64)
    if len(kernel) == 1:
        return out.copy()
    blur_along = _compiled_pass if out.size >= COMPILED_FROM_PIXELS else loop_pass
    starts = [_run_starts(out, axis) for axis in (0, 1)]
    in_runs = [_few_runs(found, len(kernel)) for found in starts]
    rows = np.flatnonzero(starts[0]) if in_runs[0] else slice(None)
    columns = np.flatnonzero(starts[1]) if in_runs[1] else slice(None)
    blurred = out[rows][:, columns]
    for axis in (0, 1):
        if in_runs[axis]:
            blurred = _spread_runs(blurred, starts[axis], kernel, axis)
        else:
            blurred = blur_along(np.ascontiguousarray(blurred), kernel, axis)
    return blurred


Pass = Callable[[Intensities, Intensities, int], Intensities]


def _run_starts(image: Intensities, axis: int) -> Mask:
    """Where a run of equal rows (axis 0) or columns (axis 1) begins."""
    lines = np.moveaxis(image, axis, 0)
    starts = np.ones(lines.shape[0], dtype=bool)
    starts[1:] = (lines[1:] != lines[:-1]).reshape(lines.shape[0] - 1, -1).any(axis=1)
    return starts


def _reach(starts: Mask, radius: int) -> tuple[np.ndarray[Any, Any], np.ndarray[Any, Any]]:
    """The first and the last run that each pixel's blur window (radius either side) meets."""
    run_of = np.cumsum(starts) - 1
    pixels = np.arange(len(starts))
    first = run_of[np.maximum(pixels - radius, 0)]
    last = run_of[np.minimum(pixels + radius, len(starts) - 1)]
    return first, last


def _few_runs(starts: Mask, taps: int) -> bool:
    """Whether the runs' blur (three operations a run in reach) costs less than the taps'
    (two operations a tap)."""
    first, last = _reach(starts, taps // 2)
    return 3 * (int((last - first).max()) + 1) <= 2 * taps


def _spread_runs(values: Intensities, starts: Mask, kernel: Intensities, axis: int) -> Intensities:
    """The blur along `axis` of the image whose runs (`starts`) hold `values`, a line a run.

    A run covering pixels [begin, end) weighs on pixel x by the sum of the kernel's taps that
    fall in it: a difference of the kernel's running sum. The first and last runs reach on
    past the edges (edge pixels repeated), and a window wholly inside one run weighs 1
    exactly, so that a cell's inside keeps its value to the last digit.
    """
    radius = len(kernel) // 2
    length = len(starts)
    begin = np.flatnonzero(starts)
    end = np.append(begin[1:], length)
    running = np.concatenate(([0.0], np.cumsum(kernel)))  # running[i]: the first i taps' sum
    running[-1] = 1.0  # all the taps, exactly (their sum is 1 to within rounding)
    pixels = np.arange(length)
    first, last = _reach(starts, radius)

    def taps_up_to(offset: np.ndarray[Any, Any]) -> Intensities:
        """The sum of the taps at offsets from -radius up to `offset` from the pixel."""
        taken: Intensities = running[np.clip(offset + radius + 1, 0, len(kernel))]
        return taken

    shape = [1, 1]
    shape[axis] = length
    blurred = np.zeros((*values.shape[:axis], length, *values.shape[axis + 1 :]))
    term = np.empty_like(blurred)
    for step in range(int((last - first).max()) + 1):
        run = np.minimum(first + step, len(begin) - 1)
        upper = np.where(run == len(begin) - 1, radius, end[run] - 1 - pixels)
        lower = np.where(run == 0, -radius - 1, begin[run] - 1 - pixels)
        weight = np.where(first + step <= last, taps_up_to(upper) - taps_up_to(lower), 0.0)
        np.take(values, run, axis=axis, out=term, mode="clip")  # in range: unbuffered
        term *= weight.reshape(shape)
        blurred += term
    return blurred


def loop_pass(image: Intensities, kernel: Intensities, axis: int) -> Intensities:
    radius = len(kernel) // 2
    width = [(0, 0), (0, 0)]
    width[axis] = (radius, radius)
    # Along axis 0, where each shifted window is a plain slice, its rows contiguous (the
    # transposed copy costs one pass; reading across rows would cost every tap's). The
    # products go into one buffer: the same operations in the same order, no allocation.
    padded = np.ascontiguousarray(np.moveaxis(np.pad(image, width, mode="edge"), axis, 0))
    length = padded.shape[0] - 2 * radius
    total = np.multiply(padded[:length], kernel[0])
    term = np.empty_like(total)
    for offset in range(1, len(kernel)):
        np.multiply(padded[offset : offset + length], kernel[offset], out=term)
        total += term
    blurred: Intensities = np.moveaxis(total, 0, axis)
    return blurred


def _compiled_pass(image: Intensities, kernel: Intensities, axis: int) -> Intensities:
    """One axis of low_pass's blur by scipy.ndimage (edge pixels repeated: mode "nearest")."""
    from scipy.ndimage import correlate1d

    blurred: Intensities = correlate1d(image, kernel, axis=axis, mode="nearest")
    return blurred


def compiled_low_pass(image: Intensities, kernel: Intensities) -> Intensities:
    """low_pass's blur by scipy.ndimage, whatever the image's size."""
    return _compiled_pass(_compiled_pass(image, kernel, 0), kernel, 1)


def adapted(bias: Intensities, params: ModelParams, viewing: Viewing | None = None) -> Intensities:
    """b~, the bias as the jittering eye adapts to it."""
    return low_pass(bias, params.jitter_degrees * pixels_per_degree(viewing))


def percept(
    bias: Intensities,
    trigger: Intensities,
    params: ModelParams,
    timing: Timing,
    viewing: Viewing | None = None,
) -> Intensities:
    """The perceived intensities while the trigger shows: t + k w (t - b~), pixel for pixel.

    `bias` and `trigger` are displayed intensities in [0, 1] of the same shape (the
    images' greys / 255); the result may leave [0, 1] (a light trigger after a black
    bias looks lighter than the trigger's white).
    """
    bias = np.asarray(bias, dtype=np.float64)
    trigger = np.asarray(trigger, dtype=np.float64)
    if bias.shape != trigger.shape:
        message = f"bias {bias.shape} and trigger {trigger.shape} must be images of one size"
        raise InputError(message)
    seen: Intensities = trigger + gain(params, timing) * (trigger - adapted(bias, params, viewing))
    return seen
