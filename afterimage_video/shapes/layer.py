"""What every shape source produces: a rank per cell, and which cells the shape itself covers.

The ranks are the target grid; `drawn` marks the cells that the shape's ink
(not its background) covers, which is what a symbol lays over a pattern and
what tells a shape too small to cover any cell.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from afterimage_video.arrays import Grid, Mask


@dataclass(frozen=True)
class Layer:
    """A shape on the grid: `ranks` (1..|A|) for every cell, `drawn` where the shape is."""

    ranks: Grid
    drawn: Mask
    notes: tuple[str, ...] = ()  # what the user should know: letters of a word drawn narrow


def uniform_level(ranks: Grid) -> int | None:
    """The one level of a grid whose cells are all alike, else None."""
    first = int(ranks.flat[0])
    return first if bool(np.all(ranks == first)) else None
