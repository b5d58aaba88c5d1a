"""Multi-level text: a word at one level on a background at another, e.g. with f3.

The font is built here (shapes_helpers.bars_font): 'I' is a 2 x 10-cell bar, so
"II" covers columns 8, 9 and 11, 12 of rows 3..12 on the 20 x 16 grid (5 cells
wide from column 10 - 5 // 2 = 8, 10 rows from row 8 - 5 = 3), by hand.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from shapes_helpers import SMALL, bars_font

from afterimage_video.cli.main import main
from afterimage_video.errors import FitError, ShapeError
from afterimage_video.rendering.pipeline import RenderSettings, render
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS
from afterimage_video.sequences.entries import target_from_entry
from afterimage_video.shapes.target import TextTarget, target_grid


@pytest.fixture(scope="module")
def font(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return bars_font(tmp_path_factory.mktemp("font") / "bars.ttf")


def word_cells(level: int, background: int, offset: tuple[int, int] = (0, 0)) -> np.ndarray:
    grid = np.full(SMALL.shape, background)
    top, left = 3 + offset[1], 8 + offset[0]
    grid[top : top + 10, [left, left + 1, left + 3, left + 4]] = level
    return grid


@pytest.mark.parametrize(("level", "background"), [(3, 2), (2, 3), (1, 3), (3, 1)])
def test_word_and_background_levels_with_f3(font: Path, level: int, background: int) -> None:
    spec = TextTarget("II", font, 10, level=level, background=background)
    f3 = BUILTIN_RULE_SETS["f3"]
    rendered = render(RenderSettings(targets=(spec,), rules=f3, geometry=SMALL, blur=9))
    np.testing.assert_array_equal(rendered.targets[0], word_cells(level, background))
    # Every cell's (bias, trigger) is a pair of f3 that produces that cell's level.
    produces = {(pair.bias, pair.trigger): pair.rank for pair in f3.pairs}
    pairs = zip(rendered.bias.flat, rendered.triggers[0].flat, strict=True)
    levels = np.array([produces[(b, t)] for b, t in pairs]).reshape(SMALL.shape)
    np.testing.assert_array_equal(levels, word_cells(level, background))


def test_defaults_are_lightest_on_darkest(font: Path) -> None:
    grid = target_grid(TextTarget("II", font), SMALL, 3)
    np.testing.assert_array_equal(grid, word_cells(3, 1))


def test_offset_moves_the_word(font: Path) -> None:
    grid = target_grid(TextTarget("II", font, offset=(4, -3)), SMALL, 2)
    np.testing.assert_array_equal(grid, word_cells(2, 1, (4, -3)))


def test_offset_off_the_grid_is_refused(font: Path) -> None:
    with pytest.raises(FitError, match=r"reaches past the grid.*--offset"):
        target_grid(TextTarget("II", font, offset=(0, 4)), SMALL, 2)


@pytest.mark.parametrize(
    ("level", "background", "match"),
    [(2, 2, "both at level 2"), (4, 1, "level 4 is outside 1..3"), (3, 0, "background level 0")],
)
def test_bad_levels(font: Path, level: int, background: int, match: str) -> None:
    with pytest.raises(ShapeError, match=match):
        target_grid(TextTarget("II", font, level=level, background=background), SMALL, 3)


def test_levels_from_a_preset_entry(font: Path) -> None:
    table = {"text": "II", "font": font.name, "level": 2, "background": 3}
    spec = target_from_entry(table, "p.toml: targets[1]", font.parent)
    np.testing.assert_array_equal(target_grid(spec, SMALL, 3), word_cells(2, 3))


@pytest.mark.slow
def test_levels_from_the_command_line(font: Path, tmp_path: Path) -> None:
    out = tmp_path / "out.mp4"
    common = ["render", "--font", str(font), "--rules", "f3", "--size", "200x160"]
    common += ["--square", "10", "--blur", "9", "-o", str(out)]
    assert main([*common, "--text", "II", "--text-level", "3", "--background-level", "2"]) == 0
    manifest = json.loads(out.with_suffix(".json").read_text(encoding="utf-8"))
    np.testing.assert_array_equal(manifest["targets"][0], word_cells(3, 2))
    assert main([*common, "--text", "II", "--text-level", "2", "--background-level", "3"]) == 0
    manifest = json.loads(out.with_suffix(".json").read_text(encoding="utf-8"))
    np.testing.assert_array_equal(manifest["targets"][0], word_cells(2, 3))
