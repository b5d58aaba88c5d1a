from __future__ import annotations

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
