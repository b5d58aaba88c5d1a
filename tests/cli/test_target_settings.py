"""Target settings (--font, --letter-height, --offset, --text-level, --background-level, --fit,
--thresholds) apply to the targets of their kinds, a preset's too; one for no target is refused."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from errorlines import the_error_line
from PIL import Image
from shapes_helpers import DATA

from afterimage_video.cli.main import build_parser, main
from afterimage_video.cli.options.target import sequence_targets, targets_from_options
from afterimage_video.shapes.target import (
    GridTarget,
    ImageTarget,
    PatternTarget,
    SvgTarget,
    TargetSpec,
    TextTarget,
)

SMALL = ["--size", "200x160", "--square", "10", "--blur", "9"]


def settings_applied(preset: tuple[TargetSpec, ...], *options: str) -> tuple[TargetSpec, ...]:
    args = build_parser().parse_args(["render", *options])
    return sequence_targets(args, preset)


def manifest_targets(tmp_path: Path, *args: str | Path) -> list[np.ndarray]:
    out = tmp_path / "out.json"
    assert main(["render", *map(str, args), "-o", str(out)]) == 0
    return [np.array(grid) for grid in json.loads(out.read_text())["targets"]]


def width(grid: np.ndarray) -> int:
    """Columns from the first to the last cell at a2."""
    columns = np.nonzero((grid == 2).any(axis=0))[0]
    return int(columns.max() - columns.min() + 1)


def rows(grid: np.ndarray) -> int:
    return width(grid.T)


def refusal(capsys: pytest.CaptureFixture[str], tmp_path: Path, *args: str | Path) -> str:
    out = tmp_path / "refused.json"
    with pytest.raises(SystemExit) as exit_info:
        main(["render", *map(str, args), "-o", str(out)])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and not out.exists()
    return the_error_line(err)


PRESET_TEXT = (TextTarget("hello"), TextTarget("world", letter_height=8.0, level=1))
PRESET_SHAPES = (
    SvgTarget(Path("a.svg"), fit=12, offset=(1, 1)),
    ImageTarget(Path("b.png"), thresholds=(0.5,)),
    GridTarget(Path("c.txt"), background=2),
    PatternTarget("checkerboard", 2, symbol=SvgTarget(Path("s.svg"))),
    PatternTarget("stripes"),
)


@pytest.mark.parametrize(
    ("options", "expected"),
    [
        (
            ["--font", "f.ttf"],
            (TextTarget("hello", Path("f.ttf")), TextTarget("world", Path("f.ttf"), 8.0, 1)),
        ),
        (
            ["--letter-height", "6.5"],
            (TextTarget("hello", letter_height=6.5), TextTarget("world", None, 6.5, 1)),
        ),
        (
            ["--offset=-2,3"],
            (TextTarget("hello", offset=(-2, 3)), TextTarget("world", None, 8.0, 1, None, (-2, 3))),
        ),
        (
            ["--text-level", "2", "--background-level", "1"],
            (TextTarget("hello", level=2, background=1), TextTarget("world", None, 8.0, 2, 1)),
        ),
    ],
)
def test_text_settings_override_the_presets_text_targets(
    options: list[str], expected: tuple[TargetSpec, ...]
) -> None:
    assert settings_applied(PRESET_TEXT, *options) == expected


def test_shape_settings_override_the_presets_targets_of_their_kinds_and_only_those() -> None:
    svg, image, grid, symbol_pattern, stripes = settings_applied(
        PRESET_SHAPES, "--fit", "20", "--offset", "0,4", "--thresholds", "0.25"
    )
    assert svg == SvgTarget(Path("a.svg"), fit=20, offset=(0, 4))
    assert image == ImageTarget(Path("b.png"), fit=20, offset=(0, 4), thresholds=(0.25,))
    assert grid == GridTarget(Path("c.txt"), offset=(0, 4), background=2)
    # A pattern's symbol is placed by the settings of its kind; the pattern itself has none.
    assert symbol_pattern == PatternTarget(
        "checkerboard", 2, symbol=SvgTarget(Path("s.svg"), fit=20, offset=(0, 4))
    )
    assert stripes == PatternTarget("stripes")


def test_fit_grid_given_overrides_a_presets_fit() -> None:
    (svg, *_) = settings_applied(PRESET_SHAPES, "--fit", "grid")
    assert svg == SvgTarget(Path("a.svg"), fit=None, offset=(1, 1))


def test_background_level_is_not_a_symbols_background() -> None:
    _, _, grid, symbol_pattern, _ = settings_applied(PRESET_SHAPES, "--background-level", "1")
    assert grid == GridTarget(Path("c.txt"), background=1)
    assert symbol_pattern == PRESET_SHAPES[3]


def test_nothing_given_leaves_the_preset_as_it_is() -> None:
    assert settings_applied(PRESET_SHAPES) == PRESET_SHAPES


def test_command_line_targets_replace_the_presets_and_take_the_settings() -> None:
    targets = settings_applied(PRESET_SHAPES, "--text", "hi", "--letter-height", "4")
    assert targets == (TextTarget("hi", letter_height=4.0),)


def test_text_settings_without_a_preset() -> None:
    text = ["--text", "a", "--font", "f.ttf", "--letter-height", "7", "--offset", "2,1"]
    levels = ["--text-level", "1", "--background-level", "2"]
    args = build_parser().parse_args(["render", *text, *levels, "--pattern", "solid:1"])
    assert targets_from_options(args) == (
        TextTarget("a", Path("f.ttf"), 7.0, 1, 2, (2, 1)),
        PatternTarget("solid", levels=(1,)),
    )


def test_not_given_means_the_defaults() -> None:
    args = build_parser().parse_args(["render", "--text", "a", "--svg", "b.svg"])
    assert (args.letter_height, args.offset, args.fit, args.font) == (None, None, None, None)
    assert targets_from_options(args) == (TextTarget("a"), SvgTarget(Path("b.svg")))


# ---------------------------------------------------------------- end to end, the packaged preset


def test_offset_moves_the_packaged_presets_words(tmp_path: Path) -> None:
    plain = manifest_targets(tmp_path, "video-example-8-f6-hello-world")
    moved = manifest_targets(tmp_path, "video-example-8-f6-hello-world", "--offset", "0,5")
    for before, after in zip(plain, moved, strict=True):
        background = before[0, 0]
        # Five rows down: what was at row r is at row r + 5, and the top five rows are empty.
        np.testing.assert_array_equal(after[5:], before[:-5])
        assert (after[:5] == background).all() and (before[-5:] == background).all()


def test_text_and_background_levels_swap_the_packaged_presets_levels(tmp_path: Path) -> None:
    preset = "video-example-8-f6-hello-world"
    plain = manifest_targets(tmp_path, preset)
    # f6 has two levels; the word is at a2 on a1 unless told otherwise.
    swapped = manifest_targets(tmp_path, preset, "--text-level", "1", "--background-level", "2")
    for before, after in zip(plain, swapped, strict=True):
        assert set(np.unique(before)) == {1, 2}
        np.testing.assert_array_equal(after, 3 - before)


def test_font_and_letter_height_apply_to_the_packaged_presets_words(
    tmp_path: Path, block_font: Path
) -> None:
    options = ["--font", block_font, "--letter-height", "5"]
    from_preset = manifest_targets(tmp_path, "video-example-8-f6-hello-world", *options)
    from_words = manifest_targets(tmp_path, "--text", "hello", "--text", "world", *options)
    grid_font = manifest_targets(tmp_path, "video-example-8-f6-hello-world")
    for got, expected, unchanged in zip(from_preset, from_words, grid_font, strict=True):
        np.testing.assert_array_equal(got, expected)
        assert not np.array_equal(got, unchanged)


def test_fit_and_thresholds_apply_to_a_presets_svg_and_image(tmp_path: Path) -> None:
    (tmp_path / "fillrule.svg").write_bytes((DATA / "fillrule.svg").read_bytes())
    ramp = np.tile(np.linspace(0, 255, 40).astype(np.uint8), (20, 1))
    Image.fromarray(ramp).save(tmp_path / "ramp.png")
    preset = tmp_path / "shapes.toml"
    preset.write_text(
        'title = "shapes"\nrules = "f6"\nsize = "200x160"\nsquare = 10\nblur = 9\n'
        'targets = [{ svg = "fillrule.svg" }, { image = "ramp.png", fit = 10 }]\n'
    )
    plain_svg, plain_image = manifest_targets(tmp_path, preset)
    fitted_svg, fitted_image = manifest_targets(tmp_path, preset, "--fit", "8")
    # The drawing's white corner squares mark its ink box: 15 columns when it fits the grid
    # (16 x 12 cells inside the margin, 20 x 16 units), 8 at --fit 8; the ramp 10, then 8.
    assert (width(plain_svg), width(fitted_svg)) == (15, 8)
    assert (rows(plain_image), rows(fitted_image)) == (5, 4)
    # The ramp rises from black to white: a threshold of 0.75 leaves only its last quarter at a2.
    _, high = manifest_targets(tmp_path, preset, "--thresholds", "0.75")
    columns = np.nonzero((high == 2).any(axis=0))[0]
    ramp_columns = np.nonzero((plain_image == 2).any(axis=0))[0]
    assert 0 < len(columns) < len(ramp_columns) / 2 + 1
    assert columns.max() == ramp_columns.max()


# ------------------------------------------------------------ settings that would change nothing


@pytest.mark.parametrize(
    ("args", "option", "kinds"),
    [
        (["--text", "hi", "--fit", "10"], "--fit", "--svg and --image"),
        (["--svg", str(DATA / "fillrule.svg"), "--thresholds", "0.5"], "--thresholds", "--image"),
        (["--pattern", "checkerboard", "--offset", "1,1"], "--offset", "--text, --svg, --image"),
        (["--pattern", "checkerboard", "--font", "x.ttf"], "--font", "--text"),
        (["--grid", "g.txt", "--letter-height", "5"], "--letter-height", "--text"),
        (["--pattern", "stripes", "--text-level", "2"], "--text-level", "--text"),
        (["--pattern", "stripes", "--background-level", "2"], "--background-level", "--text,"),
        (["video-example-8-f6-hello-world", "--fit", "10"], "--fit", "--svg and --image"),
        (["video-example-1a-chequer-m50-sharp", "--offset", "0,1"], "--offset", "--text"),
        # Video Example II's symbol is an SVG, but a symbol's background is the pattern.
        (["video-example-2-f1-symbol-pattern", "--background-level", "2"], "--background", "--te"),
    ],
)
def test_a_setting_for_kinds_no_target_has_is_refused(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    args: list[str],
    option: str,
    kinds: str,
) -> None:
    line = refusal(capsys, tmp_path, *SMALL, *args)
    assert line.startswith(f"afterimage-video: error: {option}")
    assert f"applies to {kinds}" in line


def test_fit_reaches_a_packaged_presets_symbol(tmp_path: Path) -> None:
    preset = "video-example-2-f1-symbol-pattern"
    (plain,) = manifest_targets(tmp_path, preset)
    (small,) = manifest_targets(tmp_path, preset, "--fit", "6")
    assert not np.array_equal(plain, small)
