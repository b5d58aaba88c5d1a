"""GIF output, decoded: exact palette and pixels, one frame per segment, durations, loops."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageSequence
from videotools import sequence_images

from afterimage_video.errors import InputError, OutputError
from afterimage_video.gif import gif_plan, palette_image, write_gif
from afterimage_video.grid import Geometry
from afterimage_video.timeline import Timing, plan

GEOMETRY = Geometry(200, 150, 25)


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
    write_gif(path, images, gif_plan(timeline))
    gif, frames, durations = read_gif(path)
    assert len(frames) == 3
    for frame, name in zip(frames, ["bias", "trigger-1", "trigger-2"], strict=True):
        assert np.array_equal(frame, images[name])
    assert durations == [30000, 1500, 5000]
    assert gif.info["loop"] == 0  # forever


def test_the_palette_holds_the_exact_greys_and_the_crosshair_green(tmp_path: Path) -> None:
    images, _ = sequence_images(GEOMETRY, blur=13)
    path = tmp_path / "out.gif"
    write_gif(path, images, gif_plan(plan(Timing(), 1).timeline))
    gif = Image.open(path)
    palette = np.array(gif.getpalette(), dtype=np.uint8).reshape(-1, 3)
    stored = {tuple(colour) for colour in palette.tolist()}
    wanted = {tuple(c) for c in np.unique(images["bias"].reshape(-1, 3), axis=0).tolist()}
    assert (0, 255, 0) in wanted
    assert wanted <= stored


def test_normal_viewing_puts_the_trigger_first(tmp_path: Path) -> None:
    images, _ = sequence_images(GEOMETRY)
    path = tmp_path / "out.gif"
    write_gif(path, images, gif_plan(plan(Timing(order="normal"), 1).timeline))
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
    write_gif(path, images, gif_plan(plan(Timing(), 1).timeline, loop=plays))
    # GIF stores the repeats after the first play.
    assert Image.open(path).info["loop"] == stored


def test_loop_1_plays_once_without_a_loop_extension(tmp_path: Path) -> None:
    images, _ = sequence_images(GEOMETRY)
    path = tmp_path / "out.gif"
    write_gif(path, images, gif_plan(plan(Timing(), 1).timeline, loop=1))
    assert "loop" not in Image.open(path).info


def test_a_negative_loop_is_refused() -> None:
    with pytest.raises(InputError, match="loop"):
        gif_plan(plan(Timing(), 1).timeline, loop=-1)


def test_an_image_with_more_than_256_colours_is_refused() -> None:
    image = np.zeros((20, 20, 3), dtype=np.uint8)
    image[..., 0] = np.arange(400).reshape(20, 20) % 256
    image[..., 1] = np.arange(400).reshape(20, 20) // 256
    with pytest.raises(OutputError, match="more than a GIF frame's 256"):
        palette_image(image)
