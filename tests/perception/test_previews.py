"""The predicted afterimage of a render: at each trigger's onset, and fading."""

from __future__ import annotations

import numpy as np
import pytest
from videotools import away_from_crosshair, cell_centres

from afterimage_video.output.pictures.exhibition import card_image, rest_image
from afterimage_video.perception.fit import fit_rule_set
from afterimage_video.perception.model import onset, pair_percept
from afterimage_video.perception.previews import (
    BAND_PIXELS,
    BAND_ROWS,
    Afterimage,
    Fading,
    OnScreen,
    Seconds,
    previews,
    rule_set_params,
    seen_frames,
    shown_images,
)
from afterimage_video.rendering.images import draw_crosshair
from afterimage_video.rendering.pipeline import Rendered, RenderSettings, render
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS
from afterimage_video.shapes.target import TextTarget

PAPER_SECONDS = Seconds(20.0, (5.0,))


def rendered(word: str = "hello", rules: str = "f6", seed: int = 1, *more: str) -> Rendered:
    targets = tuple(TextTarget(w) for w in (word, *more))
    return render(RenderSettings(targets=targets, rules=BUILTIN_RULE_SETS[rules], seed=seed))


def test_a_preview_is_the_size_of_the_stills_with_the_crosshair() -> None:
    result = rendered()
    (preview,) = previews(result, PAPER_SECONDS)
    assert preview.shape == result.bias_image.shape and preview.dtype == np.uint8
    assert np.array_equal(draw_crosshair(preview, result.settings.crosshair), preview)
    cx, cy = result.settings.geometry.centre
    assert tuple(preview[cy, cx]) == result.settings.crosshair.hairline_colour


@pytest.mark.parametrize("rules", ["f3", "f4", "f6"])
def test_each_square_shows_its_pair_s_fitted_percept(rules: str) -> None:
    """At a square's centre the percept is t + k w (t - b) of its own pair, to a grey: the
    jitter's low-pass (4 px) barely reaches it from the neighbours."""
    result = rendered("light" if rules == "f3" else "hello", rules)
    (preview,) = previews(result, PAPER_SECONDS)
    geometry = result.settings.geometry
    rows, columns = away_from_crosshair(geometry, *cell_centres(geometry))
    params = fit_rule_set(BUILTIN_RULE_SETS[rules]).params
    shown = shown_images(result)
    for y in rows:
        for x in columns:
            b, t = shown.bias[y, x], shown.triggers[0][y, x]
            expected = min(max(pair_percept(b, t, params, onset(20)), 0), 1) * 255
            assert abs(int(preview[y, x, 0]) - expected) <= 1.5


def test_the_preview_shows_the_target_s_levels() -> None:
    """Every a2 square of f6's "hello" comes out lighter than every a1 square."""
    result = rendered()
    (preview,) = previews(result, PAPER_SECONDS)
    geometry = result.settings.geometry
    rows, columns = away_from_crosshair(geometry, *cell_centres(geometry))
    x0, y0 = geometry.origin
    grey = preview[np.ix_(rows, columns)][:, :, 0]
    ranks = result.targets[0][np.ix_((rows - y0) // 25, (columns - x0) // 25)]
    assert grey[ranks == 2].min() > grey[ranks == 1].max()


def test_the_afterimage_fades_towards_the_trigger() -> None:
    result = rendered()
    shown = shown_images(result)
    fading = Fading(shown, 0, rule_set_params(BUILTIN_RULE_SETS["f6"]), PAPER_SECONDS)
    distances = [np.abs(fading.at(s) - shown.triggers[0]).mean() for s in (0, 1, 2, 5)]
    assert distances == sorted(distances, reverse=True) and distances[-1] < distances[0] / 10
    # 20 s of bias, then 5 s of trigger, at 2 frames a second.
    screens = (OnScreen(result.bias_image, 40, adapts=True), OnScreen(result.trigger_images[0], 10))
    frames = list(seen_frames(result, screens, 2))
    assert len(frames) == 50 and all(frame is result.bias_image for frame in frames[:40])
    trigger = np.floor(shown.triggers[0] * 255 + 0.5)
    left = [np.abs(frame[:, :, 0] - trigger).mean() for frame in frames[40:]]
    assert left == sorted(left, reverse=True) and left[-1] < left[0] / 5
    (first,) = previews(result, PAPER_SECONDS)
    assert np.array_equal(frames[40], first)


def test_a_later_trigger_shows_a_weaker_afterimage() -> None:
    """Figure 11's "hello" then "world": the second trigger comes 1.5 s after the bias, when
    part of the adaptation has faded (Section 2.4.4)."""
    result = rendered("hello", "f6", 1, "world")
    seconds = Seconds(30.0, (1.5, 5.0))
    shown = shown_images(result)
    params = rule_set_params(BUILTIN_RULE_SETS["f6"])
    first = Fading(shown, 0, params, seconds).at(0) - shown.triggers[0]
    second = Fading(shown, 1, params, seconds).at(0) - shown.triggers[1]
    assert np.abs(second).mean() < 0.6 * np.abs(first).mean()
    assert len(previews(result, seconds)) == 2


def test_a_card_before_the_bias_shows_as_it_is_and_a_rest_after_it_carries_the_afterimage() -> None:
    """A card comes before any adaptation: the viewer sees it as it is. The rest after the
    triggers shows the bias's afterimage still fading, on the rest's grey (a negative of the
    bias: lighter where the bias was dark), until it is below half a grey level."""
    result = rendered()
    size, crosshair = (800, 600), result.settings.crosshair
    card = card_image(None, 120, size, crosshair)
    rest = rest_image(120, size, crosshair)
    screens = (
        OnScreen(card, 3),
        OnScreen(result.bias_image, 40, adapts=True),
        OnScreen(result.trigger_images[0], 10),
        OnScreen(rest, 30),
    )
    frames = list(seen_frames(result, screens, 2))
    assert len(frames) == 83 and all(frame is card for frame in frames[:3])
    on_rest = frames[53:]
    geometry = result.settings.geometry
    centres = np.ix_(*away_from_crosshair(geometry, *cell_centres(geometry)))
    bias, first = result.bias_image[centres][..., 0], on_rest[0][centres][..., 0]
    assert set(np.unique(bias)) == {0, 255}  # f6's two bias intensities
    assert (first[bias == 255] < 120).all() and (first[bias == 0] > 120).all()
    left = [np.abs(frame.astype(int) - rest).mean() for frame in on_rest]
    assert left == sorted(left, reverse=True) and left[0] > 1
    assert on_rest[-1] is rest  # 20 s after the bias: nothing of it is left to see


def test_an_image_shown_before_any_bias_is_seen_as_it_is() -> None:
    """Normal viewing, the experiment's control: the trigger before the bias has no afterimage."""
    result = rendered()
    trigger = result.trigger_images[0]
    screens = (OnScreen(trigger, 4), OnScreen(result.bias_image, 4, adapts=True))
    frames = list(seen_frames(result, screens, 2))
    assert all(frame is trigger for frame in frames[:4])
    assert all(frame is result.bias_image for frame in frames[4:])


def _percept_in_one_pass(image: np.ndarray, adapted: np.ndarray, weight: float) -> np.ndarray:
    """The percept as one whole-image formula: greys floor(t + 0.5 + w (t - 255 b~)) in single
    precision, clipped to 0..255."""
    grey = bool((image[..., 0] == image[..., 1]).all() and (image[..., 0] == image[..., 2]).all())
    shown = (image[..., 0] if grey else image).astype(np.float64)
    bias = adapted if grey else adapted[..., np.newaxis]
    difference = (shown - bias * 255).astype(np.float32)
    levels = difference * np.float32(weight) + (shown + 0.5).astype(np.float32)
    percept = np.clip(np.floor(levels), 0, 255).astype(np.uint8)
    return np.stack((percept,) * 3, axis=-1) if grey else percept


@pytest.mark.parametrize("colour", [False, True])
def test_a_large_percept_cut_into_bands_of_rows_is_the_whole_image_s_formula(colour: bool) -> None:
    # 1030 x 1100: over BAND_PIXELS, so two threads, and rows no whole number of BAND_ROWS.
    height, width = 1030, 1100
    assert height * width >= BAND_PIXELS and height % BAND_ROWS
    generator = np.random.default_rng(5)
    channels = generator.integers(0, 256, (height, width, 3 if colour else 1), dtype=np.uint8)
    image = np.ascontiguousarray(np.broadcast_to(channels, (height, width, 3)))
    adapted = generator.random((height, width))
    crosshair = RenderSettings(targets=(TextTarget("a"),)).crosshair
    expected = draw_crosshair(_percept_in_one_pass(image, adapted, 0.7), crosshair)
    assert np.array_equal(Afterimage(image, adapted, crosshair).at(0.7), expected)
