"""The studio's own PNGs: grey, indexed or RGB as the pixels allow, the pixels unchanged,
and every file valid by the PNG specification's rules (Debian's pngcheck), not only
readable by one decoder."""

from __future__ import annotations

import io
import shutil
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from afterimage_video.rendering.images import Crosshair, draw_crosshair, grey_to_rgb
from afterimage_video.studio.png import COLOURED_SHARE, png_bytes

RNG = np.random.default_rng(24)


def grey_image(levels: int, shape: tuple[int, int] = (120, 163)) -> np.ndarray[Any, Any]:
    values = np.linspace(0, 255, levels).round().astype(np.uint8)
    return grey_to_rgb(RNG.choice(values, size=shape))


def checked(png: bytes, tmp_path: Path) -> Image.Image:
    """The PNG as Pillow reads it, once pngcheck has found no error in it."""
    pngcheck = shutil.which("pngcheck")
    assert pngcheck is not None, "pngcheck is missing (Debian: apt-get install pngcheck)"
    path = tmp_path / "image.png"
    path.write_bytes(png)
    done = subprocess.run([pngcheck, "-v", str(path)], capture_output=True, text=True)
    assert done.returncode == 0 and "No errors detected" in done.stdout, done.stdout
    return Image.open(io.BytesIO(png))


@pytest.mark.parametrize(
    "name, image, mode",
    [
        ("grey", grey_image(200), "L"),
        ("grey and the crosshair", draw_crosshair(grey_image(120), Crosshair()), "P"),
        ("every grey and the crosshair", draw_crosshair(grey_image(256), Crosshair()), "RGB"),
        ("colour", RNG.integers(0, 256, size=(40, 50, 3), dtype=np.uint8), "RGB"),
        ("one row", grey_image(3, (1, 70)), "L"),
        ("one column", draw_crosshair(grey_image(9, (90, 1)), Crosshair()), "RGB"),  # green
        ("a narrow crosshair", draw_crosshair(grey_image(9, (20, 600)), Crosshair()), "P"),
    ],
)
def test_a_png_holds_the_pixels_in_the_fewest_bytes_a_pixel_they_allow(
    name: str, image: np.ndarray[Any, Any], mode: str, tmp_path: Path
) -> None:
    decoded = checked(png_bytes(image), tmp_path)
    assert decoded.mode == mode, name
    assert decoded.size == (image.shape[1], image.shape[0])
    assert np.array_equal(np.asarray(decoded.convert("RGB")), image), name


def test_an_image_mostly_in_colour_is_rgb_though_a_palette_would_hold_it(tmp_path: Path) -> None:
    image = grey_image(4, (40, 40))
    image[:, :8] = (200, 30, 30)  # a fifth of the pixels red: past COLOURED_SHARE
    assert COLOURED_SHARE * image.shape[0] * image.shape[1] < 8 * 40
    decoded = checked(png_bytes(image), tmp_path)
    assert decoded.mode == "RGB" and np.array_equal(np.asarray(decoded), image)


def test_the_palette_reuses_the_levels_no_pixel_has(tmp_path: Path) -> None:
    image = draw_crosshair(grey_image(255), Crosshair())  # 255 greys: one level is free
    levels = np.unique(image[..., 0][(image[..., 0] == image[..., 1])])
    assert len(levels) <= 255
    decoded = checked(png_bytes(image), tmp_path)
    assert decoded.mode == "P" and np.array_equal(np.asarray(decoded.convert("RGB")), image)
