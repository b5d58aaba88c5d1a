"""Colour renders: every channel is the grey method with its own rule set and choices.

The independence test is a real test of a null hypothesis: with the target drawn
anew for every seed, the correlation across seeds of a cell's bias with its target
is, for n seeds, close to normal with standard deviation 1/sqrt(n) when they are
independent. Every cell must stay within 5 standard deviations (over the 9 x 768
cell tests here a false alarm has a chance of about 1 in 250, and the seeds are
fixed, so the test is the same every run), and the squares must average 1 within
what a chi-square of that many degrees of freedom allows. The same test finds f1's
bias, which is the target's negative.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from afterimage_video.channels import cone_cube, from_display, to_display
from afterimage_video.errors import ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.rendering.colour import encode_channels
from afterimage_video.rendering.images import to_greys
from afterimage_video.rendering.pipeline import RenderSettings, render
from afterimage_video.rules.colour import ChannelRules, channel_rules
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS
from afterimage_video.shapes.colour import TargetColours
from afterimage_video.shapes.target import GridTarget, PatternTarget, SvgTarget, TextTarget

SEEDS = 400
GRID = (24, 32)


def correlations(x: np.ndarray[Any, Any], y: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    """Per cell, the correlation across the first axis (seeds) of x and y."""
    x = x - x.mean(axis=0)
    y = y - y.mean(axis=0)
    norm = np.sqrt((x * x).sum(axis=0) * (y * y).sum(axis=0))
    return np.asarray((x * y).sum(axis=0) / np.where(norm == 0, 1, norm))


def biases_for_random_targets(channels: ChannelRules) -> tuple[Any, Any]:
    """(targets, biases), each (seeds, 3, rows, columns): a fresh random target each seed."""
    rng = np.random.default_rng(2027)
    targets, biases = [], []
    for seed in range(SEEDS):
        target = np.stack(
            [rng.integers(1, levels + 1, size=GRID) for levels in channels.levels]
        ).astype(np.int64)
        bias, _ = encode_channels([target], channels, seed)
        targets.append(target)
        biases.append(bias)
    return np.array(targets, dtype=np.float64), np.array(biases)


def within_null(r: np.ndarray[Any, Any]) -> None:
    z = r * np.sqrt(SEEDS)
    assert np.abs(z).max() < 5.0
    # The mean of z^2 over k cells is chi-square(k)/k: mean 1, sd sqrt(2/k).
    k = z.size
    assert abs(float((z * z).mean()) - 1.0) < 5 * np.sqrt(2 / k)


def test_the_colour_bias_is_independent_of_the_target_in_every_channel() -> None:
    channels = channel_rules("f6,f2,f6")
    targets, biases = biases_for_random_targets(channels)
    for channel in range(3):
        within_null(correlations(targets[:, channel], biases[:, channel]))
        # Nor does a channel's bias tell another channel's target, or its bias.
        other = (channel + 1) % 3
        within_null(correlations(targets[:, other], biases[:, channel]))
        within_null(correlations(biases[:, other], biases[:, channel]))


def test_the_independence_test_finds_a_bias_that_shows_the_target() -> None:
    channels = ChannelRules(
        (BUILTIN_RULE_SETS["f1"], BUILTIN_RULE_SETS["f6"], BUILTIN_RULE_SETS["f6"])
    )
    targets, biases = biases_for_random_targets(channels)
    r = correlations(targets[:, 0], biases[:, 0])
    assert np.all(r < -0.99)  # f1's bias is the target's negative: b = 1 for a1, 0 for a2
    within_null(correlations(targets[:, 1], biases[:, 1]))


def word_render(rules: str = "f6,f2,f3", **colours: str) -> Any:
    settings = RenderSettings(
        targets=(TextTarget("hello"),),
        colour=channel_rules(rules),
        target_colours=TargetColours(**colours),
        seed=5,
    )
    return render(settings)


def test_each_channel_uses_only_its_own_rule_sets_pairs_and_shows_their_greys() -> None:
    rendered = word_render("f6,f2,f3", text="white", background="black")
    channels = rendered.settings.colour
    geometry = rendered.settings.geometry
    rows, columns = geometry.shape
    m, (x0, y0) = geometry.square, geometry.origin
    ys = np.arange(rows) * m + y0 + m // 2
    xs = np.arange(columns) * m + x0 + m // 2
    keep_y, keep_x = (ys >= 0) & (ys < geometry.height), (xs >= 0) & (xs < geometry.width)
    for channel, rules in enumerate(channels.rules):
        allowed = {(p.bias, p.trigger, p.rank) for p in rules.pairs}
        bias, trigger = rendered.bias[channel], rendered.triggers[0][channel]
        ranks = rendered.targets[0][channel]
        used = set(zip(bias.ravel(), trigger.ravel(), ranks.ravel(), strict=True))
        assert used <= allowed
        assert {rank for _, _, rank in used} == set(range(1, rules.levels + 1)) - (
            {2} if rules.levels == 3 else set()  # white and black use f3's a1 and a3 only
        )
        # The image's cell centres hold exactly this channel's greys (rgb basis).
        centres = rendered.bias_image[np.ix_(ys[keep_y], xs[keep_x])][..., channel]
        expected = to_greys(bias)[np.ix_(keep_y, keep_x)]
        crosshair = np.zeros_like(centres, dtype=bool)
        cy, cx = geometry.centre
        crosshair |= (np.abs(ys[keep_y] - cy)[:, None] <= 23) & (
            np.abs(xs[keep_x] - cx)[None] <= 23
        )
        assert np.array_equal(centres[~crosshair], expected[~crosshair])


def test_channel_seeds_are_independent_streams_and_the_grey_stream_is_the_seeds_own() -> None:
    rendered = word_render("f6")
    grey = render(RenderSettings(targets=(TextTarget("hello"),), seed=5))
    # Three channels with one rule set and one target still make three different biases.
    assert not np.array_equal(rendered.bias[0], rendered.bias[1])
    assert not np.array_equal(rendered.bias[1], rendered.bias[2])
    assert not any(np.array_equal(grey.bias, rendered.bias[c]) for c in range(3))
    again = word_render("f6")
    assert np.array_equal(again.bias_image, rendered.bias_image)
    assert np.array_equal(again.trigger_images[0], rendered.trigger_images[0])


def test_target_images_show_the_reachable_colours() -> None:
    rendered = word_render("f6", text="orange", background="#102030")
    colours = {tuple(c) for c in rendered.target_images[0].reshape(-1, 3).tolist()}
    assert colours == {(255, 255, 0), (0, 0, 0)}  # orange to yellow, #102030 to black
    notes = " ".join(rendered.notes)
    assert "the text colour #ffa500 is shown as yellow (#ffff00)" in notes
    assert "the background colour #102030 is shown as black (#000000)" in notes


def test_colours_that_become_one_are_named_and_a_word_on_its_own_colour_is_refused() -> None:
    with pytest.raises(ShapeError, match="both become black"):
        word_render("f6", text="#200000", background="black")


def test_three_levels_in_a_channel_reach_its_middle_level() -> None:
    rendered = word_render("f3,f6,f6", text="#808080", background="black")
    assert set(np.unique(rendered.targets[0][0])) == {1, 2}


def test_the_cone_cube_is_inside_the_gamut_and_the_lms_basis_goes_both_ways() -> None:
    low, high = cone_cube()
    assert 0.4 < low < 0.5 < high < 0.6
    corners = np.array(np.meshgrid([0.0, 1.0], [0.0, 1.0], [0.0, 1.0])).reshape(3, -1)
    shown = to_display(corners, "lms")
    assert shown.min() >= 0 and shown.max() <= 1
    back = from_display(shown, "lms")
    assert np.allclose(back, corners, atol=1e-6)
    # L and M isolating corners move L and M alone: their other cones stay put.
    inside = np.array([[0.25], [0.5], [0.75]])
    assert np.allclose(from_display(to_display(inside, "lms"), "lms"), inside)


def test_an_lms_render_draws_cone_colours() -> None:
    settings = RenderSettings(
        targets=(TextTarget("hi"),),
        colour=channel_rules("f6", "lms"),
        target_colours=TargetColours("white", "black"),
        geometry=Geometry(400, 300, 25),
    )
    rendered = render(settings)
    cells = np.unique(rendered.bias_image.reshape(-1, 3), axis=0)
    # Eight cone combinations (and the crosshair's black and green) in the bias.
    assert 8 <= len(cells) <= 10
    assert len({tuple(c) for c in rendered.target_images[0].reshape(-1, 3).tolist()}) == 2


def test_an_svgs_fills_take_their_colours_and_merged_ones_are_named(tmp_path: Path) -> None:
    drawing = tmp_path / "two.svg"
    drawing.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 40 30">'
        '<rect width="40" height="30" fill="#000000"/>'
        '<rect x="4" y="4" width="14" height="22" fill="#ff8000"/>'
        '<rect x="22" y="4" width="14" height="22" fill="yellow"/></svg>'
    )
    settings = RenderSettings(targets=(SvgTarget(drawing),), colour=channel_rules("f6"))
    rendered = render(settings)
    colours = {tuple(c) for c in rendered.target_images[0].reshape(-1, 3).tolist()}
    assert colours == {(0, 0, 0), (255, 255, 0)}
    assert any(
        "#ff8000 and yellow (#ffff00) are all shown as yellow (#ffff00)" in note
        for note in rendered.notes
    )


COLOUR_GRID = (
    "legend: r = #ff0000, c = #00ffff, o = rgb(255, 160, 0), 2 = 2, . = background\n"
    "........\n"
    ".rrrccc.\n"
    ".rrrccc.\n"
    ".ooo222.\n"
    "........\n"
)


def grid_cells(rendered: Any, block: tuple[int, int]) -> Any:
    """Each channel's ranks of the grid's block of cells, centred as the grid places it."""
    geometry = rendered.settings.geometry
    rows, columns = block
    top, left = geometry.rows_above - rows // 2, geometry.columns_left - columns // 2
    return rendered.targets[0][:, top : top + rows, left : left + columns]


def test_a_grids_colours_take_each_channels_nearest_level_and_its_levels_every_channel(
    tmp_path: Path,
) -> None:
    path = tmp_path / "colours.txt"
    path.write_text(COLOUR_GRID)
    settings = RenderSettings(targets=(GridTarget(path),), colour=channel_rules("f3,f6,f6"), seed=2)
    rendered = render(settings)
    cells = grid_cells(rendered, (5, 8))
    # Red #ff0000: f3's a3 in red, a1 in green and blue; cyan the other way round; orange
    # (255, 160, 0) is a3, a2, a1; the level 2 is a2 in every channel; the rest black.
    expected = {(1, 1): (3, 1, 1), (1, 4): (1, 2, 2), (3, 1): (3, 2, 1), (3, 4): (2, 2, 2)}
    for (row, column), ranks in expected.items():
        assert tuple(cells[:, row, column]) == ranks
    assert tuple(cells[:, 0, 0]) == (1, 1, 1)
    assert set(np.unique(rendered.targets[0][:, :, :1])) == {1}  # black around the block
    colours = {tuple(c) for c in rendered.target_images[0].reshape(-1, 3).tolist()}
    assert colours == {(0, 0, 0), (255, 0, 0), (0, 255, 255), (255, 255, 0), (128, 255, 255)}
    assert any("'o' = #ffa000 is shown as yellow (#ffff00)" in note for note in rendered.notes), (
        rendered.notes
    )


def test_a_grid_lies_on_the_background_colour_or_its_background_level(tmp_path: Path) -> None:
    path = tmp_path / "colours.txt"
    path.write_text(COLOUR_GRID)
    on_white = render(
        RenderSettings(
            targets=(GridTarget(path),),
            colour=channel_rules("f6"),
            target_colours=TargetColours(background="white"),
        )
    )
    assert tuple(grid_cells(on_white, (5, 8))[:, 0, 0]) == (2, 2, 2)
    assert tuple(on_white.targets[0][:, 0, 0]) == (2, 2, 2)
    at_level = render(
        RenderSettings(targets=(GridTarget(path, background=2),), colour=channel_rules("f6"))
    )
    assert np.array_equal(at_level.targets[0], on_white.targets[0])
    with pytest.raises(ShapeError, match=r"both the background level 2 .* and --background-colour"):
        render(
            RenderSettings(
                targets=(GridTarget(path, background=2),),
                colour=channel_rules("f6"),
                target_colours=TargetColours(background="white"),
            )
        )
    path.write_text("legend: r = #ff0000, . = background\n..r..\n")
    with pytest.raises(ShapeError, match=r"every cell is red .*the background's colour"):
        render(
            RenderSettings(
                targets=(GridTarget(path),),
                colour=channel_rules("f6"),
                target_colours=TargetColours(background="#f00"),
            )
        )


def test_a_grid_of_levels_in_colour_is_as_it_was(tmp_path: Path) -> None:
    path = tmp_path / "levels.txt"
    path.write_text("..2..\n.222.\n..2..\n")
    rendered = render(RenderSettings(targets=(GridTarget(path),), colour=channel_rules("f6")))
    grey = render(RenderSettings(targets=(GridTarget(path),)))
    assert all(np.array_equal(rendered.targets[0][c], grey.targets[0]) for c in range(3))
    # A level is every channel's: f3's a3 in red alone is refused, as it was.
    three = GridTarget(path, legend=(("2", 3), (".", "background")))
    with pytest.raises(
        ShapeError, match=r"line 1, column 3: '2' stands for level 3, outside 1\.\.2"
    ):
        render(RenderSettings(targets=(three,), colour=channel_rules("f3,f6,f6")))


def test_in_grey_a_grids_and_a_patterns_colours_pick_levels_by_lightness_as_svg_fills(
    tmp_path: Path,
) -> None:
    # f3 in grey: red (lightness 0.21) is a1, #777777 (0.47) a2, cyan (0.79) a3, as an SVG's
    # fills of those colours are.
    path = tmp_path / "colours.txt"
    path.write_text("legend: r = red, g = #777777, c = cyan, . = background\nrgc\n")
    grey = render(RenderSettings(targets=(GridTarget(path),), rules=BUILTIN_RULE_SETS["f3"]))
    geometry = grey.settings.geometry
    row, left = geometry.rows_above, geometry.columns_left - 1
    assert grey.targets[0][row, left : left + 3].tolist() == [1, 2, 3]
    drawing = tmp_path / "three.svg"
    drawing.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 30 10"><rect width="10"'
        ' height="10" fill="red"/><rect x="10" width="10" height="10" fill="#777777"/>'
        '<rect x="20" width="10" height="10" fill="cyan"/></svg>'
    )
    svg = render(RenderSettings(targets=(SvgTarget(drawing),), rules=BUILTIN_RULE_SETS["f3"]))
    assert set(np.unique(svg.targets[0])) == {1, 2, 3}
    pattern = PatternTarget("stripes", colours=("cyan", "#777777", "red"))
    stripes = render(RenderSettings(targets=(pattern,), rules=BUILTIN_RULE_SETS["f3"]))
    columns = geometry.columns_left
    assert stripes.targets[0][0, columns : columns + 3].tolist() == [3, 2, 1]


def test_a_colour_pattern_cycles_through_its_colours_in_every_channel() -> None:
    pattern = PatternTarget("checkerboard", period=2, colours=("red", "#00ffff"))
    rendered = render(RenderSettings(targets=(pattern,), colour=channel_rules("f6"), seed=8))
    geometry = rendered.settings.geometry
    rows = np.arange(geometry.rows)[:, None] - geometry.rows_above
    columns = np.arange(geometry.columns)[None, :] - geometry.columns_left
    red = (rows // 2 + columns // 2) % 2 == 0
    ranks = rendered.targets[0]
    assert np.array_equal(ranks[0], np.where(red, 2, 1))
    assert np.array_equal(ranks[1], np.where(red, 1, 2)) and np.array_equal(ranks[2], ranks[1])
    again = render(RenderSettings(targets=(pattern,), colour=channel_rules("f6"), seed=8))
    assert np.array_equal(again.bias_image, rendered.bias_image)
    assert np.array_equal(again.trigger_images[0], rendered.trigger_images[0])
    merged = PatternTarget("stripes", colours=("orange", "yellow", "black"))
    notes = " ".join(render(RenderSettings(targets=(merged,), colour=channel_rules("f6"))).notes)
    assert "pattern stripes: #ffa500 and yellow (#ffff00) are all shown as yellow" in notes


def test_a_colour_grid_symbol_keeps_its_colours_over_a_colour_pattern(tmp_path: Path) -> None:
    path = tmp_path / "symbol.txt"
    path.write_text("legend: b = blue, . = background\nb.b\n")
    pattern = PatternTarget("solid", colours=("yellow",), symbol=GridTarget(path))
    rendered = render(RenderSettings(targets=(pattern,), colour=channel_rules("f6")))
    geometry = rendered.settings.geometry
    row, left = geometry.rows_above, geometry.columns_left - 1
    cells = rendered.targets[0][:, row, left : left + 3]
    assert cells.T.tolist() == [[1, 1, 2], [2, 2, 1], [1, 1, 2]]  # blue, yellow, blue
    assert tuple(rendered.targets[0][:, 0, 0]) == (2, 2, 1)


def test_a_word_or_a_drawing_as_a_symbol_keeps_its_colours_over_a_colour_pattern(
    tmp_path: Path,
) -> None:
    """The word in --text-colour, a drawing in its fills, each laid over the pattern's
    colours as a grid symbol is; a word's cells are those of the same word drawn alone."""
    pattern = PatternTarget("solid", colours=("yellow",), symbol=TextTarget("hi"))
    on_blue = TargetColours(text="blue")
    rendered = render(
        RenderSettings(targets=(pattern,), colour=channel_rules("f6"), target_colours=on_blue)
    )
    alone = render(RenderSettings(targets=(TextTarget("hi"),), colour=channel_rules("f6")))
    word = alone.targets[0][0] == 2  # white on black: the word's cells in every channel
    ranks = rendered.targets[0]
    assert word.any() and not word.all()
    for channel, (inside, outside) in enumerate([(1, 2), (1, 2), (2, 1)]):  # blue on yellow
        assert np.array_equal(ranks[channel], np.where(word, inside, outside)), channel
    drawing = tmp_path / "dot.svg"
    drawing.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">'
        '<rect x="3" y="3" width="4" height="4" fill="red"/></svg>'
    )
    dotted = PatternTarget("solid", colours=("cyan",), symbol=SvgTarget(drawing))
    ranks = render(RenderSettings(targets=(dotted,), colour=channel_rules("f6"))).targets[0]
    red = (ranks[0] == 2) & (ranks[1] == 1) & (ranks[2] == 1)
    cyan = (ranks[0] == 1) & (ranks[1] == 2) & (ranks[2] == 2)
    assert red.any() and cyan.any() and (red | cyan).all()
