"""MP4 output, decoded: exact frame counts and cuts, greys at cell centres, lossless profile."""

from __future__ import annotations

import json
import subprocess
from dataclasses import replace
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image
from videotools import (
    away_from_crosshair,
    cell_centres,
    decode,
    default_crosshair,
    every_cell_centre,
    ffmpeg_info,
    keyframe_count,
    sequence_images,
)

from afterimage_video.cli.main import main
from afterimage_video.errors import InputError, InternalError
from afterimage_video.grid import Geometry
from afterimage_video.output.codec import h264, nal, still, yuv
from afterimage_video.output.codec.still import chunk_lengths
from afterimage_video.output.export.mp4_options import Mp4Options
from afterimage_video.output.export.mp4_probes import crf_steps
from afterimage_video.output.timing.timeline import Timing, plan
from afterimage_video.output.writers import mp4
from afterimage_video.output.writers.mp4 import write_mp4
from afterimage_video.rendering.pipeline import RenderSettings, render
from afterimage_video.shapes.target import TextTarget

SMALL = Geometry(160, 120, 10)


def short_timing(**changes: object) -> Timing:
    values: dict[str, object] = {
        "fps": 10,
        "bias_seconds": Fraction(2),
        "trigger_seconds": (Fraction(1),),
    }
    values.update(changes)
    return Timing(**values)  # type: ignore[arg-type]


def which_image(frame: np.ndarray, images: dict[str, np.ndarray]) -> str:
    """The image a decoded frame is closest to."""
    distances = {name: np.abs(frame.astype(int) - image).mean() for name, image in images.items()}
    return min(distances, key=lambda name: distances[name])


def test_each_segment_starts_on_its_frame_and_holds_its_image(tmp_path: Path) -> None:
    images, _ = sequence_images(SMALL, triggers=2)
    timeline = plan(short_timing(trigger_seconds=(Fraction(3, 2), Fraction(1))), 2).timeline
    path = tmp_path / "out.mp4"
    write_mp4(path, images, timeline, Mp4Options())
    meta, frames = decode(path)
    assert meta["size"] == (160, 120)
    assert len(frames) == timeline.frame_count == 20 + 15 + 10
    shown = [which_image(frame, images) for frame in frames]
    assert shown == ["bias"] * 20 + ["trigger-1"] * 15 + ["trigger-2"] * 10


def test_cell_centre_greys_stay_within_2_of_the_stills_in_every_frame(tmp_path: Path) -> None:
    geometry = Geometry(200, 150, 25)
    images, greys = sequence_images(geometry, blur=13)
    timeline = plan(short_timing(), 1).timeline
    path = tmp_path / "out.mp4"
    write_mp4(path, images, timeline, Mp4Options())
    _, frames = decode(path)
    rows, columns = away_from_crosshair(geometry, *cell_centres(geometry))
    for index, frame in enumerate(frames):
        name = "bias" if index < 20 else "trigger-1"
        expected = images[name][np.ix_(rows, columns)].astype(int)
        # The stills' cell centres are the cells' own greys (m >= n keeps them flat).
        assert set(np.unique(expected[..., 0])) <= set(np.unique(greys[name]))
        got = frame[np.ix_(rows, columns)].astype(int)
        assert np.abs(got - expected).max() <= 2, f"frame {index}"


def test_the_browser_profile_is_h264_high_yuv420p_and_keeps_the_size(tmp_path: Path) -> None:
    images, _ = sequence_images(Geometry(200, 150, 25))
    path = tmp_path / "out.mp4"
    write_mp4(path, images, plan(short_timing(), 1).timeline, Mp4Options())
    info = ffmpeg_info(path)
    assert "h264 (High)" in info
    assert "yuv420p(tv, bt709" in info
    assert "200x150" in info  # 150 is no multiple of 16: not rescaled
    data = path.read_bytes()
    assert data.index(b"moov") < data.index(b"mdat")  # faststart: playable while loading


def test_the_exact_profile_decodes_to_the_stills_pixel_for_pixel(tmp_path: Path) -> None:
    images, _ = sequence_images(SMALL)
    timeline = plan(short_timing(), 1).timeline
    path = tmp_path / "out.mp4"
    write_mp4(path, images, timeline, Mp4Options(profile="exact"))
    _, frames = decode(path)
    assert len(frames) == 30
    green = np.all(images["bias"] == (0, 255, 0), axis=2)
    assert green.sum() >= 2 * 40 - 1  # both hairlines are in the image
    for index, frame in enumerate(frames):
        expected = images["bias" if index < 20 else "trigger-1"]
        assert np.array_equal(frame, expected), f"frame {index}"
    assert "High 4:4:4 Predictive" in ffmpeg_info(path)


def test_long_segments_keep_a_keyframe_every_two_seconds(tmp_path: Path) -> None:
    images, _ = sequence_images(SMALL)
    timeline = plan(short_timing(bias_seconds=Fraction(9)), 1).timeline
    path = tmp_path / "out.mp4"
    write_mp4(path, images, timeline, Mp4Options())
    # 9 s of bias in chunks of at most 2 s: 5 keyframes; the 1 s trigger: 1.
    assert keyframe_count(path) == 6
    _, frames = decode(path)
    assert len(frames) == 100
    assert all(np.array_equal(frames[i], frames[0]) for i in range(90))


def test_repeats_beyond_the_frame_number_wrap_still_decode_to_the_same_picture(
    tmp_path: Path,
) -> None:
    # frame_num counts modulo 16 here; a 5 s keyframe interval repeats 49 frames per chunk.
    images, _ = sequence_images(SMALL)
    timeline = plan(short_timing(bias_seconds=Fraction(5)), 1).timeline
    path = tmp_path / "out.mp4"
    write_mp4(path, images, timeline, Mp4Options(profile="exact", keyframe_seconds=Fraction(5)))
    _, frames = decode(path)
    assert len(frames) == 60
    assert all(np.array_equal(frame, images["bias"]) for frame in frames[:50])
    assert keyframe_count(path) == 2


@pytest.mark.slow
def test_the_same_input_gives_the_same_file(tmp_path: Path) -> None:
    images, _ = sequence_images(SMALL)
    timeline = plan(short_timing(), 1).timeline
    write_mp4(tmp_path / "a.mp4", images, timeline, Mp4Options())
    write_mp4(tmp_path / "b.mp4", images, timeline, Mp4Options())
    assert (tmp_path / "a.mp4").read_bytes() == (tmp_path / "b.mp4").read_bytes()


def test_an_odd_size_is_refused_by_the_browser_profile_and_taken_by_exact(tmp_path: Path) -> None:
    geometry = Geometry(81, 61, 10)
    images, _ = sequence_images(geometry, blur=3)
    timeline = plan(short_timing(bias_seconds=Fraction(1)), 1).timeline
    with pytest.raises(InputError, match="even width and height"):
        write_mp4(tmp_path / "a.mp4", images, timeline, Mp4Options())
    write_mp4(tmp_path / "b.mp4", images, timeline, Mp4Options(profile="exact"))
    _, frames = decode(tmp_path / "b.mp4")
    assert np.array_equal(frames[0], images["bias"])


@given(frames=st.integers(1, 5000), longest=st.integers(1, 300))
def test_chunks_cover_a_segment_exactly_and_never_exceed_the_interval(
    frames: int, longest: int
) -> None:
    lengths = chunk_lengths(frames, longest)
    assert sum(lengths) == frames
    assert max(lengths) <= longest
    assert max(lengths) - min(lengths) <= 1
    assert len(lengths) == -(-frames // longest)


@settings(max_examples=200)
@given(st.binary(min_size=1, max_size=64))
def test_emulation_prevention_round_trips(payload: bytes) -> None:
    escaped = nal.to_nal(payload)
    assert b"\x00\x00\x00" not in escaped and b"\x00\x00\x01" not in escaped
    assert b"\x00\x00\x02" not in escaped
    assert nal.to_rbsp(escaped) == payload


def test_rewriting_frame_num_changes_that_field_only() -> None:
    facts = h264.StreamFacts(log2_max_frame_num=4, pic_order_cnt_type=2, frame_mbs_only=True)
    # NAL header 0x41 (P slice), then ue(0) ue(5) ue(0) = 1 00110 1, frame_num 0001, data.
    rbsp = bytes([0x41, 0b10011010, 0b00110101, 0xAB])
    for number in range(20):
        patched = h264.with_frame_num(rbsp, number, facts)
        assert h264.slice_frame_num(patched, facts) == number % 16
        assert nal.to_rbsp(patched)[3:] == rbsp[3:]


def drifting_repeat(images: dict[str, np.ndarray]) -> tuple[dict[int, bytes], bytes]:
    """x264's own P frame from the bias to the trigger, and the units of the bias's picture:
    a "repeat" that changes the picture."""
    frames = yuv.to_yuv420p(images["bias"]) + yuv.to_yuv420p(images["trigger-1"])
    stream = mp4.encode_frames(frames, "yuv420p", (160, 120), 2, 10, Mp4Options())
    first, second = h264.access_units(stream)
    units = {h264.nal_type(unit): unit for unit in first}
    (changing,) = [unit for unit in second if h264.nal_type(unit) == h264.NAL_SLICE]
    return units, changing


def test_a_repeat_frame_that_changes_the_picture_is_caught() -> None:
    # x264's own P frame between two different images carries the change, and
    # repeating it would drift; the decoding check must refuse it as a repeat.
    images, _ = sequence_images(SMALL)
    units, changing = drifting_repeat(images)
    facts = h264.sequence_facts(units[h264.NAL_SPS])
    drifting = h264.StillStream(
        units[h264.NAL_SPS], units[h264.NAL_PPS], units[h264.NAL_IDR], changing, facts
    )
    # Not the input's doing: an internal error, with the command that decoded the copies.
    with pytest.raises(InternalError, match=r"^x264's repeat frame is not an exact copy") as raised:
        mp4.check_repeats([drifting])
    assert raised.value.command is not None and "framecrc" in raised.value.command
    good = mp4.encode_still(images["bias"], 10, Mp4Options()).stream
    mp4.check_repeats([good])


def test_a_repeat_slice_the_decoder_cannot_read_is_caught() -> None:
    # A decoder conceals a broken slice by showing the last picture again, which looks
    # just like a good copy: the check must stop at the error instead.
    images, _ = sequence_images(SMALL)
    good = mp4.encode_still(images["bias"], 10, Mp4Options()).stream
    broken = good.repeat[:-3] + bytes([good.repeat[-3] ^ 0x5A]) + good.repeat[-2:]
    with pytest.raises(InternalError, match="ffmpeg failed while checking") as raised:
        mp4.check_repeats([replace(good, repeat=broken)])
    assert raised.value.command is not None and "explode" in raised.value.command


@pytest.mark.parametrize(
    ("options", "size"),
    [
        (Mp4Options(), (160, 120)),
        (Mp4Options(crf=1), (170, 126)),  # the lowest crf; not whole macroblocks
        (Mp4Options(crf=51), (160, 120)),  # the highest
        (Mp4Options(preset="ultrafast"), (160, 120)),  # CAVLC: a skip run, not CABAC
        (Mp4Options(preset="placebo"), (160, 120)),
        (Mp4Options(profile="exact"), (161, 121)),  # High 4:4:4, lossless, odd sizes
    ],
)
def test_the_skipped_p_slice_copies_its_reference_for_every_encoder_setting(
    options: Mp4Options, size: tuple[int, int]
) -> None:
    # The slice is written by us, from the encoder's parameter sets: every setting that
    # changes them (entropy coder, weighted prediction, QP, chroma format) must still give
    # a slice the decoder reads without error, as a copy of the IDR picture.
    rendered = render(
        RenderSettings(
            targets=(TextTarget("hi", letter_height=5),),
            geometry=Geometry(width=size[0], height=size[1], square=10),
            blur=5,
        )
    )
    still = mp4.encode_still(rendered.trigger_images[0], 10, options)
    pps = h264.picture_facts(still.stream.pps)
    assert pps.cabac == (options.preset != "ultrafast")
    assert h264.nal_type(still.stream.repeat) == h264.NAL_SLICE
    mp4.check_repeats([still.stream])


def test_yuv_conversion_is_bt709_limited_range() -> None:
    # Textbook BT.709 limited-range values: grey g -> Y = 16 + 219 g / 255 with no chroma;
    # pure green (0, 255, 0) -> (Y, Cb, Cr) = (173, 42, 26).
    image = np.zeros((2, 4, 3), dtype=np.uint8)
    image[:, :2] = 128
    image[:, 2:] = (0, 255, 0)
    planes = np.frombuffer(yuv.to_yuv420p(image), dtype=np.uint8)
    luma, cb, cr = planes[:8].reshape(2, 4), planes[8:10], planes[10:12]
    assert luma[:, :2].tolist() == [[126, 126], [126, 126]]  # 16 + 219 x 128 / 255 = 125.9
    assert luma[:, 2:].tolist() == [[173, 173], [173, 173]]
    assert cb.tolist() == [128, 42]
    assert cr.tolist() == [128, 26]


def test_crf_steps_go_down_to_the_browser_profiles_lowest() -> None:
    assert crf_steps(18) == (18, 16, 14, 12, 10, 8, 6, 4, 2, 1)
    assert crf_steps(2.5) == (2.5, 1)
    assert crf_steps(1) == (1,)


def test_a_crf_below_1_is_refused_by_the_browser_profile_only() -> None:
    # x264 codes crf < 1 losslessly, which the High profile cannot carry.
    with pytest.raises(InputError, match=r"crf 0\.5: the browser profile.s lowest is 1"):
        Mp4Options(crf=0.5)
    assert Mp4Options(profile="exact", crf=0).crf == 0


def test_decoded_rgb_inverts_the_yuv_conversion_within_rounding() -> None:
    # Every grey, and pure green, back through the inverse: within half a luma step
    # (255 / 219 / 2 = 0.58) for greys; the chroma's rounding adds a little for green.
    image = np.zeros((2, 258, 3), dtype=np.uint8)
    image[:, :256] = np.arange(256, dtype=np.uint8)[:, None]
    image[:, 256:] = (0, 255, 0)
    ys, xs = np.nonzero(np.ones((2, 258), dtype=bool))
    decoded = yuv.decoded_rgb_at(yuv.to_yuv420p(image), (258, 2), ys, xs)
    errors = np.abs(decoded - image[ys, xs])
    assert errors[xs < 256].max() <= 255 / 219 / 2 + 1e-9
    assert errors[xs >= 256].max() < 2


@pytest.mark.slow
@pytest.mark.parametrize("square", [13, 16])
def test_every_cell_centre_of_every_frame_decodes_within_2_at_small_squares(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], square: int
) -> None:
    # With m = n = 13 (or m = 16) the blur bands crowd each centre: at x264's crf 18
    # some decode 3 or 4 greys off; those images must be coded at a lower crf.
    stills = tmp_path / "d"
    out = stills / "v.mp4"
    args = ["render", "--text", "hi", "--square", str(square), "--blur", "13", "--fps", "10"]
    args += ["--bias-seconds", "1", "--trigger-seconds", "1", "--stills", str(stills)]
    assert main([*args, "-o", str(out)]) == 0
    _, frames = decode(out)
    assert len(frames) == 20
    probes = every_cell_centre(800, 600, square) & ~default_crosshair(800, 600)
    assert probes.sum() > 1500
    bias = np.asarray(Image.open(stills / "bias.png")).astype(int)
    trigger = np.asarray(Image.open(stills / "trigger-1.png")).astype(int)
    for index, frame in enumerate(frames):
        still = bias if index < 10 else trigger
        error = np.abs(frame[probes].astype(int) - still[probes]).max()
        assert error <= 2, f"frame {index}: {error}/255 off"
    crf_used = json.loads(out.with_suffix(".json").read_text())["crf_used"]
    assert crf_used["trigger-1"] < 18
    err = capsys.readouterr().err
    assert f"trigger-1: coded at crf {crf_used['trigger-1']:g} instead of 18" in err


def test_repeats_stay_exact_when_the_size_is_not_whole_macroblocks() -> None:
    # 600 rows are 37.5 macroblocks. Left to pad the frame itself, x264 would code the
    # difference between the keyframe's decoded padding and the P source's repeated edge
    # (at 10 fps and crf 18 for this image), and deblocking would carry it into row 599.
    settings = RenderSettings(targets=(TextTarget("hi"),), geometry=Geometry(800, 600, 13), blur=13)
    trigger = render(settings).trigger_images[0]
    still = mp4.encode_still(trigger, 10, Mp4Options(crf=18))
    assert still.crf == 18
    mp4.check_repeats([still.stream])


@settings(max_examples=80, deadline=None)
@given(
    halves=st.tuples(st.integers(1, 40), st.integers(1, 40)),
    blocks=st.booleans(),
    green=st.booleans(),
    seed=st.integers(0, 2**32 - 1),
)
def test_grey_bands_looked_up_equal_the_conversion(
    halves: tuple[int, int], blocks: bool, green: bool, seed: int
) -> None:
    # Bands of greys take each grey's luma from a table, and no chroma; what they give must
    # be what the arithmetic gives, mixed 2 x 2 blocks and a band with the green included.
    rng = np.random.default_rng(seed)
    height, width = 2 * halves[0], 2 * halves[1]
    greys = rng.integers(0, 256, size=(height, width)).astype(np.uint8)
    if blocks:  # 2 x 2 blocks of one grey, as most of a trigger image is
        greys = np.repeat(np.repeat(greys[::2, ::2], 2, axis=0), 2, axis=1)
    image = np.repeat(greys[:, :, np.newaxis], 3, axis=2)
    if green:
        image[rng.integers(height), rng.integers(width)] = (0, 255, 0)
    assert yuv._yuv_rows(image) == yuv._yuv_band(image)


def test_a_sequence_takes_two_ffmpeg_runs_however_many_images(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # One run codes (and decodes) every image's keyframe, one muxes and checks the copies:
    # a bias and three triggers take two ffmpeg processes, not one or more an image.
    images, _ = sequence_images(SMALL, triggers=3)
    started: list[str] = []
    commands: list[list[str]] = []
    real_popen = subprocess.Popen

    def popen(command: list[str], **kwargs: Any) -> Any:  # subprocess.run starts one too
        started.append(command[-1])
        commands.append(command)
        return real_popen(command, **kwargs)

    monkeypatch.setattr(subprocess, "Popen", popen)
    path = tmp_path / "four.mp4"
    timing = short_timing(trigger_seconds=(Fraction(1), Fraction(1), Fraction(1)))
    write_mp4(path, images, plan(timing, 3).timeline, Mp4Options())
    monkeypatch.undo()
    # Coding (its last output the fourth decoded picture), then muxing into a temporary
    # name beside the output while checking the copies.
    assert [Path(last).name for last in started] == ["3.yuv", "check.framecrc"]
    assert any(Path(word).parent == tmp_path for word in commands[1] if word.endswith(".mp4"))
    _, frames = decode(path)
    shown = [which_image(frame, images) for frame in frames]
    assert shown == ["bias"] * 20 + ["trigger-1"] * 10 + ["trigger-2"] * 10 + ["trigger-3"] * 10


def test_the_muxing_run_refuses_a_repeat_that_drifts_or_cannot_be_read(tmp_path: Path) -> None:
    # The copies are checked in the run that muxes: a repeat frame that changes the picture,
    # or one the decoder cannot read, fails the mux instead of landing in the file.
    images, _ = sequence_images(SMALL)
    units, changing = drifting_repeat(images)
    still = mp4.encode_still(images["bias"], 10, Mp4Options())
    drifting = replace(still.stream, idr=units[h264.NAL_IDR], repeat=changing)
    broken_repeat = still.stream.repeat[:-3] + bytes([still.stream.repeat[-3] ^ 0x5A])
    broken = replace(still.stream, repeat=broken_repeat + still.stream.repeat[-2:])
    timeline = plan(short_timing(), 1).timeline
    for stream_, expected in ((drifting, "not an exact copy"), (broken, "while muxing and")):
        coded = replace(still, stream=stream_)
        video = mp4.Mp4Video({"bias": coded, "trigger-1": coded}, timeline, Mp4Options())
        with pytest.raises(InternalError, match=expected) as raised:
            mp4.mux_mp4(tmp_path / "out.mp4", video)
        assert raised.value.command is not None and "pipe:0" in raised.value.command
    good = mp4.Mp4Video({"bias": still, "trigger-1": still}, timeline, Mp4Options())
    mp4.mux_mp4(tmp_path / "good.mp4", good)
    assert len(decode(tmp_path / "good.mp4")[1]) == timeline.frame_count


@pytest.mark.parametrize("profile", ["browser", "hevc"])
def test_copies_that_decode_wrong_are_an_internal_error_to_report_and_nothing_written(
    run_cli,  # type: ignore[no-untyped-def]
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    profile: str,
) -> None:
    """An encoder's output that breaks the writers' check is no fault of the input: exit
    status 1 (not 2), the traceback, the command that decoded the copies, a request to report
    it; and no file."""
    monkeypatch.setattr(still, "copies_exact", lambda checksums, images: False)
    out = tmp_path / "out" / "clip.mp4"
    out.parent.mkdir()
    args = ["render", "--text", "hi", "--size", "160x120", "--square", "10", "--blur", "7"]
    status, _, err = run_cli(*args, "--fps", "10", "--profile", profile, "-o", out)
    assert status == 1
    assert err.startswith("Traceback (most recent call last):")
    encoder = "x265" if profile == "hevc" else "x264"
    error, command, request = err.splitlines()[-3:]
    assert error.startswith(
        f"afterimage-video: internal error: {out}: {encoder}'s repeat frame is not an exact copy"
    )
    assert command.startswith("afterimage-video: the command was: ") and "framecrc" in command
    assert request.endswith("please report it with the lines above")
    assert list(out.parent.iterdir()) == []
