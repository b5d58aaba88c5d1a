"""Bitmaps: greys quantised to the levels, resampled to the cells by area average."""

from __future__ import annotations

import io
import struct
import warnings
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, TiffImagePlugin
from shapes_helpers import SMALL, golden

from afterimage_video.errors import FitError, ShapeError
from afterimage_video.shapes.bitmap import bitmap
from afterimage_video.shapes.bitmap.bitmap import area_weights
from afterimage_video.shapes.bitmap.pngdata import truncation
from afterimage_video.shapes.target import ImageTarget, target_grid, target_layer


def _save(folder: Path, pixels: np.ndarray, mode: str, name: str = "drawing.png") -> Path:
    path = folder / name
    Image.fromarray(pixels.astype(np.uint8), mode=mode).save(path)
    return path


def assert_read_as_exact_image_without_warnings(path: Path) -> None:
    """The file draws bitmap-exact.txt's grid, and Pillow's warnings stay unseen."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        grid = target_grid(ImageTarget(path, fit=20), SMALL, 3)
    np.testing.assert_array_equal(grid, golden("bitmap-exact.txt"))
    assert [str(warning.message) for warning in caught] == []


def _exact_image() -> np.ndarray:
    """20 x 16 greys; bitmap-exact.txt holds each block's nearest level of three, by hand:
    0 and 63 (0.247 < 1/4) -> a1; 64, 100, 127 and 191 (0.749 < 3/4) -> a2; 192, 200, 255 -> a3.
    """
    pixels = np.zeros((16, 20))
    pixels[2:6, 2:8] = 100
    pixels[2:6, 10:16] = 200
    pixels[2:14, 17] = 63
    pixels[2:14, 18] = 64
    pixels[8:12, 2:6] = 191
    pixels[8:12, 7:11] = 192
    pixels[10, 12] = 255
    pixels[12, 13] = 127
    return pixels


def test_one_pixel_a_cell_gives_each_pixel_its_nearest_level(tmp_path: Path) -> None:
    path = _save(tmp_path, _exact_image(), "L")
    grid = target_grid(ImageTarget(path, fit=20), SMALL, 3)
    np.testing.assert_array_equal(grid, golden("bitmap-exact.txt"))


@pytest.mark.parametrize("mode", ["RGB", "RGBA", "P", "LA"])
def test_colour_modes_give_the_same_greys(tmp_path: Path, mode: str) -> None:
    image = Image.fromarray(_exact_image().astype(np.uint8), mode="L").convert(mode)
    path = tmp_path / "drawing.png"
    image.save(path)
    grid = target_grid(ImageTarget(path, fit=20), SMALL, 3)
    np.testing.assert_array_equal(grid, golden("bitmap-exact.txt"))


def test_sixteen_bit_greys(tmp_path: Path) -> None:
    pixels = (_exact_image() * 257).astype(np.uint16)
    path = tmp_path / "deep.png"
    Image.fromarray(pixels).save(path)
    grid = target_grid(ImageTarget(path, fit=20), SMALL, 3)
    np.testing.assert_array_equal(grid, golden("bitmap-exact.txt"))


@pytest.mark.parametrize("orientation", [3, 6, 8])
def test_an_exif_orientation_turns_the_image_upright(tmp_path: Path, orientation: int) -> None:
    # Stored turned by the inverse of what its tag says: read back upright, as viewers show it.
    stored = {3: 2, 6: 1, 8: 3}[orientation]  # numpy quarter turns anticlockwise
    image = Image.fromarray(np.rot90(_exact_image(), stored).astype(np.uint8), mode="L")
    exif = image.getexif()
    exif[0x0112] = orientation
    path = tmp_path / "photo.png"
    image.save(path, exif=exif)
    grid = target_grid(ImageTarget(path, fit=20), SMALL, 3)
    np.testing.assert_array_equal(grid, golden("bitmap-exact.txt"))


def test_unreadable_exif_data_leaves_the_pixels_as_stored(tmp_path: Path) -> None:
    image = Image.fromarray(_exact_image().astype(np.uint8), mode="L")
    path = tmp_path / "photo.png"
    image.save(path, exif=b"not a TIFF header")  # Pillow cannot parse it when asked
    assert_read_as_exact_image_without_warnings(path)


def test_damaged_metadata_is_skipped_without_warning_lines(tmp_path: Path) -> None:
    # A TIFF whose description tag claims 2 GB: Pillow skips it with a warning each time it
    # reads the tags, which would print its own source lines above the output.
    info = TiffImagePlugin.ImageFileDirectory_v2()
    info[270] = "a description long enough to be stored outside its entry"
    buffer = io.BytesIO()
    Image.fromarray(_exact_image().astype(np.uint8), mode="L").save(buffer, "TIFF", tiffinfo=info)
    data = bytearray(buffer.getvalue())
    directory = struct.unpack_from("<I", data, 4)[0]
    for entry in range(struct.unpack_from("<H", data, directory)[0]):
        at = directory + 2 + 12 * entry
        if struct.unpack_from("<H", data, at)[0] == 270:
            struct.pack_into("<I", data, at + 4, 0x7FFFFFFF)
    path = tmp_path / "scan.tiff"
    path.write_bytes(bytes(data))
    assert_read_as_exact_image_without_warnings(path)


def test_area_average_with_transparency(tmp_path: Path) -> None:
    # 10 x 8 pixels at fit 15: 1.5 cells a pixel, a 15 x 12 box at column 3, row 2.
    # Left 5 columns black, right 5 white; the bottom 3 rows transparent. On a white
    # background (a3 of three), by hand (bitmap-average.txt):
    # - black pixels cover cells x 3..10.5, white 10.5..18: cell column 10 averages 0.5 -> a2;
    # - opaque rows cover cells y 2..9.5: cell row 9 is half pixels, half background (1.0),
    #   so black there averages 0.5 -> a2, and the corner cell (10, 9) 0.75 -> a3 (a tie
    #   between a2 and a3 goes to the lighter);
    # - transparent pixels and the cells outside the image take the background, a3.
    rgba = np.zeros((8, 10, 4))
    rgba[:, 5:, :3] = 255
    rgba[:5, :, 3] = 255
    path = _save(tmp_path, rgba, "RGBA")
    layer = target_layer(ImageTarget(path, fit=15, background=3), SMALL, 3)
    np.testing.assert_array_equal(layer.ranks, golden("bitmap-average.txt"))
    drawn_rows, drawn_columns = np.nonzero(layer.drawn)
    assert (drawn_rows.min(), drawn_rows.max()) == (2, 9)  # row 9 is half opaque: drawn
    assert (drawn_columns.min(), drawn_columns.max()) == (3, 17)


def test_thresholds_instead_of_the_nearest_level(tmp_path: Path) -> None:
    greys = np.array([[0, 50, 51, 150, 200, 255] * 3 + [0, 0]] * 16)
    path = _save(tmp_path, greys, "L")
    # Thresholds 0.2 and 0.7: 50/255 = 0.196 -> a1, 51/255 = 0.2 -> a2, 150 -> a2, 200 -> a3.
    grid = target_grid(ImageTarget(path, fit=20, thresholds=(0.2, 0.7)), SMALL, 3)
    assert grid[5, :6].tolist() == [1, 1, 2, 2, 3, 3]


def test_thresholds_must_match_the_levels(tmp_path: Path) -> None:
    path = _save(tmp_path, _exact_image(), "L")
    with pytest.raises(ShapeError, match="1 thresholds given, but the rule set's 3 levels need 2"):
        target_grid(ImageTarget(path, thresholds=(0.5,)), SMALL, 3)


def test_area_weights_sum_to_the_covered_length() -> None:
    weights = area_weights(3, 1.5, 10, 20)
    np.testing.assert_allclose(weights.sum(axis=1)[3:18], 1.0)
    assert weights.sum(axis=1)[:3].tolist() == [0, 0, 0]
    np.testing.assert_allclose(weights.sum(axis=0), 1.5)
    assert weights[10, 4] == 0.5 and weights[10, 5] == 0.5


def test_image_fits_with_a_margin_by_default(tmp_path: Path) -> None:
    path = _save(tmp_path, np.full((30, 30), 255), "L")
    layer = target_layer(ImageTarget(path, background=1), SMALL, 2)
    rows, columns = np.nonzero(layer.ranks == 2)
    assert (rows.min(), rows.max(), columns.min(), columns.max()) == (2, 13, 4, 15)


def test_all_one_level_is_refused(tmp_path: Path) -> None:
    path = _save(tmp_path, np.zeros((8, 8)), "L")
    with pytest.raises(ShapeError, match="every cell is at level 1"):
        target_grid(ImageTarget(path), SMALL, 2)


def test_too_large_for_the_grid(tmp_path: Path) -> None:
    path = _save(tmp_path, np.zeros((8, 8)), "L")
    with pytest.raises(FitError, match="reaches past the grid"):
        target_grid(ImageTarget(path, fit=18), SMALL, 2)


def test_too_many_pixels_are_refused_before_decoding(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(bitmap, "MAX_PIXELS", 100)
    path = _save(tmp_path, np.zeros((11, 10)), "L")
    with pytest.raises(ShapeError, match="11 pixels is more than the 100 allowed"):
        target_grid(ImageTarget(path), SMALL, 2)


@pytest.mark.parametrize(
    ("content", "match"),
    [(b"not an image", "not an image in one of the formats"), (None, "image file not found")],
)
def test_unreadable_images_name_the_file(tmp_path: Path, content: bytes | None, match: str) -> None:
    path = tmp_path / "broken.png"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(ShapeError, match=f"broken.png: {match}"):
        target_grid(ImageTarget(path), SMALL, 2)


def test_a_folder_given_as_an_image_is_named_so(tmp_path: Path) -> None:
    folder = tmp_path / "pictures.png"
    folder.mkdir()
    with pytest.raises(ShapeError, match=r"pictures\.png: is a folder; give the image file itself"):
        target_grid(ImageTarget(folder), SMALL, 2)


def test_truncated_png_is_an_error(tmp_path: Path) -> None:
    path = _save(tmp_path, _exact_image(), "L")
    path.write_bytes(path.read_bytes()[:60])
    with pytest.raises(ShapeError, match=r"drawing.png: "):
        target_grid(ImageTarget(path), SMALL, 2)


def test_the_limit_is_a_pixel_count_whatever_the_shape(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(bitmap, "MAX_PIXELS", 100)
    wide = np.zeros((2, 50))
    wide[:, 25:] = 255
    assert target_grid(ImageTarget(_save(tmp_path, wide, "L", "wide.png")), SMALL, 2).max() == 2
    with pytest.raises(ShapeError, match="101 x 1 pixels is more than the 100 allowed"):
        target_grid(ImageTarget(_save(tmp_path, np.zeros((1, 101)), "L", "long.png")), SMALL, 2)


@pytest.mark.parametrize("mode", ["RGBA", "I;16"])
def test_reading_in_bands_of_rows_gives_what_one_band_gives(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, mode: str
) -> None:
    rng = np.random.default_rng(3)
    if mode == "RGBA":
        pixels = rng.integers(0, 256, size=(700, 90, 4))
        path = _save(tmp_path, pixels, "RGBA")
    else:
        path = tmp_path / "grey16.png"
        Image.fromarray(rng.integers(0, 65536, size=(700, 90)).astype(np.uint16)).save(path)
    monkeypatch.setattr(bitmap, "BAND_ROWS", 10_000)
    whole = target_layer(ImageTarget(path, background=2), SMALL, 3)
    monkeypatch.setattr(bitmap, "BAND_ROWS", 64)  # 11 bands, the last one short
    banded = target_layer(ImageTarget(path, background=2), SMALL, 3)
    np.testing.assert_array_equal(banded.ranks, whole.ranks)
    np.testing.assert_array_equal(banded.drawn, whole.drawn)


def _disc(size: int, ink: tuple[int, int], paper: tuple[int, int]) -> np.ndarray:
    """A grey-alpha image: a disc of `ink` on `paper`, (grey, alpha) each."""
    y, x = np.mgrid[0:size, 0:size]
    inside = (x - size / 2 + 0.5) ** 2 + (y - size / 2 + 0.5) ** 2 < (size / 3) ** 2
    return np.where(inside[..., None], np.array(ink), np.array(paper))


def test_a_scan_on_white_paper_lies_on_whites_level_so_its_box_does_not_show(
    tmp_path: Path,
) -> None:
    path = _save(tmp_path, _disc(30, (0, 255), (255, 255)), "LA")
    grid = target_grid(ImageTarget(path), SMALL, 2)
    # Only the disc is a shape: every cell outside it, in the box or not, is at a2.
    assert set(np.unique(grid).tolist()) == {1, 2}
    rows, columns = np.nonzero(grid == 1)
    assert rows.min() > 2 and columns.min() > 4  # well inside the picture's box
    assert (grid[0] == 2).all() and (grid[:, 0] == 2).all()


def test_a_logo_on_transparency_lies_on_the_best_level_it_does_not_take(
    tmp_path: Path,
) -> None:
    black_logo = _save(tmp_path, _disc(30, (0, 255), (0, 0)), "LA", "black.png")
    assert target_grid(ImageTarget(black_logo), SMALL, 2)[0, 0] == 2
    assert target_grid(ImageTarget(black_logo), SMALL, 3, order=(2, 1, 3))[0, 0] == 2
    white_logo = _save(tmp_path, _disc(30, (255, 255), (0, 0)), "LA", "white.png")
    assert target_grid(ImageTarget(white_logo), SMALL, 2)[0, 0] == 1
    grey_logo = _save(tmp_path, _disc(30, (128, 255), (0, 0)), "LA", "grey.png")
    assert target_grid(ImageTarget(grey_logo), SMALL, 3, order=(2, 1, 3))[0, 0] == 1


def test_an_edge_of_two_levels_equally_takes_the_better_background(tmp_path: Path) -> None:
    halves = np.zeros((20, 20))
    halves[:, 10:] = 255  # left half black, right half white: the edge is half each
    path = _save(tmp_path, halves, "L")
    assert target_grid(ImageTarget(path, fit=10), SMALL, 2, order=(2, 1))[0, 0] == 2
    assert target_grid(ImageTarget(path, fit=10), SMALL, 2, order=(1, 2))[0, 0] == 1


def test_a_given_background_comes_before_the_pictures_edge(tmp_path: Path) -> None:
    path = _save(tmp_path, _disc(30, (0, 255), (255, 255)), "LA")
    grid = target_grid(ImageTarget(path, background=1), SMALL, 2)
    assert grid[0, 0] == 1 and (grid == 2).sum() > 0


def _png_with_rows_cut(path: Path, rows: int) -> None:
    """A 200 x 300 grey PNG whose zlib stream closes cleanly after `rows` rows."""
    pixels = (np.arange(300 * 200) % 251).reshape(300, 200).astype(np.uint8)
    buffer = io.BytesIO()
    Image.fromarray(pixels, mode="L").save(buffer, format="PNG")
    whole = buffer.getvalue()
    raw = b"".join(b"\0" + pixels[row].tobytes() for row in range(rows))

    def chunk(kind: bytes, body: bytes) -> bytes:
        return (
            struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
        )

    header = whole[8 : 8 + 25]  # the signature is 8 bytes, IHDR's chunk 25
    path.write_bytes(whole[:8] + header + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def test_a_png_whose_pixel_data_ends_early_is_refused_as_truncated(tmp_path: Path) -> None:
    path = tmp_path / "cut.png"
    _png_with_rows_cut(path, 100)
    # Pillow itself reads it, the missing rows black: the shape would lose them silently.
    with Image.open(path) as image:
        assert np.asarray(image)[100:].max() == 0
    with pytest.raises(ShapeError) as raised:
        target_grid(ImageTarget(path), SMALL, 2)
    assert str(raised.value) == (
        f"{path}: truncated: its pixel data ends after 100 of 300 rows; the file is incomplete"
        " (save or download it again)"
    )
    _png_with_rows_cut(path, 300)  # the same file made whole is read
    assert target_grid(ImageTarget(path), SMALL, 2).shape == SMALL.shape


@pytest.mark.parametrize("mode", ["1", "L", "LA", "P", "RGB", "RGBA", "I;16"])
def test_complete_pngs_of_every_colour_type_pass_the_row_count(mode: str) -> None:
    pixels = (np.arange(37 * 53) % 256).reshape(37, 53).astype(np.uint8)
    image = Image.fromarray(pixels, mode="L")
    image = image.convert("I").convert("I;16") if mode == "I;16" else image.convert(mode)
    buffer = io.BytesIO()
    image.save(buffer, format="PNG")
    assert truncation(buffer.getvalue()) is None
    assert (
        truncation(buffer.getvalue()[:-12]) is None
    )  # only IEND missing: the pixels are all there
