"""The two colour bases a colour render's three channels can stand for (--channels).

- ``rgb``: the display's own primaries. A channel's intensity i is its 8-bit
  value round(i x 255), exactly as a grey is in the paper's method, so every
  pair of every rule set is shown as exactly as a grey is. The default.
- ``lms``: the three cone classes. A channel's intensity i is a cone
  excitation, relative to the display's white (von Kries' normalisation), in
  the widest cube of cone excitations around mid grey whose every corner the
  display can show: ``low + i (high - low)`` for each cone class alike. The
  cone excitations of a displayed sRGB colour are those of Hunt, Pointer and
  Estevez (the von Kries transform of CIE XYZ), taken through colour-science
  (sRGB to XYZ to LMS). The cube is narrow, since the L and M cones see
  nearly the same light (about +-5% of the excitation around mid grey), and its
  corners are rounded to 8-bit values; so cone space isolates the cone classes
  at the price of contrast.

Both bases have the same luminance and the same two opponent chroma signals
for the audit (:func:`luminance`, :func:`opponent`): Rec. 709 luma of the
displayed values, and their red-green and blue-yellow differences.
"""

from __future__ import annotations

import itertools
import warnings
from functools import lru_cache
from typing import Literal, TypeGuard

import numpy as np

from afterimage_video.arrays import Floats

Basis = Literal["rgb", "lms"]
BASES: tuple[Basis, ...] = ("rgb", "lms")
DEFAULT_BASIS: Basis = "rgb"
CHANNEL_NAMES: dict[Basis, tuple[str, str, str]] = {
    "rgb": ("red", "green", "blue"),
    "lms": ("L", "M", "S"),
}
REC709 = (0.2126, 0.7152, 0.0722)


def is_basis(text: object) -> TypeGuard[Basis]:
    return text in BASES


def srgb_decode(encoded: Floats) -> Floats:
    """IEC 61966-2-1's transfer: 0..1 encoded values to linear light."""
    values = np.asarray(encoded, dtype=np.float64)
    linear: Floats = np.where(values <= 0.04045, values / 12.92, ((values + 0.055) / 1.055) ** 2.4)
    return linear


def srgb_encode(linear: Floats) -> Floats:
    """Linear light to 0..1 encoded values (the inverse of :func:`srgb_decode`)."""
    values = np.clip(np.asarray(linear, dtype=np.float64), 0.0, 1.0)
    encoded: Floats = np.where(
        values <= 0.0031308, values * 12.92, 1.055 * values ** (1 / 2.4) - 0.055
    )
    return encoded


@lru_cache(maxsize=1)
def cone_matrix() -> Floats:
    """Linear sRGB to cone excitations (L, M, S), each row scaled so that white gives 1.

    colour-science's sRGB matrix (RGB to XYZ) and its Hunt-Pointer-Estevez matrix
    (XYZ to LMS, the one von Kries adaptation uses); imported only for the lms
    basis, since the library takes seconds to load.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # it warns that matplotlib, for its plots, is missing
        import colour

    to_xyz = np.asarray(colour.RGB_COLOURSPACES["sRGB"].matrix_RGB_to_XYZ, dtype=np.float64)
    to_lms = np.asarray(colour.adaptation.CAT_VON_KRIES, dtype=np.float64)
    matrix = to_lms @ to_xyz
    normalised: Floats = matrix / matrix.sum(axis=1, keepdims=True)
    return normalised


@lru_cache(maxsize=1)
def cone_cube() -> tuple[float, float]:
    """(low, high): the widest cube of cone excitations centred on mid grey (0.5 of white's)
    whose eight corners all lie inside the display's gamut, found by bisection."""
    inverse = np.linalg.inv(cone_matrix())
    corners = np.array(list(itertools.product((0.0, 1.0), repeat=3)))
    low, high = 0.0, 1.0
    for _ in range(50):
        width = (low + high) / 2
        rgb = (0.5 - width / 2 + width * corners) @ inverse.T
        if (rgb >= 0).all() and (rgb <= 1).all():
            low = width
        else:
            high = width
    return 0.5 - low / 2, 0.5 + low / 2


def to_display(channels: Floats, basis: Basis) -> Floats:
    """Channel intensities (3, ...) in [0, 1] to displayed sRGB values (..., 3) in [0, 1]."""
    values = np.moveaxis(np.asarray(channels, dtype=np.float64), 0, -1)
    if basis == "rgb":
        return values
    low, high = cone_cube()
    cones = low + values * (high - low)
    return srgb_encode(cones @ np.linalg.inv(cone_matrix()).T)


def from_display(rgb: Floats, basis: Basis) -> Floats:
    """Displayed sRGB values (..., 3) in [0, 1] to channel intensities (3, ...); in the lms
    basis a colour outside the cone cube gives values outside [0, 1]."""
    values = np.asarray(rgb, dtype=np.float64)
    if basis == "rgb":
        return np.moveaxis(values, -1, 0)
    low, high = cone_cube()
    cones = srgb_decode(values) @ cone_matrix().T
    return np.moveaxis((cones - low) / (high - low), -1, 0)


def luminance(rgb: Floats) -> Floats:
    """Rec. 709 luma of displayed sRGB values (..., 3): what a viewer sees as light and dark,
    on the same scale as a grey's lightness (a grey's value)."""
    luma: Floats = np.asarray(rgb, dtype=np.float64) @ np.array(REC709)
    return luma


def opponent(rgb: Floats) -> tuple[Floats, Floats]:
    """The red-green (R' - G') and blue-yellow (B' - (R' + G') / 2) opponent differences of
    displayed sRGB values (..., 3): the audit's two views of hue, a simple stand-in for the
    opponent channels, not a colour appearance model (docs/colour.md)."""
    values = np.asarray(rgb, dtype=np.float64)
    red, green, blue = values[..., 0], values[..., 1], values[..., 2]
    return red - green, blue - (red + green) / 2
