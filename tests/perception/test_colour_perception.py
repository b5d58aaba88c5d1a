"""The predicted afterimage and the audit of colour renders."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from afterimage_video.grid import Geometry
from afterimage_video.perception.colour import audit_colour, channel_fadings, colour_previews
from afterimage_video.perception.ocr import same_word, tesseract_path
from afterimage_video.perception.previews import Seconds
from afterimage_video.rendering.pipeline import RenderSettings, render
from afterimage_video.rules.colour import channel_rules
from afterimage_video.shapes.colour import TargetColours
from afterimage_video.shapes.target import GridTarget, ImageTarget, PatternTarget, TextTarget

PAPER = Seconds(20.0, (5.0,))


def centre_values(percept: np.ndarray[Any, Any], geometry: Geometry) -> np.ndarray[Any, Any]:
    """Each whole cell's percept at its centre, (rows, columns), NaN for cut cells."""
    m, (x0, y0) = geometry.square, geometry.origin
    ys = np.arange(geometry.rows) * m + y0 + m // 2
    xs = np.arange(geometry.columns) * m + x0 + m // 2
    values = np.full(geometry.shape, np.nan)
    inside_y = (np.arange(geometry.rows) * m + y0 >= 0) & (ys + m // 2 < geometry.height)
    inside_x = (np.arange(geometry.columns) * m + x0 >= 0) & (xs + m // 2 < geometry.width)
    values[np.ix_(inside_y, inside_x)] = percept[np.ix_(ys[inside_y], xs[inside_x])]
    return values


def test_the_predicted_afterimage_orders_every_channels_levels_as_its_target() -> None:
    # A stripe pattern of f3's three levels in red, f6's two in green and blue.
    settings = RenderSettings(
        targets=(PatternTarget("stripes", period=3, levels=(1, 2)),),
        colour=channel_rules("f3,f6,f6"),
        seed=3,
    )
    rendered = render(settings)
    percept = channel_fadings(rendered, PAPER, None, None)[0].at(0.0)
    geometry = settings.geometry
    for channel in range(3):
        seen = centre_values(percept[channel], geometry)
        ranks = rendered.targets[0][channel]
        means = [np.nanmean(seen[ranks == rank]) for rank in (1, 2)]
        assert means[0] < means[1]
        # Every a1 cell looks darker than every a2 cell, in this channel alone.
        assert np.nanmax(seen[ranks == 1]) < np.nanmin(seen[ranks == 2])


def test_f3s_three_levels_are_ordered_in_a_channel(tmp_path: Path) -> None:
    # A PNG of vertical bands: red 0, 128 and 255 (f3's a1, a2, a3), green and blue even.
    bands = np.zeros((30, 90, 3), dtype=np.uint8)
    bands[:, 30:60, 0], bands[:, 60:, 0] = 128, 255
    bands[..., 1] = 255
    Image.fromarray(bands).save(tmp_path / "bands.png")
    settings = RenderSettings(
        targets=(ImageTarget(tmp_path / "bands.png"),),
        colour=channel_rules("f3,f6,f6"),
        seed=4,
    )
    rendered = render(settings)
    seen = centre_values(
        channel_fadings(rendered, PAPER, None, None)[0].at(0.0)[0], settings.geometry
    )
    ranks = rendered.targets[0][0]
    assert set(np.unique(ranks)) == {1, 2, 3}
    highest = [np.nanmax(seen[ranks == r]) for r in (1, 2, 3)]
    lowest = [np.nanmin(seen[ranks == r]) for r in (1, 2, 3)]
    assert highest[0] < lowest[1] and highest[1] < lowest[2]


def test_the_colour_preview_shows_the_target_colours_hue() -> None:
    settings = RenderSettings(
        targets=(TextTarget("hello"),),
        colour=channel_rules("f6"),
        target_colours=TargetColours("cyan", "white"),
        seed=26,
    )
    rendered = render(settings)
    preview = colour_previews(rendered, PAPER)[0].astype(np.float64)
    word = np.kron(rendered.targets[0][0] == 1, np.ones((25, 25), dtype=bool))[:600, :800]
    inside, outside = preview[word].mean(axis=0), preview[~word].mean(axis=0)
    # Cyan against white: less red in the word, green and blue alike.
    assert inside[0] < outside[0] - 20
    assert abs(inside[1] - outside[1]) < 5 and abs(inside[2] - outside[2]) < 5


@pytest.mark.slow
def test_tesseract_reads_the_word_in_the_afterimage_alone_in_every_view() -> None:
    assert tesseract_path() is not None, "tesseract is needed (apt-get install tesseract-ocr)"
    settings = RenderSettings(
        targets=(TextTarget("hello"),),
        colour=channel_rules("f6"),
        target_colours=TargetColours("cyan", "white"),
        seed=26,
    )
    audit = audit_colour(render(settings), PAPER)
    verdict = audit.targets[0]
    assert audit.ocr == "used"
    after = verdict.images["afterimage"].views
    assert any(view.ocr is not None and same_word(view.ocr, "hello") for view in after.values())
    for image in ("bias", "trigger"):
        for name, view in verdict.images[image].views.items():
            assert view.ocr is not None and not same_word(view.ocr, "hello"), (image, name)
            assert not view.recognisable, (image, name)
    assert verdict.exclusive


def test_the_audit_finds_a_leak_in_luminance_that_no_channel_shows() -> None:
    # White on black with f6 everywhere: each channel's trigger leans lighter in the word;
    # luminance adds the three leanings up.
    settings = RenderSettings(
        targets=(TextTarget("hello"),),
        colour=channel_rules("f6"),
        target_colours=TargetColours("white", "black"),
        seed=1,
    )
    audit = audit_colour(render(settings), PAPER, ocr=False)
    trigger = audit.targets[0].images["trigger"].views
    channels = [trigger[name].score for name in ("red", "green", "blue")]
    assert trigger["luminance"].score > max(channels)


def test_a_bias_that_shows_the_target_is_found_in_its_channel() -> None:
    settings = RenderSettings(
        targets=(TextTarget("hello"),),
        colour=channel_rules("f1,f6,f6"),
        target_colours=TargetColours("white", "black"),
    )
    audit = audit_colour(render(settings), PAPER, ocr=False)
    verdict = audit.targets[0]
    assert verdict.leaking == ("bias",)
    assert "red" in verdict.images["bias"].seen_in


def test_the_preview_shows_a_colour_grids_and_a_colour_patterns_colours(tmp_path: Path) -> None:
    grid = tmp_path / "two.txt"
    grid.write_text("legend: r = red, c = cyan, . = background\n" + "rrrrrr....cccccc\n" * 8)
    targets = (
        GridTarget(grid),
        PatternTarget("checkerboard", period=4, colours=("red", "cyan")),
    )
    settings = RenderSettings(targets=targets, colour=channel_rules("f6"), seed=12)
    rendered = render(settings)
    for k, preview in enumerate(colour_previews(rendered, PAPER)):
        ranks = np.kron(rendered.targets[k][0], np.ones((25, 25), dtype=np.int64))[:600, :800]
        cyan = np.kron(rendered.targets[k][1] == 2, np.ones((25, 25), dtype=bool))[:600, :800]
        pixels = preview.astype(np.float64)
        red_cells, cyan_cells = pixels[ranks == 2].mean(axis=0), pixels[cyan].mean(axis=0)
        # Red where the target is red, green and blue where it is cyan: each channel its own.
        assert red_cells[0] > cyan_cells[0] + 20, k
        assert cyan_cells[1] > red_cells[1] + 20 and cyan_cells[2] > red_cells[2] + 20, k
