"""The test chart: 256 labelled greys, the rule sets' greys, 1-px gratings, the crosshair, and
its format and tags written on it (read back by tesseract)."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from probe import counted_frames, decoded_frames, rgb_from_ycbcr, video_stream

from afterimage_video.output.pictures.chart import rule_set_greys

WIDTH, HEIGHT = 1920, 1080


def _step_centre(grey: int) -> tuple[int, int]:
    """Where chart_image puts the middle of grey's step (its layout at 1920 x 1080)."""
    unit = HEIGHT // 60
    top = unit * 3
    cell_w, cell_h = (WIDTH // 2 - 2 * unit) // 16, (HEIGHT - top - unit) // 16
    row, column = divmod(grey, 16)
    return top + row * cell_h + cell_h * 3 // 4, unit + column * cell_w + cell_w * 3 // 4


def test_the_png_chart_holds_every_grey_the_gratings_and_the_crosshair(
    tmp_path: Path, run_cli
) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "chart.png"
    assert run_cli("chart", "-o", out)[0] == 0
    image = np.asarray(Image.open(out).convert("RGB"))
    assert image.shape == (HEIGHT, WIDTH, 3)
    for grey in range(256):
        y, x = _step_centre(grey)
        assert (image[y, x] == grey).all(), grey
    lines = image[HEIGHT - 100 : HEIGHT - 60, WIDTH // 2 + 100, 0]  # across: 0, 255, 0 ...
    assert set(lines.tolist()) == {0, 255} and (np.abs(np.diff(lines.astype(int))) == 255).all()
    assert tuple(image[HEIGHT // 2, WIDTH // 2]) == (0, 255, 0)
    assert {grey for _, _, grey in rule_set_greys()} >= {0, 64, 94, 161, 189, 255}


@pytest.mark.slow
def test_a_chart_video_says_its_format_and_tags_and_keeps_its_greys(
    tmp_path: Path, run_cli
) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "chart.mov"
    assert run_cli("chart", "-o", out, "--seconds", "1", "--fps", "23.976")[0] == 0
    manifest = json.loads((tmp_path / "chart.json").read_text())
    assert counted_frames(out) == manifest["frame_count"] == 24
    assert video_stream(out)["codec_tag_string"] == "apch"
    raw = decoded_frames(out, "yuv422p10le", "-frames:v", "1")
    rgb = rgb_from_ycbcr(raw, WIDTH, HEIGHT, 10, 2)
    for grey in range(256):
        y, x = _step_centre(grey)
        assert abs(rgb[y, x] - grey).max() <= 1.0, grey
    top = tmp_path / "top.png"
    Image.fromarray(np.clip(rgb[:40, :1200] + 0.5, 0, 255).astype(np.uint8)).resize(
        (2400, 80)
    ).save(top)
    tesseract = shutil.which("tesseract")
    assert tesseract is not None
    words = subprocess.run([tesseract, str(top), "-"], capture_output=True, text=True).stdout
    # A .mov says BT.709 for the transfer too: QuickTime and ProRes define no sRGB code.
    assert "ProRes 422" in words and "BT.709 primaries, matrix and transfer" in words


def test_a_chart_refuses_a_gif_and_a_tiny_size(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    status, _, err = run_cli("chart", "-o", tmp_path / "c.gif")
    assert status == 2 and "a chart is written as" in err
    status, _, err = run_cli("chart", "-o", tmp_path / "c.png", "--size", "100x100")
    assert status == 2 and "at least 640x360" in err
    assert list(tmp_path.iterdir()) == []
