"""The render command's video options end to end: realistic output, notes, errors, atomic writes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from errorlines import the_error_line
from PIL import Image
from videotools import away_from_crosshair, cell_centres, decode, ffmpeg_failing_at_mux

from afterimage_video.cli.main import main
from afterimage_video.grid import Geometry


def text_args(font: Path, *words: str) -> list[str]:
    args = []
    for word in words:
        args += ["--text", word]
    return [*args, "--font", str(font), "--letter-height", "5"]


SMALL = ["--size", "160x120", "--square", "10", "--blur", "5", "--fps", "10"]
SHORT = ["--bias-seconds", "1", "--trigger-seconds", "0.5"]


@pytest.mark.slow
def test_the_standard_800x600_sequence_switches_on_frame_600_and_keeps_its_greys(
    tmp_path: Path, block_font: Path
) -> None:
    out = tmp_path / "hello.mp4"
    stills = tmp_path / "stills"
    args = ["render", *text_args(block_font, "hello"), "--stills", str(stills), "-o", str(out)]
    assert main(args) == 0
    meta, frames = decode(out)
    assert meta["size"] == (800, 600) and meta["fps"] == 30
    assert len(frames) == 750
    bias = np.asarray(Image.open(stills / "bias.png"))
    trigger = np.asarray(Image.open(stills / "trigger-1.png"))
    geometry = Geometry()
    rows, columns = away_from_crosshair(geometry, *cell_centres(geometry))
    for index in (0, 299, 599, 600, 749):
        still = bias if index < 600 else trigger
        got = frames[index][np.ix_(rows, columns)].astype(int)
        assert np.abs(got - still[np.ix_(rows, columns)]).max() <= 2, index
    manifest = json.loads(out.with_suffix(".json").read_text())
    assert manifest["segments"] == [
        {"image": "bias", "kind": "bias", "first_frame": 0, "frame_count": 600},
        {"image": "trigger-1", "kind": "trigger", "first_frame": 600, "frame_count": 150},
    ]
    expected_keys = {"fps", "frame_count", "size", "square", "blur", "seed", "rules"}
    assert expected_keys | {"segments", "targets", "version"} <= set(manifest)


def test_a_gif_with_a_multi_trigger_normal_order_and_its_rounding_note(
    tmp_path: Path, block_font: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "hw.gif"
    args = ["render", *text_args(block_font, "hi", "okay"), *SMALL, "--order", "normal"]
    args += ["--fps", "30", "--trigger-seconds", "1.555,1", "--bias-seconds", "2", "-o", str(out)]
    assert main(args) == 0
    manifest = json.loads(out.with_suffix(".json").read_text())
    assert [s["image"] for s in manifest["segments"]] == ["trigger-1", "trigger-2", "bias"]
    assert manifest["loop"] == 0 and manifest["format"] == "gif"
    err = capsys.readouterr().err
    # 1.555 s at 30 fps is 46.65 frames: rounded to 47 (1566.67 ms), then to 1570 ms.
    assert "46.65 frames" in err and "1570 ms" in err
    assert Image.open(out).n_frames == 3


def test_loop_repeats_an_mp4_sequence(tmp_path: Path, block_font: Path) -> None:
    out = tmp_path / "loop.mp4"
    assert (
        main(
            ["render", *text_args(block_font, "hi"), *SMALL, *SHORT, "--loop", "3", "-o", str(out)]
        )
        == 0
    )
    manifest = json.loads(out.with_suffix(".json").read_text())
    assert manifest["plays"] == 3 and manifest["frame_count"] == 45
    assert [s["first_frame"] for s in manifest["segments"]] == [0, 10, 15, 25, 30, 40]
    assert len(decode(out)[1]) == 45


@pytest.mark.parametrize(
    ("extra", "complaint"),
    [
        (["--fps", "0"], "frame rate 0"),
        (["--trigger-seconds", "1,x"], "--trigger-seconds 'x'"),
        (["--bias-seconds", "0"], "--bias-seconds '0'"),
        (["--loop", "0"], "cannot loop forever"),
        (["--size", "161x120"], "even width and height"),
        (["--crf", "99"], "crf 99"),
        (["--profile", "exact", "--crf", "10"], "--crf: crf is for the browser profile"),
    ],
)
def test_bad_video_options_exit_2_and_leave_existing_outputs_alone(
    tmp_path: Path,
    block_font: Path,
    capsys: pytest.CaptureFixture[str],
    extra: list[str],
    complaint: str,
) -> None:
    out = tmp_path / "out.mp4"
    out.write_bytes(b"earlier good output")
    out.with_suffix(".json").write_text("{}")
    with pytest.raises(SystemExit) as caught:
        main(["render", *text_args(block_font, "hi"), *SMALL, *SHORT, *extra, "-o", str(out)])
    assert caught.value.code == 2
    last = the_error_line(capsys.readouterr().err)
    assert last.startswith("afterimage-video: error: ") and complaint in last
    assert out.read_bytes() == b"earlier good output"
    assert out.with_suffix(".json").read_text() == "{}"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json", "out.mp4"]


def test_an_unknown_output_type_is_refused(
    tmp_path: Path, block_font: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit):
        main(["render", *text_args(block_font, "hi"), *SMALL, "-o", str(tmp_path / "x.avi")])
    assert "unknown output type '.avi'" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_missing_preset_is_named(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["render", str(tmp_path / "nope.toml"), "-o", str(tmp_path / "x.mp4")])
    assert "nope.toml: no such preset" in capsys.readouterr().err


def fake_ffmpeg(folder: Path) -> Path:
    """An ffmpeg that encodes for real but, when muxing, writes half a file and hangs."""
    return ffmpeg_failing_at_mux(folder, 'printf partial > "$out"; exec sleep 60')


@pytest.mark.slow
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_an_interrupted_render_leaves_no_partial_file_and_the_old_output(
    tmp_path: Path, block_font: Path, signum: int
) -> None:
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    out = out_dir / "clip.mp4"
    out.write_bytes(b"earlier good output")
    env = {**os.environ, "IMAGEIO_FFMPEG_EXE": str(fake_ffmpeg(tmp_path))}
    command = [sys.executable, "-m", "afterimage_video", "render"]
    command += [*text_args(block_font, "hi"), *SMALL, *SHORT, "-o", str(out)]
    process = subprocess.Popen(command, env=env, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120  # generous: a busy machine is slow
    while not any(".partial" in p.name for p in out_dir.iterdir()):
        assert process.poll() is None, process.stderr.read() if process.stderr else ""
        assert time.monotonic() < deadline
        time.sleep(0.02)
    process.send_signal(signum)
    _, err = process.communicate(timeout=120)
    # Ctrl-C: status 130 and one line; SIGTERM and SIGHUP (a closed terminal) likewise,
    # 128 + their number and a line naming them.
    assert process.returncode == 128 + signum
    name = signal.Signals(signum).name
    expected = "interrupted" if signum == signal.SIGINT else f"stopped by {name}"
    assert err == f"afterimage-video: {expected}\n".encode()
    assert sorted(p.name for p in out_dir.iterdir()) == ["clip.mp4"]
    assert out.read_bytes() == b"earlier good output"


def mp4_preset(tmp_path: Path, block_font: Path, extra: str = "") -> Path:
    """A preset made for the browser MP4: it sets the profile and a crf; its font lies beside
    it (a preset's files are in its folder)."""
    preset = tmp_path / "clip.toml"
    (tmp_path / block_font.name).write_bytes(block_font.read_bytes())
    preset.write_text(
        'title = "a clip"\nformat = "mp4"\nprofile = "browser"\ncrf = 20\n'
        f"size = [160, 120]\nsquare = 10\nblur = 5\nfps = 10\nbias_seconds = 1\n{extra}"
        f'trigger_seconds = [0.5]\n[[targets]]\ntext = "hi"\nfont = "{block_font.name}"\n'
        "letter_height = 5\n",
        encoding="utf-8",
    )
    return preset


def test_a_gif_from_an_mp4_preset_leaves_its_quality_keys_with_a_note(
    tmp_path: Path, block_font: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    preset = mp4_preset(tmp_path, block_font)
    out = tmp_path / "clip.gif"
    assert main(["render", str(preset), "-o", str(out)]) == 0
    assert capsys.readouterr().err.splitlines() == [
        f"afterimage-video: note: {preset}: key 'profile' ('browser') is for MP4 output and is"
        " not used: -o writes a GIF, exact by itself",
        f"afterimage-video: note: {preset}: key 'crf' (20.0) is for MP4 output and is not used:"
        " -o writes a GIF, exact by itself",
    ]
    manifest = json.loads(out.with_suffix(".json").read_text())
    assert manifest["format"] == "gif" and "crf" not in manifest


def test_the_exact_profile_on_the_command_line_leaves_a_presets_crf_with_a_note(
    tmp_path: Path, block_font: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    preset = mp4_preset(tmp_path, block_font)
    out = tmp_path / "clip.mp4"
    assert main(["render", str(preset), "--profile", "exact", "-o", str(out)]) == 0
    assert capsys.readouterr().err.splitlines() == [
        f"afterimage-video: note: {preset}: key 'crf' (20.0) is for the browser profile and is"
        " not used: --profile exact is lossless",
    ]
    manifest = json.loads(out.with_suffix(".json").read_text())
    # Lossless (qp 0): a crf in the manifest would claim a quality it does not have.
    assert manifest["profile"] == "exact" and "crf" not in manifest


@pytest.mark.parametrize("from_preset", [False, True])
@pytest.mark.parametrize(
    ("extra", "complaint"),
    [
        (["--crf", "10"], "--crf: crf is for MP4 output; this writes a GIF"),
        (["--profile", "browser"], "--profile: a profile is for MP4 output; this writes a GIF"),
    ],
)
def test_quality_options_given_for_a_gif_are_refused(
    tmp_path: Path,
    block_font: Path,
    capsys: pytest.CaptureFixture[str],
    extra: list[str],
    complaint: str,
    from_preset: bool,
) -> None:
    # Typed on the command line they are refused, with or without a preset that sets them.
    if from_preset:
        source = [str(mp4_preset(tmp_path, block_font))]
    else:
        source = [*text_args(block_font, "hi"), *SMALL, *SHORT]
    before = sorted(p.name for p in tmp_path.iterdir())
    with pytest.raises(SystemExit) as caught:
        main(["render", *source, *extra, "-o", str(tmp_path / "clip.gif")])
    assert caught.value.code == 2
    assert complaint in the_error_line(capsys.readouterr().err)
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_a_gif_preset_with_a_crf_contradicts_itself_and_is_refused(
    tmp_path: Path, block_font: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    preset = mp4_preset(tmp_path, block_font)
    preset.write_text(
        preset.read_text().replace('format = "mp4"\nprofile = "browser"\n', 'format = "gif"\n')
    )
    with pytest.raises(SystemExit) as caught:
        main(["render", str(preset), "-o", str(tmp_path / "clip.mp4")])
    assert caught.value.code == 2
    line = the_error_line(capsys.readouterr().err)
    assert f"{preset}: key 'crf': crf is for MP4 output; this writes a GIF" in line
