"""A card's text in any script the shipped text font draws, shaped, read back by tesseract;
a character no shipped font has is refused by name, before any work."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from errorlines import the_error_line
from PIL import Image

from afterimage_video.output.pictures.exhibition import card_image
from afterimage_video.rendering.images import Crosshair
from afterimage_video.shapes.text.lettering import (
    drawable,
    lettered_line,
    line_width,
    text_font,
    text_font_path,
)

FRENCH_GERMAN = "Fixez le centre: café, Größe"
SMALL = ["--size", "800x600", "--fps", "10", "--bias-seconds", "1", "--trigger-seconds", "1"]


def ocr(image: np.ndarray, languages: str = "eng+fra+deu") -> str:  # type: ignore[type-arg]
    tesseract = shutil.which("tesseract")
    assert tesseract is not None, "apt-get install tesseract-ocr tesseract-ocr-fra -deu"
    done = subprocess.run(
        [tesseract, "stdin", "stdout", "-l", languages, "--psm", "6"],
        input=_png(image),
        capture_output=True,
        check=True,
    )
    return done.stdout.decode("utf-8")


def _png(image: np.ndarray) -> bytes:  # type: ignore[type-arg]
    import io

    buffer = io.BytesIO()
    Image.fromarray(image).save(buffer, format="PNG")
    return buffer.getvalue()


def test_the_text_font_ships_with_its_licence() -> None:
    path = text_font_path()
    assert path.name == "DejaVuSans.ttf" and path.is_file()
    licence = (path.parent / "DejaVuSans-LICENSE.txt").read_text(encoding="utf-8")
    assert "Bitstream" in licence and "Permission is hereby granted" in licence
    # Every letter of the French and German card is in it, and none is a box (.notdef).
    assert all(ord(c) in text_font().characters for c in FRENCH_GERMAN)


@pytest.mark.slow
def test_accented_words_on_a_card_frame_read_back(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "card.gif"
    status, _, err = run_cli("render", "--text", "hi", "--card", FRENCH_GERMAN, *SMALL, "-o", out)
    assert status == 0, err
    with Image.open(out) as gif:  # the card is the GIF's first frame
        frame = np.asarray(gif.convert("RGB"))
    text_box = frame[150:280]  # the text, above the crosshair
    read = ocr(text_box)
    assert "café" in read and "Größe" in read and "Fixez le centre" in read, read


LAM, ALEF, BEH = "\u0644", "\u0627", "\u0628"


def test_arabic_on_a_card_is_joined_as_harfbuzz_shapes_it() -> None:
    # Shaped, lam and alef are one ligature, and beh joined to beh takes its narrow medial
    # form: each word is narrower than its letters' isolated forms side by side.
    assert line_width(LAM + ALEF, 40) < 0.6 * (line_width(LAM, 40) + line_width(ALEF, 40))
    assert line_width(BEH * 3, 40) < 0.6 * 3 * line_width(BEH, 40)
    drawn = lettered_line(LAM + ALEF, 40)
    assert drawn.coverage.max() > 0.9  # ink, anti-aliased to full cover in the strokes


def test_a_card_draws_its_text_in_greys_from_the_rest_to_the_ink_and_nothing_else() -> None:
    grey = 100  # a dark rest: the ink is white
    image = card_image("Größe", grey, (400, 300), Crosshair())
    above = image[: 300 // 2 - 25]  # above the crosshair: the text on the rest grey
    assert (above[..., 0] == above[..., 1]).all() and (above[..., 1] == above[..., 2]).all()
    values = np.unique(above)
    assert values.min() == grey and values.max() == 255  # the rest, and ink at full cover
    assert (above[:5] == grey).all()  # nothing near the top edge


@pytest.mark.parametrize(
    ("card", "named"),
    [
        ("Look: 漢字", "'漢' (U+6F22 CJK UNIFIED IDEOGRAPH-6F22)"),
        ("नमस्ते", "'न' (U+0928 DEVANAGARI LETTER NA)"),
        ("bell\x07", "'\\x07' (U+0007)"),
    ],
)
def test_a_character_no_shipped_font_has_is_refused_by_name(
    tmp_path: Path, run_cli, card: str, named: str
) -> None:  # type: ignore[no-untyped-def]
    status, _, err = run_cli("render", "--text", "hi", "--card", card, "-o", tmp_path / "x.mp4")
    assert status == 2
    line = the_error_line(err)
    assert line.startswith(
        f"afterimage-video: error: --card: no shipped font has a glyph for {named}"
    )
    assert "DejaVu Sans" in line
    assert os.listdir(tmp_path) == []


def test_a_playlist_card_no_font_draws_is_refused_naming_its_key(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    show = tmp_path / "show.toml"
    show.write_text('[[items]]\npreset = "experiment-hello-f6"\ncard = "开始"\n', encoding="utf-8")
    status, _, err = run_cli("playlist", show, "-o", tmp_path / "show.mp4")
    assert status == 2
    assert the_error_line(err).endswith(
        "key 'card': no shipped font has a glyph for '开' (U+5F00 CJK UNIFIED IDEOGRAPH-5F00);"
        " cards are lettered in DejaVu Sans, which draws Latin, Greek, Cyrillic, Armenian,"
        " Georgian, Hebrew and Arabic: give the card as a .png for other scripts"
    )
    assert sorted(os.listdir(tmp_path)) == ["show.toml"]


def test_a_label_shows_a_character_the_font_lacks_as_its_code_never_as_a_box() -> None:
    assert drawable("Größe 漢 \U0001f9e0 x") == "Größe \\u6f22 \\U0001f9e0 x"


@pytest.mark.slow
def test_sheet_titles_and_chart_labels_beyond_ascii_read_back(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    # The sheet's title names the rule set, the chart's first line the output file.
    rules = tmp_path / "rules.toml"
    rules.write_text('name = "Größe café"\npairs = [[1, 0.25, 1], [0, 0.25, 2]]\n')
    sheet = tmp_path / "sheet.png"
    argv = ["render", "--text", "hi", "--rules", rules, "--sheet", sheet, "--sheet-crop", "300x100"]
    assert run_cli(*argv)[0] == 0
    chart = tmp_path / "café.png"
    assert run_cli("chart", "-o", chart, "--size", "1280x720")[0] == 0
    with Image.open(sheet) as image:
        title = np.asarray(image.convert("RGB"))[:50, :500]
    with Image.open(chart) as image:
        top = np.asarray(image.convert("RGB"))[:30, :900]
    assert "Größe café" in ocr(np.repeat(np.repeat(title, 2, 0), 2, 1))
    assert "café.png" in ocr(255 - np.repeat(np.repeat(top, 2, 0), 2, 1))
