"""Panel labels of a contact sheet fit their panels: a narrow crop gets shorter labels,
never labels running into the next panel's."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import ImageFont

from afterimage_video.output.pictures.sheets import (
    GAP,
    LABEL_HEIGHT,
    MARGIN,
    TITLE_HEIGHT,
    SheetContent,
    contact_sheet,
    panel_label,
)


def flat(width: int, height: int, grey: int) -> np.ndarray:
    return np.full((height, width, 3), grey, dtype=np.uint8)


FONT = ImageFont.load_default(size=15)


@pytest.mark.parametrize(
    ("label", "room", "expected"),
    [
        ("trigger 2", 1000, "trigger 2"),
        ("trigger 2", FONT.getlength("trig. 2"), "trig. 2"),
        ("trigger 2", FONT.getlength("T2"), "T2"),
        ("target 12", FONT.getlength("A12"), "A12"),
        ("bias (the same image)", FONT.getlength("bias (same)"), "bias (same)"),
        ("bias (the same image)", FONT.getlength("bias"), "bias"),
        ("bias", FONT.getlength("B"), "B"),
        ("bias", FONT.getlength("B") - 1, ""),
    ],
)
def test_the_longest_form_that_fits(label: str, room: float, expected: str) -> None:
    assert panel_label(label, room, FONT) == expected


@pytest.mark.parametrize("crop", [(10, 10), (30, 20), (60, 40)])
def test_labels_never_reach_the_next_panels_label(crop: tuple[int, int]) -> None:
    image = flat(200, 100, 0)
    content = SheetContent(image, (image, image), (image, image), 2, "t")
    sheet = contact_sheet(content, crop=crop)
    width = crop[0]
    top = MARGIN + TITLE_HEIGHT
    for row in range(2):
        band = sheet[top : top + LABEL_HEIGHT]
        for column in (1, 2):
            # The next label starts here; the 3 columns before it are free of any ink.
            left = MARGIN + column * (width + 2 + GAP)
            assert (band[:, left - 3 : left] == 255).all(), (crop, row, column)
        top += LABEL_HEIGHT + crop[1] + 2 + 18  # the row's panels, then ROW_GAP
