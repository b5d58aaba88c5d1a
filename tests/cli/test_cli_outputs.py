"""`render`'s outputs when things go wrong: errors name the user's files, failed runs leave
nothing behind (no files, no new folders), outputs that clash are refused, Ctrl-C ends quietly."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from videotools import ffmpeg_failing_at_mux

SHORT = ["--fps", "10", "--bias-seconds", "1", "--trigger-seconds", "1"]


def failing_mux_ffmpeg(folder: Path) -> Path:
    """An ffmpeg that encodes for real but cannot mux: it complains about its output file."""
    complaint = 'echo "Error opening output $out: Read-only file system" >&2; exit 1'
    return ffmpeg_failing_at_mux(folder, complaint)


def error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("afterimage-video: error: ")
    return lines[0].removeprefix("afterimage-video: error: ")


def every_path(folder: Path) -> list[str]:
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*"))


def test_a_failed_mux_names_the_output_and_removes_the_new_folders(
    run_cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("IMAGEIO_FFMPEG_EXE", str(failing_mux_ffmpeg(tmp_path)))
    monkeypatch.chdir(tmp_path)
    status, _, err = run_cli(
        "render", "--text", "hi", *SHORT, "--stills", "newst", "-o", "newdir/deep/x.mp4"
    )
    assert status == 2
    assert error_line(err) == (
        "newdir/deep/x.mp4: ffmpeg failed while muxing and checking the repeated frames:"
        " Error opening output newdir/deep/x.mp4: Read-only file system"
    )
    assert every_path(tmp_path) == ["ffmpeg"]


def test_a_still_that_cannot_be_written_is_named_not_its_temporary_file(run_cli) -> None:
    status, _, err = run_cli("render", "--text", "hi", "--stills", "/proc")
    assert status == 2
    message = error_line(err)
    assert "partial" not in message
    if os.access("/proc", os.W_OK):  # root: the folder looks writable, the file is refused
        assert message.startswith("/proc/bias.png: cannot write: ")
    else:
        assert message == "/proc: output folder is not writable"


def test_a_size_the_browser_profile_refuses_makes_no_folders(
    run_cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    status, _, err = run_cli(
        "render", "--text", "hello", "--size", "802x601", "--stills", "newst",
        "-o", "newdir/deep/x.mp4",
    )  # fmt: skip
    assert status == 2
    assert "size 802x601: the browser MP4 profile needs an even width" in error_line(err)
    assert every_path(tmp_path) == []


@pytest.mark.parametrize(
    ("argv", "complaint"),
    [
        (
            ["--sheet", "st/bias.png", "--stills", "st"],
            "st/bias.png (still bias.png) and st/bias.png (sheet) are the same file;"
            " give them different names",
        ),
        (
            ["--sheet", "st/../st/trigger-1.png", "--stills", "st", "-o", "v.gif"],
            "st/trigger-1.png (still trigger-1.png) and st/../st/trigger-1.png (sheet)"
            " are the same file; give them different names",
        ),
        (
            ["--sheet", "v.json", "-o", "v.gif"],
            "v.json: a contact sheet is written as .png, not '.json'",
        ),
        (["--sheet", "s.jpg"], "s.jpg: a contact sheet is written as .png, not '.jpg'"),
        (["--sheet", "sheet"], "sheet: a contact sheet is written as .png, not 'no suffix'"),
    ],
)
def test_outputs_that_clash_or_mislead_are_refused_and_nothing_is_written(
    run_cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, argv: list[str], complaint: str
) -> None:
    monkeypatch.chdir(tmp_path)
    status, _, err = run_cli("render", "--text", "hello", *argv)
    assert status == 2
    assert error_line(err) == complaint
    assert every_path(tmp_path) == []


def ffmpeg_children(pid: int) -> bool:
    """Whether any thread of the process has started an ffmpeg child."""
    for children in Path(f"/proc/{pid}/task").glob("*/children"):
        for child in children.read_text().split():
            try:
                if "ffmpeg" in Path(f"/proc/{child}/cmdline").read_text():
                    return True
            except OSError:
                continue
    return False


@pytest.mark.slow
def test_ctrl_c_while_encoding_a_4k_video_ends_with_status_130_and_one_line(
    tmp_path: Path,
) -> None:
    out = tmp_path / "new" / "clip.mp4"
    command = [sys.executable, "-m", "afterimage_video", "render", "--text", "hi"]
    command += ["--size", "3840x2160", "--square", "50", "-o", str(out)]
    process = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120  # generous: a busy machine is slow
    while not ffmpeg_children(process.pid):
        assert process.poll() is None, process.stderr.read() if process.stderr else ""
        assert time.monotonic() < deadline
        time.sleep(0.01)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130
    assert err == "afterimage-video: interrupted\n"
    assert every_path(tmp_path) == []
