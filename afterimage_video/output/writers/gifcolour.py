"""A colour render's GIF frames: 256 colours, the cell centres' and the crosshair's exact.

A grey trigger's blur needs at most the 256 greys and the crosshair's two
colours, and :func:`gif.fit_images` merges the few least-used greys one by one.
A colour trigger blurs three channels at once, and its edges hold tens of
thousands of colours: here the palette is every colour an exact pixel holds
(cell centres, crosshair), then the most-used other colours up to 256, and
every other pixel takes its nearest palette colour (by the largest channel
difference, as in grey). The note and the manifest say how many colours were
merged, how many pixels moved and by how much at most; the manifest lists the
most-used merges (:data:`LISTED_MERGES`) and counts the rest.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from afterimage_video.arrays import RGB, Mask
from afterimage_video.output.writers.gif import (
    MAX_COLOURS,
    ColourMerge,
    Paletted,
    _exact_colours,
    _packed,
    _rgb,
    _unpacked,
    paletted,
)

LISTED_MERGES = 64
CHUNK = 4096  # colours compared with the palette at once


class ManyMerges(ColourMerge):
    """A merge of many colours: the manifest lists the most-used ones and counts them all."""

    def manifest_entry(self) -> dict[str, Any]:
        entry = super().manifest_entry()
        entry["merged"] = entry["merged"][:LISTED_MERGES]
        entry["merged_count"] = len(self.merged)
        return entry


def _nearest(colours: np.ndarray[Any, Any], palette: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
    """For each colour (packed), the palette colour (packed) nearest by the largest channel
    difference, ties to the lower palette colour."""
    shades = _unpacked(palette).astype(np.int16)
    found = np.empty(len(colours), dtype=np.uint32)
    for start in range(0, len(colours), CHUNK):
        chunk = _unpacked(colours[start : start + CHUNK]).astype(np.int16)
        distance = np.abs(chunk[:, None, :] - shades[None, :, :]).max(axis=2)
        found[start : start + CHUNK] = palette[np.argmin(distance, axis=1)]
    return found


def fit_colour_palette(image: RGB, exact: Mask) -> tuple[Paletted, ColourMerge | None]:
    """The image as a GIF frame of at most 256 colours (see module doc); None: it fitted."""
    frame = paletted(image)
    if frame is not None:
        return frame, None
    packed = _packed(image)
    colours, counts = np.unique(packed, return_counts=True)
    kept = _exact_colours(packed, exact)
    order = np.argsort(-counts, kind="stable")
    free = [int(c) for c in colours[order] if int(c) not in kept]
    palette = np.array(sorted(kept | set(free[: MAX_COLOURS - len(kept)])), dtype=np.uint32)
    others = np.setdiff1d(colours, palette)
    into = _nearest(others, palette)
    position = np.searchsorted(colours, others)
    moved_counts = counts[position]
    order_moved = np.argsort(-moved_counts, kind="stable")
    merged = tuple((_rgb(int(others[i])), _rgb(int(into[i]))) for i in order_moved)
    change = np.abs(_unpacked(others).astype(np.int16) - _unpacked(into).astype(np.int16))
    lookup = np.searchsorted(palette, palette)  # identity, for kept colours
    index_of = np.empty(len(colours), dtype=np.uint8)
    index_of[np.searchsorted(colours, palette)] = lookup
    index_of[position] = np.searchsorted(palette, into)
    indices = index_of[np.searchsorted(colours, packed)].astype(np.uint8)
    merge = ManyMerges(merged, int(moved_counts.sum()), int(change.max()))
    return Paletted(palette, indices), merge


def fit_colour_images(
    images: Mapping[str, RGB], exact: Mask
) -> tuple[dict[str, Paletted], dict[str, ColourMerge]]:
    """Every image as a GIF frame, and the merges made where one had too many colours."""
    frames: dict[str, Paletted] = {}
    merges: dict[str, ColourMerge] = {}
    for name, image in images.items():
        frames[name], merge = fit_colour_palette(image, exact)
        if merge is not None:
            merges[name] = merge
    return frames, merges
