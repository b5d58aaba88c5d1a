"""Colours and greys to afterimage levels.

Lightness is the Rec. 709 luma of the gamma-encoded sRGB values,
0.2126 R' + 0.7152 G' + 0.0722 B', on a 0..1 scale: for a grey it is simply
its 8-bit value / 255, the number an image editor shows, and colours weigh in
by the eye's sensitivity to them. Level r of |A| stands for the lightness
(r - 1) / (|A| - 1), the grey a target image shows it as; a lightness picks
the nearest such level, a tie going to the lighter one. Given thresholds
t_1 < ... < t_(|A|-1) instead, a lightness below t_1 is a_1, from t_1 up to
t_2 it is a_2, and so on.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from afterimage_video.arrays import Floats, Grid

REC709 = (0.2126, 0.7152, 0.0722)


def rgb_lightness(red: float, green: float, blue: float) -> float:
    """Lightness of an sRGB colour given as 0..255 values."""
    if red == green == blue:
        return float(red) / 255.0  # exactly, where the weights' sum would round below 1
    weighted = REC709[0] * red + REC709[1] * green + REC709[2] * blue
    return float(weighted) / 255.0


def pixel_lightness(rgb: Floats) -> Floats:
    """Lightness of an (..., 3) array of 0..1 sRGB values; greys keep their value exactly."""
    weighted = rgb @ np.array(REC709)
    grey = (rgb[..., 0] == rgb[..., 1]) & (rgb[..., 1] == rgb[..., 2])
    return np.asarray(np.where(grey, rgb[..., 0], weighted), dtype=np.float64)


def level_lightness(level: int, levels: int) -> float:
    """The lightness that level `level` of `levels` stands for: a_1 black, a_|A| white."""
    return (level - 1) / (levels - 1)


def nearest_levels(lightness: Floats, levels: int) -> Grid:
    """Every lightness to its nearest level (1..levels); halves go to the lighter level."""
    steps = np.floor(np.clip(lightness, 0.0, 1.0) * (levels - 1) + 0.5 + 1e-9)
    levels_found: Grid = (np.clip(steps, 0, levels - 1) + 1).astype(np.int64)
    return levels_found


def nearest_level(lightness: float, levels: int) -> int:
    """One lightness to its nearest level, by the same rule as `nearest_levels`."""
    step = math.floor(min(max(lightness, 0.0), 1.0) * (levels - 1) + 0.5 + 1e-9)
    return min(max(step, 0), levels - 1) + 1


def threshold_levels(lightness: Floats, thresholds: Sequence[float]) -> Grid:
    """Level 1 below the first threshold, level k + 1 from the k-th threshold on."""
    bounds = np.asarray(thresholds, dtype=np.float64)
    return (np.searchsorted(bounds, lightness, side="right") + 1).astype(np.int64)


def free_background(order: Sequence[int], used: set[int]) -> int:
    """The first level of `order` (best background first) that no shape takes, so that
    every shape shows; the first of all if the shapes take every level."""
    return next((level for level in order if level not in used), order[0])
