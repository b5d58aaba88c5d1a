"""GIF output, decoded: exact palette and pixels, one frame per segment, durations, loops."""

from __future__ import annotations

import json
import re
import subprocess
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageSequence
from probe import decoded_frames, ffprobe_exe
from videotools import default_crosshair, every_cell_centre, sequence_images

from afterimage_video.cli.main import main
from afterimage_video.errors import InputError, OutputError
from afterimage_video.grid import Geometry
from afterimage_video.output.export.export import cell_centre_mask, crosshair_mask
from afterimage_video.output.timing.timeline import Segment, Timeline, Timing, plan
from afterimage_video.output.writers.gif import (
    MAX_COLOURS,
    Paletted,
    changed_box,
    fit_palette,
    gif_plan,
    palette_frame,
    shown_frames,
    write_gif,
)
from afterimage_video.rendering.images import Crosshair

GEOMETRY = Geometry(200, 150, 25)


def frames_of(images: dict[str, np.ndarray]) -> dict[str, Paletted]:
    return {name: palette_frame(image) for name, image in images.items()}


def read_gif(path: Path) -> tuple[Image.Image, list[np.ndarray], list[int]]:
    gif = Image.open(path)
    frames, durations = [], []
    for frame in ImageSequence.Iterator(gif):
        frames.append(np.asarray(frame.convert("RGB")))
        durations.append(frame.info["duration"])
    return gif, frames, durations


def test_decoded_frames_equal_the_stills_with_one_frame_per_segment(tmp_path: Path) -> None:
    images, _ = sequence_images(GEOMETRY, triggers=2, blur=13)
    timeline = plan(Timing(), 2).timeline
    path = tmp_path / "out.gif"
    write_gif(path, frames_of(images), gif_plan(timeline))
    gif, frames, durations = read_gif(path)
    assert len(frames) == 3
    for frame, name in zip(frames, ["bias", "trigger-1", "trigger-2"], strict=True):
        assert np.array_equal(frame, images[name])
    assert durations == [30000, 1500, 5000]
    assert gif.info["loop"] == 0  # forever


def test_the_palette_holds_the_exact_greys_and_the_crosshair_green(tmp_path: Path) -> None:
    images, _ = sequence_images(GEOMETRY, blur=13)
    path = tmp_path / "out.gif"
    write_gif(path, frames_of(images), gif_plan(plan(Timing(), 1).timeline))
    gif = Image.open(path)
    palette = np.array(gif.getpalette(), dtype=np.uint8).reshape(-1, 3)
    stored = {tuple(colour) for colour in palette.tolist()}
    wanted = {tuple(c) for c in np.unique(images["bias"].reshape(-1, 3), axis=0).tolist()}
    assert (0, 255, 0) in wanted
    assert wanted <= stored


def timeline_of(*segments: tuple[str, int]) -> Timeline:
    """A timeline at 100 fps, so that a segment's frames are its centiseconds."""
    starts = np.cumsum([0] + [count for _, count in segments])
    parts = [
        Segment(name, int(start), count)
        for (name, count), start in zip(segments, starts, strict=False)
    ]
    return Timeline(Fraction(100), tuple(parts))


def debian_decoded(path: Path, size: tuple[int, int]) -> tuple[list[np.ndarray], list[int]]:
    """The frames and delays (centiseconds) Debian's ffmpeg and ffprobe read from a GIF."""
    raw = decoded_frames(path, "rgb24", "-fps_mode", "passthrough")
    width, height = size
    frames = list(np.frombuffer(raw, dtype=np.uint8).reshape(-1, height, width, 3))
    command = [ffprobe_exe(), "-v", "error", "-select_streams", "v:0", "-of", "csv=p=0"]
    command += ["-show_entries", "packet=duration", str(path)]
    listed = subprocess.run(command, capture_output=True, text=True, check=True).stdout
    return frames, [int(line) for line in listed.split()]


def test_a_later_trigger_is_stored_as_the_box_that_changed_and_decodes_whole(
    tmp_path: Path,
) -> None:
    images, _ = sequence_images(GEOMETRY, triggers=1, blur=13)
    changed = images["trigger-1"].copy()
    changed[40:70, 30:90] = images["bias"][40:70, 30:90]
    images["trigger-2"] = changed
    frames = frames_of(images)
    plan = gif_plan(timeline_of(("bias", 200), ("trigger-1", 50), ("trigger-2", 70)))
    assert [box for _, box in shown_frames(frames, plan)] == [
        (0, 0, 200, 150),
        (0, 0, 200, 150),
        changed_box(frames["trigger-1"], frames["trigger-2"]),
    ]
    left, top, right, bottom = changed_box(frames["trigger-1"], frames["trigger-2"]) or (0,) * 4
    assert 30 <= left < right <= 90 and 40 <= top < bottom <= 70
    path = tmp_path / "out.gif"
    write_gif(path, frames, plan)
    _, pillow_frames, durations = read_gif(path)
    debian_frames, debian_delays = debian_decoded(path, (200, 150))
    for decoded in (pillow_frames, debian_frames):
        assert len(decoded) == 3
        for frame, name in zip(decoded, ["bias", "trigger-1", "trigger-2"], strict=True):
            assert np.array_equal(frame, images[name])
    assert durations == [2000, 500, 700] and debian_delays == [200, 50, 70]


def test_two_segments_showing_one_picture_are_one_frame_of_their_summed_delay(
    tmp_path: Path,
) -> None:
    images, _ = sequence_images(GEOMETRY, triggers=1)
    images["trigger-2"] = images["trigger-1"].copy()  # two targets, one trigger image
    frames = frames_of(images)
    timeline = timeline_of(("bias", 300), ("trigger-1", 150), ("trigger-2", 500))
    path = tmp_path / "out.gif"
    write_gif(path, frames, gif_plan(timeline))
    _, decoded, durations = read_gif(path)
    assert len(decoded) == 2 and durations == [3000, 6500]
    assert np.array_equal(decoded[1], images["trigger-2"])
    # Past the 16-bit delay field the picture is stored twice, each with its own delay.
    long = timeline_of(("bias", 300), ("trigger-1", 40000), ("trigger-2", 30000))
    shown = shown_frames(frames, gif_plan(long))
    assert [frame.centiseconds for frame, _ in shown] == [300, 40000, 30000]


def test_the_whole_box_is_known_from_the_edges_and_none_when_nothing_changed() -> None:
    images, _ = sequence_images(GEOMETRY, triggers=1)
    frames = frames_of(images)
    assert changed_box(frames["bias"], frames["trigger-1"]) == (0, 0, 200, 150)
    assert changed_box(frames["bias"], frames["bias"]) is None
    one_pixel = images["bias"].copy()
    one_pixel[149, 0] = 255 - one_pixel[149, 0]
    assert changed_box(frames["bias"], palette_frame(one_pixel)) == (0, 149, 1, 150)


def test_normal_viewing_puts_the_trigger_first(tmp_path: Path) -> None:
    images, _ = sequence_images(GEOMETRY)
    path = tmp_path / "out.gif"
    write_gif(path, frames_of(images), gif_plan(plan(Timing(order="normal"), 1).timeline))
    _, frames, durations = read_gif(path)
    assert np.array_equal(frames[0], images["trigger-1"])
    assert np.array_equal(frames[1], images["bias"])
    assert durations == [5000, 20000]


def test_durations_off_the_10_ms_grid_are_rounded_and_reported() -> None:
    # 1.5 s at 25 fps is 38 frames (the cut rounds), 1520 ms: on the grid. At 60 fps
    # 1/6 s gives 10 frames, 166.67 ms: stored as 170 ms, with a note.
    timeline = plan(Timing(fps=60, trigger_seconds=(Fraction(1, 6),)), 1).timeline
    gif = gif_plan(timeline)
    assert [frame.centiseconds for frame in gif.frames] == [2000, 17]
    assert len(gif.notes) == 1 and "170 ms" in gif.notes[0] and "10 ms steps" in gif.notes[0]


@pytest.mark.parametrize(("plays", "stored"), [(2, 1), (5, 4)])
def test_loop_n_plays_the_sequence_n_times(tmp_path: Path, plays: int, stored: int) -> None:
    images, _ = sequence_images(GEOMETRY)
    path = tmp_path / "out.gif"
    write_gif(path, frames_of(images), gif_plan(plan(Timing(), 1).timeline, loop=plays))
    # GIF stores the repeats after the first play.
    assert Image.open(path).info["loop"] == stored


def test_loop_1_plays_once_without_a_loop_extension(tmp_path: Path) -> None:
    images, _ = sequence_images(GEOMETRY)
    path = tmp_path / "out.gif"
    write_gif(path, frames_of(images), gif_plan(plan(Timing(), 1).timeline, loop=1))
    assert "loop" not in Image.open(path).info


def test_a_negative_loop_is_refused() -> None:
    with pytest.raises(InputError, match="loop"):
        gif_plan(plan(Timing(), 1).timeline, loop=-1)


def test_an_image_with_more_than_256_colours_is_refused() -> None:
    image = np.zeros((20, 20, 3), dtype=np.uint8)
    image[..., 0] = np.arange(400).reshape(20, 20) % 256
    image[..., 1] = np.arange(400).reshape(20, 20) // 256
    with pytest.raises(OutputError, match="more than a GIF frame's 256"):
        palette_frame(image)


def test_the_exact_pixels_are_the_cell_centres_and_the_crosshair() -> None:
    for geometry in (
        Geometry(),
        Geometry(802, 600, 13),
        Geometry(200, 150, 16),
        Geometry(30, 16, 5),
    ):
        width, height, square = geometry.width, geometry.height, geometry.square
        assert np.array_equal(cell_centre_mask(geometry), every_cell_centre(width, height, square))
        assert np.array_equal(
            crosshair_mask(geometry, Crosshair()), default_crosshair(width, height)
        )


def grey_ramp_image() -> tuple[np.ndarray, np.ndarray]:
    """Two rows of every grey 0..255 (g + 1 columns of grey g), green over the start of one.

    257 colours; grey 1 is left on 2 pixels, grey 0 on 1 (kept exact), green on 5.
    """
    greys = np.concatenate([np.full(g + 1, g) for g in range(256)]).astype(np.uint8)
    image = np.repeat(greys[None, :, None], 3, axis=2).repeat(2, axis=0)
    image[1, :5] = (0, 255, 0)
    exact = np.zeros(image.shape[:2], dtype=bool)
    exact[1, :5] = True  # the green
    exact[0, 0] = True  # grey 0, the least used
    return image, exact


def test_fitting_merges_the_least_used_free_grey_into_its_neighbour() -> None:
    image, exact = grey_ramp_image()
    fitted, merge = fit_palette(image, exact)
    assert len(np.unique(fitted.reshape(-1, 3), axis=0)) == MAX_COLOURS
    # Grey 0 must stay; grey 1, on 2 pixels in row 0, is the least used of the others.
    assert merge.merged in (
        (((1, 1, 1), (0, 0, 0)),),
        (((1, 1, 1), (2, 2, 2)),),
    )
    changed = np.any(fitted != image, axis=2)
    assert changed.sum() == merge.pixels == 2
    assert np.all(image[changed] == 1)
    assert np.abs(fitted.astype(int) - image).max() == merge.largest_change == 1
    assert np.array_equal(fitted[exact], image[exact])


def test_an_image_that_fits_is_left_as_it_is() -> None:
    image, exact = grey_ramp_image()
    image[1, :5] = 7  # no green: 256 greys
    fitted, merge = fit_palette(image, exact)
    assert fitted is image and merge.merged == () and merge.pixels == 0


@pytest.mark.slow
def test_an_f2_gif_keeps_cell_centres_and_crosshair_exact_and_says_what_changed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Black blurred against white gives all 256 greys, and the crosshair adds green.
    stills, out = tmp_path / "stills", tmp_path / "x.gif"
    args = ["render", "--text", "hello", "--rules", "f2", "--stills", str(stills)]
    assert main([*args, "-o", str(out)]) == 0
    _, frames, _ = read_gif(out)
    bias = np.asarray(Image.open(stills / "bias.png"))
    trigger = np.asarray(Image.open(stills / "trigger-1.png"))
    assert len(np.unique(trigger.reshape(-1, 3), axis=0)) > MAX_COLOURS
    assert np.array_equal(frames[0], bias)
    exact = every_cell_centre(800, 600, 25) | default_crosshair(800, 600)
    assert np.array_equal(frames[1][exact], trigger[exact])
    difference = np.abs(frames[1].astype(int) - trigger)
    assert difference.max() == 1
    changed = int(np.any(difference > 0, axis=2).sum())
    err = capsys.readouterr().err
    note = re.search(r"note: trigger-1: .* changing (\d+) pixels by at most 1/255", err)
    assert note is not None and int(note.group(1)) == changed
    assert "--profile exact MP4 or --blur 1 gives exact pixels" in err
    merges = json.loads(out.with_suffix(".json").read_text())["palette_merges"]
    assert list(merges) == ["trigger-1"] and merges["trigger-1"]["pixels"] == changed


@pytest.mark.slow
def test_a_gif_within_256_colours_is_exact_and_merges_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    stills, out = tmp_path / "stills", tmp_path / "x.gif"
    assert main(["render", "--text", "hello", "--stills", str(stills), "-o", str(out)]) == 0
    _, frames, _ = read_gif(out)
    trigger = np.asarray(Image.open(stills / "trigger-1.png"))
    assert 100 < len(np.unique(trigger.reshape(-1, 3), axis=0)) <= MAX_COLOURS
    for frame, name in zip(frames, ("bias", "trigger-1"), strict=True):
        assert np.array_equal(frame, np.asarray(Image.open(stills / f"{name}.png")))
    assert "GIF frame holds" not in capsys.readouterr().err
    assert json.loads(out.with_suffix(".json").read_text())["palette_merges"] == {}


def test_the_f2_symbol_preset_writes_a_gif(tmp_path: Path) -> None:
    out = tmp_path / "example.gif"
    assert main(["render", "video-example-3-f2-symbol-pattern", "-o", str(out)]) == 0
    assert Image.open(out).n_frames == 2
