"""The afterimage model satisfies Section 2.3's naive model for any parameters in range."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from afterimage_video.errors import InputError
from afterimage_video.grid import Geometry
from afterimage_video.perception.model import (
    COMPILED_FROM_PIXELS,
    JITTER_RANGE,
    K_RANGE,
    SECONDS_RANGE,
    ModelParams,
    Timing,
    adaptation_weight,
    compiled_low_pass,
    gaussian_kernel,
    loop_pass,
    low_pass,
    onset,
    pair_percept,
    percept,
    pixels_per_degree,
)
from afterimage_video.rendering.images import cells_to_pixels
from afterimage_video.rendering.viewing import Viewing

# Display intensities: the 256 greys a display shows (the paper's finite I in [0, 1]).
grey = st.integers(0, 255).map(lambda value: value / 255)


@st.composite
def params(draw: st.DrawFn) -> ModelParams:
    return ModelParams(
        k=draw(st.floats(*K_RANGE)),
        jitter_degrees=draw(st.floats(*JITTER_RANGE)),
        build_seconds=draw(st.floats(*SECONDS_RANGE)),
        fade_seconds=draw(st.floats(*SECONDS_RANGE)),
    )


@st.composite
def timings(draw: st.DrawFn, model: ModelParams) -> Timing:
    """Any bias time; a percept taken while some of the adaptation is left: within 10 fade
    time constants (beyond them k w can fall below a float's precision at t, and the
    percept rounds to the trigger: the afterimage has faded)."""
    bias = draw(st.floats(0.5, 3600))
    latest = 10 * model.fade_seconds
    start = draw(st.floats(0, latest))
    end = draw(st.floats(start, latest))
    return Timing(bias, start, end)


@st.composite
def setups(draw: st.DrawFn) -> tuple[ModelParams, Timing]:
    model = draw(params())
    return model, draw(timings(model))


# A span of one denormal step (5e-324 s), whose ratio to the fade time underflows to 0.
SPAN_TOO_SHORT_TO_DIVIDE = (
    ModelParams(k=1.0, jitter_degrees=0.0, build_seconds=1.0, fade_seconds=2.0),
    Timing(bias_seconds=1.0, start=2.2250738585072014e-308, end=2.225073858507202e-308),
)


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(setups(), grey, grey)
@example(SPAN_TOO_SHORT_TO_DIVIDE, 0.0, 1 / 255)
def test_the_naive_model_holds_for_any_parameters(
    setup: tuple[ModelParams, Timing], b: float, t: float
) -> None:
    model, timing = setup
    f = pair_percept(b, t, model, timing)
    assert (f == t) == (b == t)  # b = t <=> f = t
    assert (f < t) == (b > t)  # b > t <=> f < t
    assert (f > t) == (b < t)  # b < t <=> f > t


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(setups(), grey, grey, grey)
def test_prop_1_for_any_parameters(
    setup: tuple[ModelParams, Timing], b1: float, b2: float, t: float
) -> None:
    model, timing = setup
    f1, f2 = pair_percept(b1, t, model, timing), pair_percept(b2, t, model, timing)
    assert (b1 > b2) == (f1 < f2)  # Prop. 1: b1 > b2 <=> f(b1, t) < f(b2, t)


@settings(max_examples=40, deadline=None)
@given(setups(), grey, grey)
def test_a_uniform_image_is_perceived_as_its_pair(
    setup: tuple[ModelParams, Timing], b: float, t: float
) -> None:
    model, timing = setup
    seen = percept(np.full((30, 40), b), np.full((30, 40), t), model, timing)
    assert np.allclose(seen, pair_percept(b, t, model, timing), rtol=0, atol=1e-12)


def test_a_square_s_centre_is_perceived_as_its_pair() -> None:
    """The jitter's low-pass (0.1 deg, 4 px) only reaches the squares' borders, m = 50."""
    geometry = Geometry(square=50)
    rng = np.random.default_rng(3)
    bias_cells = rng.choice([0.0, 1.0], size=(geometry.rows, geometry.columns))
    trigger_cells = rng.choice([0.25, 0.52], size=bias_cells.shape)
    bias = cells_to_pixels(bias_cells, geometry).astype(np.float64)
    trigger = cells_to_pixels(trigger_cells, geometry).astype(np.float64)
    seen = percept(bias, trigger, ModelParams(), Timing())
    x0, y0 = geometry.origin
    centre_y, centre_x = 25 - y0 + 50 * 3, 25 - x0 + 50 * 4
    b, t = bias[centre_y, centre_x], trigger[centre_y, centre_x]
    assert seen[centre_y, centre_x] == pytest.approx(pair_percept(b, t, ModelParams(), Timing()))


def test_the_percept_at_an_edge_is_between_its_neighbours() -> None:
    """Across a bias edge the adaptation changes smoothly: half way at the edge itself."""
    bias = np.zeros((20, 200))
    bias[:, 100:] = 1.0
    trigger = np.full_like(bias, 0.5)
    model = ModelParams(jitter_degrees=0.2)
    seen = percept(bias, trigger, model, Timing())
    dark_side, light_side = (
        pair_percept(0, 0.5, model, Timing()),
        pair_percept(1, 0.5, model, Timing()),
    )
    row = seen[10]
    assert row[0] == pytest.approx(dark_side) and row[-1] == pytest.approx(light_side)
    assert np.all(np.diff(row) <= 1e-12)  # falls monotonically from the dark bias to the light
    assert (row[99] + row[100]) / 2 == pytest.approx(0.5, abs=1e-9)


def test_the_adaptation_builds_up_with_the_bias_and_fades_with_the_trigger() -> None:
    model = ModelParams(build_seconds=10, fade_seconds=2)
    assert adaptation_weight(model, onset(20)) == pytest.approx(1 - math.exp(-2))
    assert adaptation_weight(model, onset(30)) > adaptation_weight(model, onset(20))
    assert adaptation_weight(model, onset(20, 2)) == pytest.approx((1 - math.exp(-2)) / math.e)
    # The span's weight is the mean of the instants' over it.
    times = np.linspace(0, 5, 5001)
    instants = [adaptation_weight(model, onset(20, s)) for s in times]
    mean = np.trapezoid(instants, times) / 5
    assert adaptation_weight(model, Timing(20, 0, 5)) == pytest.approx(mean, rel=1e-6)


def test_the_jitter_is_in_degrees_through_the_viewing_geometry() -> None:
    """The paper's display: 98 dpi from 60 cm; its 25-px square subtends about 0.62 deg."""
    ppd = pixels_per_degree()
    assert 25 / ppd == pytest.approx(Viewing(Fraction(98)).degrees(25), rel=1e-3)
    assert pixels_per_degree(Viewing(Fraction(196))) == pytest.approx(2 * ppd)
    assert pixels_per_degree(Viewing(Fraction(98), Fraction(120))) == pytest.approx(
        2 * ppd, rel=1e-4
    )
    # The default jitter is the spread of the paper's n = 13 px box blur: 13 / sqrt(12) px.
    assert ModelParams().jitter_degrees * ppd == pytest.approx(13 / math.sqrt(12), rel=0.1)


def test_the_low_pass_keeps_the_mean_and_a_uniform_image() -> None:
    kernel = gaussian_kernel(4.0)
    assert kernel.sum() == pytest.approx(1) and np.allclose(kernel, kernel[::-1])
    assert list(gaussian_kernel(0.0)) == [1.0]
    image = np.full((9, 11), 0.3)
    assert np.array_equal(low_pass(image, 2.5), image)
    spot = np.zeros((41, 41))
    spot[20, 20] = 1.0
    assert low_pass(spot, 3.0).sum() == pytest.approx(1.0)


def test_the_compiled_low_pass_of_large_images_is_the_same_blur() -> None:
    image = np.random.default_rng(5).random((300, 400))
    kernel = gaussian_kernel(4.04)
    by_loop = low_pass(image, 4.04)  # 120 000 pixels: the loop
    assert image.size < COMPILED_FROM_PIXELS
    assert np.abs(compiled_low_pass(image, kernel) - by_loop).max() < 1e-12
    uniform = np.full((1300, 1200), 0.3)  # over the threshold: the compiled blur
    assert uniform.size >= COMPILED_FROM_PIXELS
    blurred = low_pass(uniform, 4.04)
    assert np.ptp(blurred) == 0 and blurred[0, 0] == pytest.approx(0.3, abs=1e-15)


@pytest.mark.parametrize(
    "field, value",
    [
        ("k", 0.0),
        ("k", -1.0),
        ("k", math.nan),
        ("jitter_degrees", 5.0),
        ("build_seconds", 0.0),
        ("fade_seconds", math.inf),
    ],
)
def test_parameters_out_of_range_are_refused_by_name(field: str, value: float) -> None:
    with pytest.raises(InputError, match=field):
        ModelParams(**{field: value})


def test_timings_must_run_forward() -> None:
    with pytest.raises(InputError, match="timing"):
        Timing(20, 3, 1)
    with pytest.raises(InputError, match="timing"):
        Timing(0, 0, 5)


def test_images_of_two_sizes_are_refused() -> None:
    with pytest.raises(InputError, match="one size"):
        percept(np.zeros((2, 3)), np.zeros((3, 2)), ModelParams(), Timing())


@pytest.mark.parametrize(
    "rows, columns, square, offset",
    [(300, 400, 25, 0), (1300, 1200, 25, 7), (61, 83, 7, 3), (600, 800, 1, 0)],
)
def test_the_low_pass_of_an_image_of_cells_is_the_blur_of_every_pixel(
    rows: int, columns: int, square: int, offset: int
) -> None:
    cells = np.random.default_rng(6).random((rows // square + 2, columns // square + 2))
    blocks = np.repeat(np.repeat(cells, square, axis=0), square, axis=1)
    image = np.ascontiguousarray(blocks[offset : offset + rows, offset : offset + columns])
    kernel = gaussian_kernel(4.04)
    every_pixel = loop_pass(loop_pass(image, kernel, 0), kernel, 1)
    blurred = low_pass(image, 4.04)
    assert blurred.shape == image.shape
    assert np.abs(blurred - every_pixel).max() < 1e-12  # 1/510 would move a grey
    # Where the whole window lies inside one cell, the cell's value to the last digit.
    radius = len(kernel) // 2
    top = (square - offset) % square if offset else 0
    inside = slice(top + radius, top + square - radius)
    if square > 2 * radius:
        assert np.array_equal(blurred[inside, inside], image[inside, inside])


def test_the_low_pass_of_a_step_reaches_past_the_edges_as_the_edge_pixels() -> None:
    """The runs' blur repeats the edge pixels, as the loop's padding does."""
    image = np.zeros((40, 60))
    image[:, :3] = 1.0  # a run of columns at the very edge, narrower than the kernel
    image[37:, :] = 0.25
    kernel = gaussian_kernel(4.04)
    every_pixel = loop_pass(loop_pass(image, kernel, 0), kernel, 1)
    assert np.abs(low_pass(image, 4.04) - every_pixel).max() < 1e-12
