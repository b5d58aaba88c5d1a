"""The images a timeline shows: one place says what each name means and makes each image,
for every timeline the tool plans (cards, rests, several triggers, either order, plays)."""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest

from afterimage_video.grid import Geometry
from afterimage_video.output.pictures.exhibition import Exhibition, mean_grey
from afterimage_video.output.timing.shown import (
    ShownImage,
    item_name,
    sequence_images,
    shown_image,
    trigger_name,
)
from afterimage_video.output.timing.timeline import ORDERS, Timing, plan
from afterimage_video.output.writers.previews import first_play, timeline_seconds
from afterimage_video.rendering.pipeline import Rendered, RenderSettings, render
from afterimage_video.shapes.target import TextTarget


@pytest.mark.parametrize(
    ("name", "meaning"),
    [
        ("bias", ShownImage("bias")),
        ("trigger-1", ShownImage("trigger", trigger=1)),
        ("trigger-12", ShownImage("trigger", trigger=12)),
        ("rest", ShownImage("rest")),
        ("card", ShownImage("card")),
        ("chart", ShownImage("chart")),
        (item_name(3, "card"), ShownImage("card", item=3)),
        (item_name(2, trigger_name(4)), ShownImage("trigger", trigger=4, item=2)),
    ],
)
def test_each_name_says_what_it_shows(name: str, meaning: ShownImage) -> None:
    assert shown_image(name) == meaning
    assert meaning.adapts == (meaning.kind == "bias")


@pytest.mark.parametrize("name", ["trigger-", "trigger-0", "trigger-x", "rests", "item-/bias", ""])
def test_a_name_no_timeline_makes_is_a_bug_not_a_guess(name: str) -> None:
    with pytest.raises(ValueError, match="no timeline shows an image named"):
        shown_image(name)


TIMINGS = [
    Timing(
        fps=Fraction(5),
        bias_seconds=Fraction(2),
        trigger_seconds=(Fraction(1), Fraction(3, 5)),
        order=order,
        plays=plays,
        card_seconds=card,
        rest_seconds=rest,
    )
    for order, plays, card, rest in itertools.product(
        ORDERS, (1, 3), (None, Fraction(1, 5)), (None, Fraction(2))
    )
]


@pytest.fixture(scope="module")
def two_words() -> Rendered:
    targets = (TextTarget("hi"), TextTarget("ok"))
    return render(RenderSettings(targets=targets, geometry=Geometry(200, 120, 10), blur=5))


@pytest.mark.parametrize("timing", TIMINGS)
def test_every_timeline_s_images_are_made_and_timed(timing: Timing, two_words: Rendered) -> None:
    rendered = two_words
    planned = plan(timing, 2)
    timeline = planned.timeline
    images = sequence_images(rendered, timeline.images, Exhibition())
    assert set(timeline.images) <= set(images)
    for name in timeline.images:
        assert images[name].shape == (120, 200, 3)
    # The model's timing: the bias's and each trigger's seconds, whatever comes around them.
    seconds = timeline_seconds(timeline)
    assert seconds.bias == 2 and seconds.triggers == (1.0, 0.6)
    play = first_play(timeline, planned.plays)
    assert len(play) * planned.plays == len(timeline.segments)
    kinds = [shown_image(segment.image).kind for segment in play]
    assert kinds.count("bias") == 1 and kinds.count("trigger") == 2
    assert (kinds[0] == "card") == (timing.card_seconds is not None) == ("card" in kinds)
    assert (kinds[-1] == "rest") == (timing.rest_seconds is not None) == ("rest" in kinds)


def test_the_rest_and_the_card_are_the_last_trigger_s_mean_grey(two_words: Rendered) -> None:
    images = sequence_images(two_words, ("card", "rest"))
    grey = mean_grey(images["trigger-2"])
    assert images["rest"][0, 0].tolist() == [grey] * 3
    assert images["card"][0, 0].tolist() == [grey] * 3
    assert not np.array_equal(images["card"], images["rest"])  # the card has its text
    plain = sequence_images(two_words)
    assert set(plain) == {"bias", "trigger-1", "trigger-2"}
