"""Film and archive files (.mov ProRes/DNxHR, .mkv FFV1, PNG sequences), read back by Debian's
ffmpeg: codec, tags, rate, frame count, timecode, pixels, and the refusals."""

from __future__ import annotations

import itertools
import json
import os
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from probe import counted_frames, decoded_frames, frame_rate, video_stream

from afterimage_video.cli.main import main
from afterimage_video.output.container import ebml
from afterimage_video.output.container.quicktime import atom_paths, vendors
from afterimage_video.output.export import export as export_module
from afterimage_video.output.ffmpeg import encoders

NTSC_FILM = "24000/1001"
BASE = ["render", "--text", "hi", "--size", "320x240", "--square", "20", "--blur", "13"]
BASE += ["--fps", "23.976", "--bias-seconds", "1", "--trigger-seconds", "0.5"]
BT709 = {"color_primaries": "bt709", "color_transfer": "iec61966-2-1"}
# A .mov says BT.709 for the transfer: QuickTime's nclc table and ProRes define no sRGB code.
MOV_BT709 = {"color_primaries": "bt709", "color_transfer": "bt709"}


def render(tmp_path: Path, out: str, *extra: str) -> tuple[Path, dict[str, object]]:
    path = tmp_path / out
    assert main([*BASE, "--stills", str(tmp_path / "stills"), "-o", str(path), *extra]) == 0
    manifest_file = path.parent.with_suffix(".json") if "%" in out else path.with_suffix(".json")
    return path, json.loads(manifest_file.read_text())


@pytest.mark.slow
@pytest.mark.parametrize(
    ("profile", "codec", "tag", "pix_fmt", "name"),
    [
        ("prores", "prores", "apch", "yuv422p10le", "HQ"),
        ("prores-4444", "prores", "ap4h", "yuv444p12le", "4444"),  # 4444 decodes at 12 bits
        ("dnxhr", "dnxhd", "AVdh", "yuv422p10le", "DNXHR HQX"),
    ],
)
def test_mov_profiles_read_back_with_codec_tags_rate_frames_and_timecode(
    tmp_path: Path, profile: str, codec: str, tag: str, pix_fmt: str, name: str
) -> None:
    out, manifest = render(tmp_path, "edit.mov", "--profile", profile, "--timecode", "01:00:00:00")
    stream = video_stream(out, "-count_frames")
    assert (stream["codec_name"], stream["codec_tag_string"]) == (codec, tag)
    assert (stream["pix_fmt"], stream["profile"]) == (pix_fmt, name)
    assert {key: stream[key] for key in MOV_BT709} == MOV_BT709
    assert stream["color_space"] == "bt709" and stream["color_range"] == "tv"
    assert stream["r_frame_rate"] == NTSC_FILM
    assert int(stream["nb_read_frames"]) == manifest["frame_count"] == 36  # 24 + 12
    assert stream["tags"]["timecode"] == "01:00:00:00"
    assert manifest["profile"] == profile and manifest["timecode"] == "01:00:00:00"
    kinds = atom_paths(out)
    assert not any(b"elst" in path for path in kinds), "an edit list breaks seamless loops"
    if codec == "prores":
        assert vendors(out)[tag.encode()] == b"apl0"


@pytest.mark.slow
def test_the_archive_is_ffv1_version_3_rgb_all_keyframes_and_equals_the_stills(
    tmp_path: Path,
) -> None:
    out, manifest = render(tmp_path, "keep.mkv")
    stream = video_stream(out)
    assert (stream["codec_name"], stream["color_space"]) == ("ffv1", "gbr")
    assert stream["color_primaries"] == "bt709" and stream["r_frame_rate"] == NTSC_FILM
    assert counted_frames(out) == manifest["frame_count"]
    # Version 3 keeps its configuration in the track, closed by a CRC-32 of itself.
    private = next(e.payload for e in ebml.walk(out.read_bytes()) if e.ident == ebml.CODEC_PRIVATE)
    assert len(private) > 4 and _crc_closes(private)
    frames = np.frombuffer(decoded_frames(out, "rgb24"), np.uint8).reshape(-1, 240, 320, 3)
    stills = tmp_path / "stills"
    bias = np.asarray(Image.open(stills / "bias.png").convert("RGB"))
    trigger = np.asarray(Image.open(stills / "trigger-1.png").convert("RGB"))
    assert all(np.array_equal(frame, bias) for frame in frames[:24])
    assert all(np.array_equal(frame, trigger) for frame in frames[24:])
    assert set(_packet_flag_list(out)) == {"K_"}, "every frame a keyframe"


def _crc_closes(data: bytes) -> bool:
    """FFV1's CRC: MSB-first CRC-32 (polynomial 0x04C11DB7, no inversion) of the whole
    record, its own CRC included, is 0."""
    crc = 0
    for byte in data:
        crc ^= byte << 24
        for _ in range(8):
            crc = ((crc << 1) ^ 0x04C11DB7) & 0xFFFFFFFF if crc & 0x80000000 else crc << 1
    return crc == 0


@pytest.mark.slow
def test_a_png_sequence_links_repeated_frames_and_decodes_to_the_stills(tmp_path: Path) -> None:
    _, manifest = render(tmp_path, "frames/f-%06d.png", "--loop", "2")
    folder = tmp_path / "frames"
    names = sorted(os.listdir(folder))
    assert len(names) == manifest["frame_count"] == 72
    assert names[0] == "f-000000.png" and names[-1] == "f-000071.png"
    inodes = {os.stat(folder / name).st_ino for name in names}
    assert len(inodes) == 2, "one file per distinct image, every other frame a hard link"
    assert os.stat(folder / names[0]).st_nlink == 48  # the bias, 24 frames in each play
    command_frames = decoded_frames(folder / "f-%06d.png", "rgb24")
    frames = np.frombuffer(command_frames, np.uint8).reshape(-1, 240, 320, 3)
    assert len(frames) == 72
    bias = np.asarray(Image.open(tmp_path / "stills" / "bias.png").convert("RGB"))
    assert np.array_equal(frames[0], bias) and np.array_equal(frames[36], bias)


def test_a_png_sequence_replaces_an_earlier_one_but_not_a_folder_of_other_files(
    tmp_path: Path, run_cli
) -> None:  # type: ignore[no-untyped-def]
    quick = ["render", "--text", "hi", "--size", "64x48", "--square", "4", "--blur", "3"]
    quick += ["--fps", "2", "--bias-seconds", "1", "--trigger-seconds", "1"]
    folder = tmp_path / "seq"
    assert run_cli(*quick, "-o", folder / "a%03d.png")[0] == 0
    assert sorted(os.listdir(folder)) == ["a000.png", "a001.png", "a002.png", "a003.png"]
    assert run_cli(*quick, "--trigger-seconds", "0.5", "-o", folder / "a%03d.png")[0] == 0
    assert len(os.listdir(folder)) == 3
    (folder / "notes.txt").write_text("mine")
    status, _, err = run_cli(*quick, "-o", folder / "a%03d.png")
    assert status == 2 and "notes.txt" in err and (folder / "notes.txt").exists()
    status, _, err = run_cli(*quick, "-o", "a%03d.png")
    assert status == 2 and "folder of its own" in err
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")], "nothing left behind"


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--profile", "prores", "-o", "x.mp4"], "written as .mov, not .mp4"),
        (["--profile", "browser", "-o", "x.mov"], "written as .mp4, not .mov"),
        (["--profile", "archive", "-o", "x.gif"], "this writes a GIF"),
        (["--profile", "prores", "--crf", "10", "-o", "x.mov"], "crf is for the browser"),
        (["--size", "321x240", "-o", "x.mov"], "needs an even width"),
        (["--size", "250x240", "--profile", "dnxhr", "-o", "x.mov"], "at least 256x120"),
        (["--timecode", "01:00:00:00", "-o", "x.mkv"], "only .mov and .mp4"),
        (["--timecode", "01:00:00;00", "-o", "x.mov"], "drop-frame timecode"),
        (["--fps", "29.97", "--timecode", "00:01:00;00", "-o", "x.mov"], "does not exist"),
        (["--timecode", "01:00:00:24", "-o", "x.mov"], "frames 0..23"),
    ],
)
def test_profiles_and_timecodes_that_do_not_fit_are_refused_with_the_reason(
    tmp_path: Path, run_cli, extra: list[str], words: str
) -> None:  # type: ignore[no-untyped-def]
    args = ["render", "--text", "hi", "--size", "320x240", "--square", "20", "--blur", "13"]
    args += ["--fps", "23.976", "--bias-seconds", "1", "--trigger-seconds", "1"]
    if "--fps" in extra:
        args = args[: args.index("--fps")] + args[args.index("--fps") + 2 :]
    if "--size" in extra:
        args = args[: args.index("--size")] + args[args.index("--size") + 2 :]
    extra = [str(tmp_path / e) if e.startswith("x.") else e for e in extra]
    status, _, err = run_cli(*args, *extra)
    assert status == 2, err
    assert words in err.strip().splitlines()[-1]
    assert os.listdir(tmp_path) == []


def test_drop_frame_timecode_at_29_97_reads_back(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "tc.mov"
    args = ["render", "--text", "hi", "--size", "320x240", "--square", "20", "--blur", "13"]
    args += ["--fps", "29.97", "--bias-seconds", "0.2", "--trigger-seconds", "0.2"]
    assert run_cli(*args, "--timecode", "00:10:00;00", "-o", out)[0] == 0
    assert video_stream(out)["tags"]["timecode"] == "00:10:00;00"
    assert frame_rate(out) == Fraction(30000, 1001)


@pytest.mark.parametrize(
    ("extra", "encoder"), [([], "prores_ks"), (["--profile", "dnxhr"], "dnxhd")]
)
def test_a_missing_encoder_is_named_before_any_work(
    tmp_path: Path, run_cli, monkeypatch: pytest.MonkeyPatch, extra: list[str], encoder: str
) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.setattr(encoders, "available_encoders", lambda executable: frozenset({"libx264"}))

    def no_render(settings: object) -> None:
        raise AssertionError("rendered before the encoder was looked for")

    monkeypatch.setattr(export_module, "render", no_render)
    status, _, err = run_cli(*BASE, *extra, "-o", tmp_path / "x.mov")
    assert status == 2
    assert f"{encoder} encoder" in err.strip().splitlines()[-1]
    assert os.listdir(tmp_path) == []


@pytest.mark.slow
def test_the_hevc_profile_is_hvc1_tagged_without_b_frames_and_keyframes_every_2_s(
    tmp_path: Path,
) -> None:
    out, manifest = render(tmp_path, "show.mp4", "--profile", "hevc", "--trigger-seconds", "3")
    stream = video_stream(out, "-count_frames")
    assert (stream["codec_name"], stream["codec_tag_string"]) == ("hevc", "hvc1")
    assert stream["profile"] == "Main" and stream["pix_fmt"] == "yuv420p"
    assert {key: stream[key] for key in BT709} == BT709 and stream["color_space"] == "bt709"
    assert stream["has_b_frames"] == 0 and stream["level"] > 0
    assert stream["r_frame_rate"] == NTSC_FILM
    assert int(stream["nb_read_frames"]) == manifest["frame_count"] == 24 + 72
    flags = _packet_flag_list(out)
    keyframes = [index for index, flag in enumerate(flags) if flag.startswith("K")]
    assert keyframes[0] == 0 and all(b - a <= 48 for a, b in itertools.pairwise(keyframes))
    assert 24 in keyframes, "the trigger starts on a keyframe"
    assert not any(b"elst" in path for path in atom_paths(out))


def _packet_flag_list(path: Path) -> list[str]:
    import subprocess

    from probe import ffprobe_exe

    command = [ffprobe_exe(), "-v", "error", "-select_streams", "v:0", "-of", "csv=p=0"]
    command += ["-show_entries", "packet=flags", str(path)]
    return subprocess.run(command, capture_output=True, text=True, check=True).stdout.split()


@pytest.mark.parametrize(
    ("profile", "space", "colour_range"), [("browser", "bt709", "tv"), ("exact", "gbr", "pc")]
)
def test_h264_files_carry_the_same_tags_as_the_others(
    tmp_path: Path, profile: str, space: str, colour_range: str
) -> None:
    out, _ = render(tmp_path, "web.mp4", "--profile", profile, "--trigger-seconds", "0.2")
    stream = video_stream(out)
    assert {key: stream[key] for key in BT709} == BT709
    assert (stream["color_space"], stream["color_range"]) == (space, colour_range)
