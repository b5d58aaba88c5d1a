"""Whether a word can still be read once it is cut into cells.

A thin font at a small letter height (DejaVu Sans ExtraLight at 6 cells) has
strokes much narrower than a cell; most cells its ink touches are covered less
than half and fall to the background, and "Hello" comes out as one cell. So
the word is measured on the target grid itself: which letters draw no cell at
all, and how many cells are drawn against the cells' worth of ink the glyphs
have. A word that loses a letter, or half its ink, gets a note with the advice.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from afterimage_video.arrays import Coverage, Mask
from afterimage_video.printable import word_shown

# Below this share of its ink drawn (cells drawn / cells' worth of ink), a word's strokes
# are mostly thinner than a cell.
LEAST_INK_DRAWN = 0.5


def vanished_letters(
    word: str,
    glyphs: tuple[tuple[str, float], ...],
    ink_box: Callable[[str], tuple[float, float, float, float] | None],
    origin: tuple[float, int],
    cells_per_unit: float,
    drawn: Mask,
) -> list[str]:
    """The letters whose ink spans no drawn cell. `origin` is (the ink box's left edge in
    font units, the grid column it lies on)."""
    xmin, left_cell = origin
    lost = []
    for character, (name, x) in zip(word, glyphs, strict=False):
        box = ink_box(name)
        if box is None:  # a space: no ink to lose
            continue
        first = left_cell + (x + box[0] - xmin) * cells_per_unit
        last = left_cell + (x + box[2] - xmin) * cells_per_unit
        columns = drawn[:, max(int(first), 0) : max(int(np.ceil(last)), int(first) + 1)]
        if not columns.any():
            lost.append(character)
    return lost


def legibility_note(
    word: str,
    letter_height: float,
    font_name: str,
    coverage: Coverage,
    drawn: Mask,
    lost: list[str],
) -> str | None:
    """A note for a word that lost letters or most of its ink on the grid, else None."""
    ink = float(coverage.sum())
    cells = int(drawn.sum())
    thin = ink > 0 and cells < LEAST_INK_DRAWN * ink
    if not lost and not thin:
        return None
    problems = []
    if lost:
        letters = ", ".join(repr(letter) for letter in lost)
        problems.append(f"{letters} draw{'s' if len(lost) == 1 else ''} no cell")
    if thin:
        drawn_cells = "1 cell is" if cells == 1 else f"{cells} cells are"
        problems.append(f"{drawn_cells} drawn for {ink:.1f} cells' worth of ink")
    return (
        f"text {word_shown(word)} may not be legible at letter height {letter_height:g} in"
        f" {font_name}: {'; '.join(problems)} (its strokes are thinner than a cell); use a"
        " larger --letter-height or a bolder font"
    )
