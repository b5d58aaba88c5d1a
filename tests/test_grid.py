from __future__ import annotations

import re

import pytest

from afterimage_video.errors import InputError
from afterimage_video.grid import Geometry, parse_size


def test_paper_defaults_give_32_by_24_whole_cells() -> None:
    geometry = Geometry(800, 600, 25)
    assert (geometry.columns, geometry.rows) == (32, 24)
    assert geometry.origin == (0, 0)
    assert geometry.centre == (400, 300)


def test_centre_lies_on_a_grid_corner_and_border_cells_are_cut() -> None:
    geometry = Geometry(810, 600, 25)
    x0, _ = geometry.origin
    assert (400 + 5 - x0) % 25 == 0  # the centre column is a cell edge
    assert x0 == 405 - 17 * 25 == -20
    assert geometry.columns == 34


def test_square_of_50_gives_16_by_12() -> None:
    assert Geometry(800, 600, 50).shape == (12, 16)


@pytest.mark.parametrize("text", ["800", "800x", "x600", "800*600", "axb"])
def test_bad_size_names_the_value(text: str) -> None:
    with pytest.raises(InputError, match=text.replace("*", r"\*")):
        parse_size(text)


def test_size_parses() -> None:
    assert parse_size("1920X1080") == (1920, 1080)


@pytest.mark.parametrize(
    ("width", "height", "square", "said"),
    [
        (8193, 600, 25, "width 8193 px is outside 16..8192 px"),
        (800, 15, 5, "height 15 px is outside 16..8192 px"),
        (800, 600, 0, "square size 0 px is outside 1..8192 px"),
        (800, 600, 601, "square size 601 px is larger than the image (800x600 px)"),
    ],
)
def test_geometry_bounds(width: int, height: int, square: int, said: str) -> None:
    with pytest.raises(InputError, match=re.escape(said)):
        Geometry(width, height, square)


def test_the_largest_geometry_is_8192_px_a_side_and_its_square_the_shorter_side() -> None:
    assert Geometry(8192, 8192, 8192).shape == (2, 2)


@pytest.mark.parametrize("text", ["8193x600", "18446744073709551617x600", "1" + "0" * 5000 + "x1"])
def test_a_size_side_over_8192_px_is_refused_before_it_is_used(text: str) -> None:
    with pytest.raises(InputError, match="at most 8192 px a side"):
        parse_size(text, "--size")
