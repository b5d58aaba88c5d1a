"""Every case of the table (cases.py) against what the standards demand, read with tools
nobody here wrote: OpenH264 (through GStreamer) and libde265 decode every frame,
Debian's ffmpeg traces the syntax (7.4.3, frame_num, picture order counts,
levels, VUI timing), and the container's tables are read from the boxes
(boxes.py) against the bitstream and the plan.
"""

from __future__ import annotations

import itertools
import subprocess
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conformance import bitstream, boxes
from conformance.cases import CASES, PICTURE, REFUSED, Case, Rendered, rendered
from conformance.decoders import ffmpeg_frames, libde265_frames, openh264_frames
from PIL import Image
from probe import video_stream
from videotools import every_cell_centre

from afterimage_video.cli.main import main
from afterimage_video.output.codec import h264_level

pytestmark = pytest.mark.slow
MP4 = [case.name for case in CASES if case.output.endswith(".mp4")]
H264 = [case.name for case in CASES if case.profile in ("browser", "exact")]
BROWSER = [case.name for case in CASES if case.profile == "browser"]
HEVC = [case.name for case in CASES if case.profile == "hevc"]
MOV = [case.name for case in CASES if case.output.endswith(".mov")]
QUICKTIME = MP4 + MOV
LOSSLESS = [
    case.name for case in CASES if case.profile in ("exact", "archive") and not case.playlist
]
# Children of a video sample description that QuickTime (and ISO/IEC 14496-15 for avcC,
# hvcC; Avid for DNxHR's ACLR, APRG, ARES, ADHR) defines: no FFmpeg-private atom (glbl).
DEFINED_ENTRY_ATOMS = {b"avcC", b"hvcC", b"btrt", b"colr", b"fiel", b"pasp", b"clap", b"gama"}
DEFINED_ENTRY_ATOMS |= {b"ACLR", b"APRG", b"ARES", b"ADHR"}
# SMPTE RDD 36's codes in a ProRes frame header (primaries, transfer, matrix): unknown or
# unspecified, BT.709, the others of SDR video and the HDR ones; no 13 (sRGB).
PRORES_CODES = ({0, 1, 2, 5, 6, 9, 11, 12}, {0, 1, 2, 16, 18}, {0, 1, 2, 6, 9})
# QuickTime's nclc table (QTFF, 'colr'): primaries, transfer, matrix.
NCLC_CODES = ({1, 2, 5, 6, 9}, {1, 2, 7}, {1, 2, 6, 7, 9})


def planned_images(manifest: dict[str, Any]) -> list[str]:
    """The image of each frame, as the manifest plans it."""
    names = [[s["image"]] * s["frame_count"] for s in manifest["segments"]]
    return list(itertools.chain.from_iterable(names))


def assert_frames_follow_plan(frames: np.ndarray[Any, Any], manifest: dict[str, Any]) -> None:
    """As many frames as planned, and every frame of an image the same picture."""
    images = planned_images(manifest)
    assert len(frames) == manifest["frame_count"] == len(images)
    first: dict[str, int] = {}
    for index, image in enumerate(images):
        first.setdefault(image, index)
        assert np.array_equal(frames[index], frames[first[image]]), f"frame {index} ({image})"


def still(result: Rendered, image: str) -> np.ndarray[Any, Any]:
    assert result.stills is not None
    return np.asarray(Image.open(result.stills / f"{image}.png").convert("RGB"))


@pytest.mark.parametrize("name", H264 + HEVC)
def test_an_independent_decoder_decodes_every_planned_frame_as_ffmpeg_does(name: str) -> None:
    result = rendered(name)
    width, height = result.case.dimensions
    if result.case.profile == "hevc":
        frames = libde265_frames(result.path, width, height)
    elif result.case.profile == "browser":
        frames = openh264_frames(result.path, width, height)
    else:  # OpenH264 decodes no 4:4:4; the lossless profile is checked against the stills
        frames = ffmpeg_frames(result.path, width, height, "gbrp")
    assert_frames_follow_plan(frames, result.manifest)
    if result.case.profile != "exact":
        # Every conforming decoder outputs the same pictures (H.264 and H.265 clause 8).
        assert np.array_equal(frames, ffmpeg_frames(result.path, width, height))


@pytest.mark.parametrize("name", [n for n in BROWSER + HEVC if "playlist" not in n])
def test_the_decoded_cell_centres_keep_the_stills_greys(name: str) -> None:
    result = rendered(name)
    width, height = result.case.dimensions
    frames = ffmpeg_frames(result.path, width, height)
    rows, columns = np.nonzero(flat_cell_centres(width, height))
    images = planned_images(result.manifest)
    for image in shown_stills(result):
        luma = frames[images.index(image)][: width * height].reshape(height, width)
        grey = still(result, image)[rows, columns, 0].astype(int)
        # As the writer's check reads it (MAX_GREY_ERROR): the grey decoded from limited-range
        # luma, rounded, within 2/255 of the still's.
        decoded = np.floor((luma[rows, columns].astype(int) - 16) * 255 / 219 + 0.5)
        assert np.abs(decoded - grey).max() <= 2, image


def shown_stills(result: Rendered) -> list[str]:
    """The images of the timeline that render's --stills wrote (bias and triggers)."""
    assert result.stills is not None
    images = dict.fromkeys(planned_images(result.manifest))
    return [image for image in images if (result.stills / f"{image}.png").exists()]


def flat_cell_centres(width: int, height: int) -> np.ndarray[Any, Any]:
    """Every cell's centre pixel (squares of 8, blur 3: flat there), away from the crosshair's
    box, which is drawn over the cells."""
    rows = np.abs(np.arange(height) - height // 2)[:, None] <= CROSSHAIR_REACH
    columns = np.abs(np.arange(width) - width // 2)[None, :] <= CROSSHAIR_REACH
    return every_cell_centre(width, height, 8) & ~(rows & columns)


CROSSHAIR_REACH = 30


@pytest.mark.parametrize("name", [*MOV, "archive-24-exhibition"])
def test_the_intra_files_decode_to_every_planned_frame(name: str) -> None:
    # No decoder of ProRes, DNxHR or FFV1 but FFmpeg's is packaged in Debian: its own
    # build (5.1), not the bundled ffmpeg that wrote them, decodes them.
    result = rendered(name)
    width, height = result.case.dimensions
    assert_frames_follow_plan(ffmpeg_frames(result.path, width, height, "rgb24"), result.manifest)


@pytest.mark.parametrize("name", LOSSLESS)
def test_lossless_files_decode_to_the_stills_exactly(name: str) -> None:
    result = rendered(name)
    width, height = result.case.dimensions
    raw = subprocess.run(
        [
            bitstream.ffmpeg_exe(),
            "-v",
            "error",
            "-i",
            str(result.path),
            "-map",
            "0:v",
            "-fps_mode",
            "passthrough",
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-",
        ],
        capture_output=True,
        check=True,
    ).stdout
    frames = np.frombuffer(raw, np.uint8).reshape(-1, height, width, 3)
    images = planned_images(result.manifest)
    assert len(frames) == len(images)
    shown = shown_stills(result)
    assert {"bias", "trigger-1"} <= set(shown)
    for index, image in enumerate(images):
        if image in shown:
            assert np.array_equal(frames[index], still(result, image)), f"frame {index}"


@pytest.mark.parametrize("name", H264)
def test_h264_numbering_follows_7_4_3_and_picture_order_count_type_2(name: str) -> None:
    stream = bitstream.trace(rendered(name).path)
    assert bitstream.h264_numbering_problems(stream) == []


@pytest.mark.parametrize("name", H264)
def test_h264_signals_the_lowest_level_whose_limits_the_stream_keeps(name: str) -> None:
    result = rendered(name)
    stream = bitstream.trace(result.path)
    profile, level_idc, width_mbs, height_mbs, buffering = bitstream.h264_picture(stream)
    fps = bitstream.h264_vui_rate(stream)
    sizes = [packet.size for packet in stream.packets]
    shape = h264_level.StreamShape(
        16 * width_mbs,
        16 * height_mbs,
        fps,
        profile,
        buffering,
        sizes[0],
        max(sizes[1:]),
        tuple((size, 1) for size in sizes),
    )
    level = h264_level.BY_IDC[level_idc]
    assert h264_level.level_problem(level, shape) is None
    lower = [lv for lv in h264_level.LEVELS if lv.idc < level.idc and lv.idc != 9]
    assert all(h264_level.level_problem(lv, shape) is not None for lv in lower), "not lowest"
    # A.3's fR: above 172 frames a second only levels 6 to 6.2, which are refused.
    assert level.idc < 60 and fps <= 172


@pytest.mark.parametrize("case", REFUSED, ids=str)
def test_h264_above_172_fps_is_refused_naming_hevc(
    tmp_path: Path, case: Case, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / case.output
    argv = ["render", *PICTURE, "--size", case.size, "--fps", case.fps, *case.timing]
    argv += ["--profile", str(case.profile), "-o", str(out)]
    with pytest.raises(SystemExit) as stopped:
        main(argv)
    assert stopped.value.code == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"afterimage-video: error: {case.fps} fps: H.264 allows at most 172")
    assert "--profile hevc" in line
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", HEVC)
def test_hevc_keeps_its_idrs_picture_order_counts_level_and_timing(name: str) -> None:
    result = rendered(name)
    stream = bitstream.trace(result.path)
    assert bitstream.hevc_problems(stream, result.case.rate) == []


@pytest.mark.parametrize("name", QUICKTIME)
def test_the_container_tables_agree_with_the_bitstream_and_the_plan(name: str) -> None:
    result = rendered(name)
    tables = boxes.video_tables(result.path)
    frames = result.manifest["frame_count"]
    assert len(tables.sizes) == len(tables.durations) == frames
    # Every frame as long, summing to the planned duration exactly; no edit list.
    assert len(set(tables.durations)) == 1
    assert Fraction(sum(tables.durations), tables.timescale) == Fraction(frames) / result.case.rate
    assert not tables.edit_list
    if result.case.output.endswith(".mp4"):
        stream = bitstream.trace(result.path)
        hevc = result.case.profile == "hevc"
        slices = bitstream.HEVC_SLICES if hevc else bitstream.H264_SLICES
        kinds = [
            next(u["nal_unit_type"] for u in p.units if u.fields.get("nal_unit_type") in slices)
            for p in stream.packets
        ]
        idr = bitstream.HEVC_IDR if hevc else (5,)
        assert tables.sync == [index for index, kind in enumerate(kinds) if kind in idr]
        vui = bitstream.h264_vui_rate(stream) if result.case.profile != "hevc" else result.case.rate
        assert vui == Fraction(tables.timescale, tables.durations[0]) == result.case.rate
    else:
        assert tables.sync is None, "every frame of an intra codec is a sync sample"


@pytest.mark.parametrize("name", MOV)
def test_mov_files_hold_only_codes_and_atoms_quicktime_and_prores_define(name: str) -> None:
    result = rendered(name)
    entry = boxes.video_tables(result.path).entry
    assert {child.kind for child in entry.children} <= DEFINED_ENTRY_ATOMS
    kind, *codes = boxes.nclc(entry)
    assert kind == b"nclc" and codes == [1, 1, 1]
    assert all(code in defined for code, defined in zip(codes, NCLC_CODES, strict=True))
    data = result.path.read_bytes()
    headers = [data[i + 4 : i + 22] for i in range(len(data)) if data.startswith(b"icpf", i)]
    assert bool(headers) == result.case.profile.startswith("prores")  # type: ignore[union-attr]
    for header in headers:  # frame_header(): size, version, vendor, size, flags, then codes
        frame_codes = (header[14], header[15], header[16])
        assert frame_codes == (1, 1, 1)
        assert all(c in d for c, d in zip(frame_codes, PRORES_CODES, strict=True))


def test_the_archive_and_the_gif_carry_every_planned_frame() -> None:
    archive = rendered("archive-24-exhibition")
    stream = video_stream(archive.path, "-count_frames")
    assert int(stream["nb_read_frames"]) == archive.manifest["frame_count"]
    # Matroska takes H.273's codes: BT.709 primaries, sRGB transfer, identity (GBR) matrix.
    assert (stream["color_primaries"], stream["color_transfer"]) == ("bt709", "iec61966-2-1")
    assert stream["color_space"] == "gbr"
    gif = rendered("gif-50-one-frame")
    with Image.open(gif.path) as image:
        durations, pictures = [], []
        for index in range(image.n_frames):
            image.seek(index)
            durations.append(image.info["duration"])
            pictures.append(np.asarray(image.convert("RGB")))
    segments = gif.manifest["segments"]
    assert len(pictures) == len(segments)  # one GIF frame a segment (no two alike in a row)
    for segment, duration, picture in zip(segments, durations, pictures, strict=True):
        assert duration == 1000 * segment["frame_count"] / 50
        assert np.array_equal(picture, still(gif, segment["image"]))


def test_every_case_is_in_a_family_of_checks() -> None:
    checked = set(H264 + HEVC + MOV) | {"archive-24-exhibition", "gif-50-one-frame"}
    assert checked == {case.name for case in CASES}
    assert {case.profile for case in CASES} == {
        "browser",
        "exact",
        "hevc",
        "prores",
        "prores-4444",
        "dnxhr",
        "archive",
        None,
    }
    assert {case.fps for case in CASES} >= {
        "1",
        "23.976",
        "29.97",
        "60",
        "120",
        "172",
        "173",
        "240",
    }


def test_a_preview_video_above_172_fps_is_refused_too(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # The preview video is H.264 whatever the output: at 240 fps it is refused before any
    # work, the output (here an FFV1 .mkv, which takes the rate) with it.
    argv = ["render", *PICTURE, "--size", "136x96", "--fps", "240", "--bias-seconds", "0.2"]
    argv += ["--trigger-seconds", "0.1", "--preview-video", str(tmp_path / "fade.mp4")]
    with pytest.raises(SystemExit) as stopped:
        main([*argv, "-o", str(tmp_path / "v.mkv")])
    assert stopped.value.code == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    preview = tmp_path / "fade.mp4"
    assert line.startswith(f"afterimage-video: error: --preview-video {preview}: the preview")
    assert "240 fps: H.264 allows at most 172" in line and "leave out --preview-video" in line
    assert list(tmp_path.iterdir()) == []
