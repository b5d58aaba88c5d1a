"""Every profile at every kind of size the tool takes, read back by Debian's ffprobe.

The sizes: odd, not a multiple of 16 (the commonest laptop's), 4K and 8K UHD,
and the largest the tool accepts. Each file is decoded by an ffmpeg nobody
here built to the frames its timeline plans, at its own size; a size a codec
cannot take at all is refused in one line before anything is drawn.

Kept cheap: a frame a second, three frames. The files are rendered sequences
(a checkerboard, the paper's blur: a bias and a trigger image), except at the
three large sizes, where all but the browser profile (whose render checks its
greys at the cell centres) and GIF (which the chart does not write) are the
test chart (`chart`: one harder image through the same writers, 256 greys,
text, 1-px gratings), which halves what their codecs do at 8K.
"""

from __future__ import annotations

import json
import subprocess
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from errorlines import the_error_line
from PIL import Image
from probe import decoded_frames, ffprobe_exe, rgb_from_ycbcr, video_stream
from videotools import away_from_crosshair, cell_centres

from afterimage_video.grid import Geometry
from afterimage_video.limits import MAX_SIDE
from afterimage_video.output.export import export as export_module
from afterimage_video.output.export.formats import ALL_PROFILES
from afterimage_video.output.writers.intra import PROFILES, encode_still, ffv1_slices

SIZES = {
    "odd": (301, 201),
    "not a multiple of 16": (1366, 768),
    "4K UHD": (3840, 2160),
    "8K UHD": (7680, 4320),
    "the largest": (MAX_SIDE, MAX_SIDE),
}
CHARTED = ("4K UHD", "8K UHD", "the largest")
# The large sizes, whose codecs take minutes in all: make test-sweep, which CI runs after
# make test (which codes the odd size and 1366 x 768 in every profile).
SWEPT_APART = CHARTED
RENDERED_AT_EVERY_SIZE = ("browser", "gif")
# Each profile and the file it is written as (GIF and PNG sequences have no profile).
OUTPUTS = {
    "browser": "v.mp4",
    "exact": "v.mp4",
    "hevc": "v.mp4",
    "prores": "v.mov",
    "prores-4444": "v.mov",
    "dnxhr": "v.mov",
    "archive": "v.mkv",
    "gif": "v.gif",
    "png sequence": "frames/f-%04d.png",
}
# What a codec cannot do at all: 4:2:0 needs an even width and height, 4:2:2 an even width;
# H.264's highest level holds 139,264 macroblocks a picture, 8192 x 8192 has 262,144.
H264_MAXIMUM = "size 8192x8192 at 1 fps: H.264's highest level (6.2) decodes at most 139264"
REFUSED = {
    ("browser", "odd"): "size 301x201: the browser MP4 profile needs an even width and height",
    ("hevc", "odd"): "size 301x201: the hevc profile (4:2:0) needs an even width and height",
    ("prores", "odd"): "size 301x201: the prores profile has 4:2:2 chroma (half the columns)",
    ("dnxhr", "odd"): "size 301x201: the dnxhr profile has 4:2:2 chroma (half the columns)",
    ("browser", "the largest"): H264_MAXIMUM,
    ("exact", "the largest"): H264_MAXIMUM,
}
TIMING = ["--fps", "1", "--bias-seconds", "1", "--trigger-seconds", "2"]  # 3 frames


def command(out: Path, profile: str, size: str) -> list[str | Path]:
    width, height = SIZES[size]
    args: list[str | Path]
    if size in CHARTED and profile not in RENDERED_AT_EVERY_SIZE:
        args = ["chart", "--size", f"{width}x{height}", "--fps", "1", "--seconds", "3"]
    else:
        square = min(width, height) // 8  # 8 cells down the shorter side, whatever the size
        args = ["render", "--pattern", "checkerboard", "--square", str(square)]
        args += ["--size", f"{width}x{height}", *TIMING]
    args += ["-o", out]
    return [*args, "--profile", profile] if profile in ALL_PROFILES else args


def marks_of(size: str) -> list[pytest.MarkDecorator]:
    return [pytest.mark.slow] * (size in CHARTED) + [pytest.mark.sweep] * (size in SWEPT_APART)


def cases() -> list[object]:
    return [
        pytest.param(
            profile,
            size,
            marks=marks_of(size),
            id=f"{profile}-{size}",
        )
        for size in SIZES
        for profile in OUTPUTS
    ]


def png_frames(pattern: Path) -> tuple[int, int, int]:
    """The frames Debian's ffprobe decodes from a numbered PNG sequence, and their size."""
    probe = [ffprobe_exe(), "-v", "error", "-f", "image2", "-count_frames", "-of", "json"]
    probe += ["-show_entries", "stream=nb_read_frames,width,height", str(pattern)]
    result = subprocess.run(probe, capture_output=True, check=True)
    (stream,) = json.loads(result.stdout)["streams"]
    return int(stream["nb_read_frames"]), stream["width"], stream["height"]


def nothing_drawn(*_: object) -> None:
    raise AssertionError("the size was refused only after the images were drawn")


@pytest.mark.parametrize(("profile", "size"), cases())
def test_every_profile_codes_every_size_or_refuses_it_before_any_work(
    run_cli,  # type: ignore[no-untyped-def]
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    profile: str,
    size: str,
) -> None:
    width, height = SIZES[size]
    out = tmp_path / OUTPUTS[profile]
    refusal = REFUSED.get((profile, size))
    if refusal is not None:
        monkeypatch.setattr(export_module, "render", nothing_drawn)
    status, _, err = run_cli(*command(out, profile, size))
    if refusal is not None:
        assert status == 2 and the_error_line(err).startswith(f"afterimage-video: error: {refusal}")
        assert list(tmp_path.iterdir()) == []
        return
    assert status == 0, err
    manifest = out.parent.with_suffix(".json") if "%" in out.name else out.with_suffix(".json")
    assert json.loads(manifest.read_text())["frame_count"] == 3
    if profile == "png sequence":
        assert png_frames(out) == (3, width, height)
        return
    stream = video_stream(out, "-count_frames")
    assert (stream["width"], stream["height"]) == (width, height)
    # A GIF holds one frame per segment (the bias, the trigger); a video every frame.
    assert int(stream["nb_read_frames"]) == (2 if profile == "gif" else 3)


def test_a_chart_refuses_a_size_its_codec_cannot_take_before_drawing_it(
    run_cli,  # type: ignore[no-untyped-def]
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import afterimage_video.output.pictures.chart

    monkeypatch.setattr(afterimage_video.output.pictures.chart, "chart_image", nothing_drawn)
    status, _, err = run_cli("chart", "--size", "1921x1080", "-o", tmp_path / "c.mov")
    assert status == 2 and list(tmp_path.iterdir()) == []
    assert the_error_line(err) == (
        "afterimage-video: error: size 1921x1080: the prores profile has 4:2:2 chroma (half the"
        " columns), so it needs an even width; use an even width or --profile prores-4444"
    )


@pytest.mark.parametrize(
    ("width", "height", "slices"),
    [(4096, 4096, 4), (5120, 4096, 9), (7000, 7000, 16), (8192, 4096, 9), (8192, 8192, 16)],
)
def test_ffv1_is_cut_into_as_many_slices_as_its_size_needs(
    width: int, height: int, slices: int
) -> None:
    """4 slices at 5120x4096 and up were refused ("Unsupported number 4 of slices requested"):
    a slice of 2560x2048 is over the encoder's limit, one of 1707x1366 is not."""
    assert ffv1_slices(width, height) == slices


@pytest.mark.slow
@pytest.mark.sweep
@pytest.mark.parametrize(("width", "height"), [(5120, 4096), (8192, 4096)])
def test_the_ffv1_encoder_takes_the_slices_at_the_issue_s_sizes(width: int, height: int) -> None:
    """The sizes of the report that the sweep above does not make (a flat grey: cheap)."""
    grey = np.full((height, width, 3), 128, np.uint8)
    assert len(encode_still(grey, PROFILES["archive"], Fraction(1)).frame) > 0


# Every even width and height modulo 16 (a DNxHR macroblock), and the issue's widths.
PADDED = [(256 + 2 * k, 120 + 2 * k) for k in range(8)] + [(w, 600) for w in (1000, 1002, 5000)]


@pytest.mark.parametrize(("width", "height"), PADDED)
def test_dnxhr_codes_a_size_that_is_not_whole_macroblocks(width: int, height: int) -> None:
    """The bundled encoder read past such a picture and crashed (SIGSEGV); it gets one padded
    to whole macroblocks now, and crops it back."""
    grey = np.full((height, width, 3), 90, np.uint8)
    still = encode_still(grey, PROFILES["dnxhr"], Fraction(1))
    assert len(still.frame) > 0


# HEVC: every even width modulo 8 (x265's smallest block) at heights likewise, a rendered
# checkerboard, whose P copies drifted at 18x16, 258x122 and 1002x600. The largest in squares
# of 8 (squares of 4 make x265 code it four times, down to crf 6, to keep its greys), and in
# make test-sweep: seconds of encoding for a case the small ones share.
HEVC_SIZES = [(16 + 2 * k, 16 + 2 * (3 - k % 4), 4) for k in range(8)] + [(258, 122, 4)]
HEVC_SIZES += [pytest.param(1002, 600, 8, marks=pytest.mark.sweep)]


@pytest.mark.parametrize(("width", "height", "square"), HEVC_SIZES)
def test_hevc_repeats_its_frames_exactly_at_every_even_size(
    run_cli,  # type: ignore[no-untyped-def]
    tmp_path: Path,
    width: int,
    height: int,
    square: int,
) -> None:
    out = tmp_path / "v.mp4"
    args = ["render", "--pattern", "checkerboard", "--square", str(square), "--blur", "1"]
    args += TIMING
    status, _, err = run_cli(*args, "--size", f"{width}x{height}", "--profile", "hevc", "-o", out)
    assert status == 0, err
    stream = video_stream(out, "-count_frames")
    assert (stream["width"], stream["height"], stream["nb_read_frames"]) == (width, height, "3")


@pytest.mark.slow
@pytest.mark.parametrize(
    ("profile", "width", "height", "pix_fmt", "bits", "down", "bound"),
    [("dnxhr", 1366, 768, "yuv422p10le", 10, 1, 1.0), ("hevc", 1002, 600, "yuv420p", 8, 2, 2.0)],
)
def test_a_padded_picture_keeps_the_greys_its_profile_promises(
    run_cli,  # type: ignore[no-untyped-def]
    tmp_path: Path,
    profile: str,
    width: int,
    height: int,
    pix_fmt: str,
    bits: int,
    down: int,
    bound: float,
) -> None:
    """Coded padded to whole blocks and cropped back: at the cell centres the greys of the
    README's fidelity table, and the last, padded, columns as close as the rest."""
    out, stills = tmp_path / "v.mov", tmp_path / "stills"
    out = out.with_suffix(".mp4") if profile == "hevc" else out
    args = ["render", "--text", "hello", "--size", f"{width}x{height}", *TIMING]
    status, _, err = run_cli(*args, "--profile", profile, "--stills", stills, "-o", out)
    assert status == 0, err
    raw = decoded_frames(out, pix_fmt)
    frame = len(raw) // 3
    geometry = Geometry(width, height, 25)
    centres = np.ix_(*away_from_crosshair(geometry, *cell_centres(geometry)))
    for index, name in ((0, "bias"), (1, "trigger-1")):
        still = np.asarray(Image.open(stills / f"{name}.png").convert("RGB")).astype(np.float64)
        picture = raw[index * frame : (index + 1) * frame]
        decoded = rgb_from_ycbcr(picture, width, height, bits, 2, down)
        error = np.abs(decoded - still)
        assert error[centres].max() <= bound + 0.5  # a player rounds to whole values
        assert np.median(error[:, -16:]) <= np.median(error[:, :-16]) + 0.5
