"""Font files: broken ones give one clear error, WOFF and WOFF2 are read, and a collection's
font is picked as FILE#N."""

from __future__ import annotations

import random
from pathlib import Path

import numpy as np
import pytest
from fontTools.ttLib import TTCollection, TTFont
from shapes_helpers import SMALL

from afterimage_video.errors import FontError, ShapeError
from afterimage_video.shapes.target import TextTarget, target_grid


def _grid(font: Path) -> np.ndarray:  # type: ignore[type-arg]
    return target_grid(TextTarget("ab", font, letter_height=5), SMALL, 2)


@pytest.mark.parametrize("flavor", ["woff", "woff2"])
def test_woff_and_woff2_fonts_draw_as_the_ttf_does(
    tmp_path: Path, block_font: Path, flavor: str
) -> None:
    font = TTFont(block_font)
    font.flavor = flavor
    web = tmp_path / f"blocks.{flavor}"
    font.save(web)
    assert web.read_bytes()[:4] == (b"wOFF" if flavor == "woff" else b"wOF2")
    np.testing.assert_array_equal(_grid(web), _grid(block_font))


def _collection(tmp_path: Path, block_font: Path) -> Path:
    collection = TTCollection()
    collection.fonts = [TTFont(block_font), TTFont(block_font)]
    path = tmp_path / "two.ttc"
    collection.save(path)
    return path


def test_a_collection_font_is_picked_by_its_number(tmp_path: Path, block_font: Path) -> None:
    path = _collection(tmp_path, block_font)
    np.testing.assert_array_equal(_grid(Path(f"{path}#1")), _grid(block_font))
    with pytest.raises(FontError) as raised:
        _grid(path)
    assert str(raised.value) == f"{path}: a collection of 2 fonts; pick one as {path}#0 to {path}#1"
    with pytest.raises(FontError, match=r": a collection of 2 fonts, #0 to #1; there is no #2$"):
        _grid(Path(f"{path}#2"))
    with pytest.raises(FontError, match=r"a single font, not a collection; give it without #1$"):
        _grid(Path(f"{block_font}#1"))


def test_a_collection_number_on_the_command_line(tmp_path: Path, block_font: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    path = _collection(tmp_path, block_font)
    argv = ("--letter-height", "5", "--size", "200x160", "--square", "10", "--blur", "1")
    status, _, err = run_cli(
        "render", "--text", "ab", "--font", f"{path}#0", *argv, "-o", tmp_path / "x.json"
    )
    assert status == 0, err


def test_a_truncated_font_is_one_error_naming_the_file(tmp_path: Path, block_font: Path) -> None:
    data = block_font.read_bytes()
    path = tmp_path / "cut.ttf"
    path.write_bytes(data[: len(data) * 2 // 3])
    with pytest.raises(FontError) as raised:
        _grid(path)
    assert str(raised.value).startswith(f"{path}: a damaged font: ")
    assert str(raised.value).endswith("; use an undamaged copy of the font")
    path.write_bytes(b"plain text, not a font at all\n")
    with pytest.raises(
        FontError, match=r"cut\.ttf: not a font file \(TTF, OTF, WOFF, WOFF2, TTC\)$"
    ):
        _grid(path)


def test_damaged_fonts_end_in_an_error_of_ours_never_another_exception(
    tmp_path: Path, block_font: Path
) -> None:
    data = block_font.read_bytes()
    rng = random.Random(15)
    outcomes = set()
    for trial in range(120):
        damaged = bytearray(data)
        if trial % 2:
            damaged = damaged[: rng.randrange(12, len(damaged))]
        else:
            for _ in range(8):
                damaged[rng.randrange(len(damaged))] = rng.randrange(256)
        path = tmp_path / f"{trial}.ttf"
        path.write_bytes(bytes(damaged))
        try:
            _grid(path)
            outcomes.add("drawn")
        except ShapeError:  # FontError, or a word the damaged metrics push off the grid
            outcomes.add("refused")
    assert "refused" in outcomes
