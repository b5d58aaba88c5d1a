"""Contact sheets, and `render`'s refusal of rule sets that contradict the naive model."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from errorlines import the_error_line
from PIL import Image
from shapes_helpers import bar_font

from afterimage_video.arrays import RGB
from afterimage_video.cli.main import main
from afterimage_video.errors import InputError
from afterimage_video.output.pictures.sheets import (
    GAP,
    LABEL_HEIGHT,
    MARGIN,
    ROW_GAP,
    TITLE_HEIGHT,
    SheetContent,
    contact_sheet,
    crop_middle,
)


def box_font(path: Path) -> Path:
    """'I' is a box 4 x 10 cells at letter height 10 (advance 5): sheets need a target."""
    return bar_font(path, width=400, advance=500, family="Box")


def flat(width: int, height: int, grey: int) -> RGB:
    return np.full((height, width, 3), grey, dtype=np.uint8)


def numbered(width: int, height: int) -> RGB:
    """Every pixel different: red = x, green = y, blue = a tag."""
    image = np.zeros((height, width, 3), dtype=np.uint8)
    image[:, :, 0] = np.arange(width)[np.newaxis, :] % 256
    image[:, :, 1] = np.arange(height)[:, np.newaxis] % 256
    image[:, :, 2] = 7
    return image


def panel_origin(row: int, column: int, panel: tuple[int, int]) -> tuple[int, int]:
    """(x, y) of a panel's first pixel: inside its 1-px frame, under its label."""
    width, height = panel
    x = MARGIN + column * (width + 2 + GAP) + 1
    y = MARGIN + TITLE_HEIGHT + row * (LABEL_HEIGHT + height + 2 + ROW_GAP) + LABEL_HEIGHT + 1
    return x, y


def test_images_are_placed_pixel_for_pixel() -> None:
    bias, trigger, target = numbered(120, 80), flat(120, 80, 90), flat(120, 80, 255)
    sheet = contact_sheet(SheetContent(bias, (trigger,), (target,), 2, "t"))
    for column, image in enumerate((bias, trigger, target)):
        x, y = panel_origin(0, column, (120, 80))
        assert np.array_equal(sheet[y : y + 80, x : x + 120], image), column
    assert tuple(sheet[0, 0]) == (255, 255, 255)


def test_multi_trigger_sheet_repeats_the_bias_on_every_row() -> None:
    bias = numbered(100, 60)
    triggers = (flat(100, 60, 40), flat(100, 60, 200))
    targets = (flat(100, 60, 0), flat(100, 60, 255))
    sheet = contact_sheet(SheetContent(bias, triggers, targets, 2, "two"))
    for row in range(2):
        for column, image in enumerate((bias, triggers[row], targets[row])):
            x, y = panel_origin(row, column, (100, 60))
            assert np.array_equal(sheet[y : y + 60, x : x + 100], image), (row, column)


def test_crop_is_centred_on_the_crosshair_pixel() -> None:
    image = numbered(800, 600)
    section = crop_middle(image, (300, 200))
    assert section.shape == (200, 300, 3)
    # The crosshair crosses at pixel (400, 300); in the section it is at (150, 100).
    assert tuple(section[100, 150][:2]) == (400 % 256, 300 % 256)
    odd = crop_middle(image, (301, 201))
    assert tuple(odd[100, 150][:2]) == (400 % 256, 300 % 256)


def test_cropped_sheet_shows_the_middle_sections() -> None:
    bias, trigger, target = numbered(200, 100), flat(200, 100, 60), numbered(200, 100)
    sheet = contact_sheet(SheetContent(bias, (trigger,), (target,), 3, "c"), crop=(50, 40))
    x, y = panel_origin(0, 0, (50, 40))
    assert np.array_equal(sheet[y : y + 40, x : x + 50], bias[30:70, 75:125])


@pytest.mark.parametrize("crop", [(0, 10), (10, 0), (201, 50), (50, 101)])
def test_crop_must_fit(crop: tuple[int, int]) -> None:
    content = SheetContent(flat(200, 100, 0), (flat(200, 100, 0),), (flat(200, 100, 0),), 2, "x")
    with pytest.raises(InputError, match="sheet crop"):
        contact_sheet(content, crop)


# -- through `render` ---------------------------------------------------------------------------


def render_args(tmp_path: Path, *extra: str) -> list[str]:
    font = box_font(tmp_path / "box.ttf")
    return ["render", "--text", "III", "--font", str(font), "--seed", "3", *extra]


def test_render_writes_a_sheet_of_its_stills(tmp_path: Path) -> None:
    sheet_path, stills = tmp_path / "sheet.png", tmp_path / "stills"
    args = render_args(
        tmp_path, "--rules", "f2", "--stills", str(stills), "--sheet", str(sheet_path)
    )
    assert main([*args, "--preview", str(stills)]) == 0
    sheet = np.asarray(Image.open(sheet_path).convert("RGB"))
    # The predicted afterimage (the preview) stands between the trigger and the target.
    names = ("bias.png", "trigger-1.png", "preview-1.png", "target-1.png")
    for column, name in enumerate(names):
        still = np.asarray(Image.open(stills / name).convert("RGB"))
        x, y = panel_origin(0, column, (800, 600))
        assert np.array_equal(sheet[y : y + 600, x : x + 800], still), name


def test_render_sheet_crop_and_two_targets(tmp_path: Path) -> None:
    sheet_path, stills = tmp_path / "sheet.png", tmp_path / "stills"
    args = render_args(tmp_path, "--text", "I", "--stills", str(stills))
    args += ["--sheet", str(sheet_path), "--sheet-crop", "200x100", "--preview", str(stills)]
    assert main(args) == 0
    sheet = np.asarray(Image.open(sheet_path).convert("RGB"))
    for row in range(2):
        k = row + 1
        names = ("bias.png", f"trigger-{k}.png", f"preview-{k}.png", f"target-{k}.png")
        for column, name in enumerate(names):
            still = np.asarray(Image.open(stills / name).convert("RGB"))
            x, y = panel_origin(row, column, (200, 100))
            assert np.array_equal(sheet[y : y + 100, x : x + 200], still[250:350, 300:500])


def test_bad_crop_writes_nothing_and_keeps_an_old_sheet(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    sheet_path = tmp_path / "sheet.png"
    sheet_path.write_bytes(b"old sheet")
    args = render_args(tmp_path, "--sheet", str(sheet_path), "--sheet-crop", "900x100")
    with pytest.raises(SystemExit) as exit_:
        main(args)
    assert exit_.value.code == 2
    last = the_error_line(capsys.readouterr().err)
    assert last == (
        "afterimage-video: error: sheet crop 900x100 must be at least 1x1 and fit the 800x600"
        " images"
    )
    assert sheet_path.read_bytes() == b"old sheet"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["box.ttf", "sheet.png"]


def test_sheet_crop_needs_a_sheet(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(render_args(tmp_path, "--stills", str(tmp_path / "s"), "--sheet-crop", "10x10"))
    assert exit_.value.code == 2
    assert "--sheet-crop needs --sheet" in capsys.readouterr().err
    assert not (tmp_path / "s").exists()


def test_render_refuses_a_rule_set_that_contradicts_the_model(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rules = tmp_path / "swapped.toml"
    rules.write_text("pairs = [[1, 0.25, 2], [0, 0.25, 1]]\n", encoding="utf-8")
    sheet_path, stills = tmp_path / "sheet.png", tmp_path / "stills"
    sheet_path.write_bytes(b"old sheet")
    args = render_args(tmp_path, "--rules", str(rules), "--sheet", str(sheet_path))
    args += ["--stills", str(stills)]
    with pytest.raises(SystemExit) as exit_:
        main(args)
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    last = the_error_line(err)
    assert last.startswith(
        "afterimage-video: error: rule set 'swapped' contradicts the naive model of Section 2.3:"
        " pairs (1, 0.25) -> a2 and (0, 0.25) -> a1 break Prop. 1"
    )
    assert "--ignore-naive-model" in last and "Traceback" not in err
    assert sheet_path.read_bytes() == b"old sheet" and not stills.exists()
    # With the override, the same rule set renders.
    assert main([*args, "--ignore-naive-model"]) == 0
    assert sheet_path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (stills / "bias.png").exists()
