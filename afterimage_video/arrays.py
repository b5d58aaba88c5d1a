"""The array types the stages hand each other, named once for what they hold.

They are names for the type checker alone (numpy is imported for it only), so a
module that names an image type loads no numpy by doing so; at run time each is
the string it stands for.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, TypeAlias

if TYPE_CHECKING:
    import numpy as np

# An image, height x width x 3 (R, G, B), 0..255: the stills, every frame a writer codes.
RGB: TypeAlias = "np.ndarray[Any, np.dtype[np.uint8]]"
# One 8-bit channel, height x width: a grey image, a coverage raster of 0..255.
Grey: TypeAlias = "np.ndarray[Any, np.dtype[np.uint8]]"
# True or False for each pixel or cell: the cells a shape covers, the probe pixels.
Mask: TypeAlias = "np.ndarray[Any, np.dtype[np.bool_]]"
# A whole number for each cell: a target's afterimage ranks, indices into a rule set.
Grid: TypeAlias = "np.ndarray[Any, np.dtype[np.int64]]"
# Each channel's ranks of a colour target, channels x rows x columns (shapes/colour.py).
ColourGrid: TypeAlias = "np.ndarray[Any, np.dtype[np.int64]]"
# Intensities in 0..1 (0 black, 1 white) for each cell or pixel: what the rule sets give.
Intensities: TypeAlias = "np.ndarray[Any, np.dtype[np.float64]]"
# The share of each cell or pixel that a shape's ink covers, 0..1.
Coverage: TypeAlias = "np.ndarray[Any, np.dtype[np.float64]]"
# Any other float64 array: distances, weights, sums on the way to one of the above.
Floats: TypeAlias = "np.ndarray[Any, np.dtype[np.float64]]"

__all__ = ["RGB", "ColourGrid", "Coverage", "Floats", "Grey", "Grid", "Intensities", "Mask"]
